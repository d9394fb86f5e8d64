#include "lighting/ala/ala_settings.h"

#include "framework/core/strict_json.h"
#include "lighting/core/settings_json.h"

#include <optional>
#include <stdexcept>
#include <string>

namespace lighting {

namespace {
// The settings with named choices, as their JSON text: read as text with the other fields, then
// parsed into their enums (fromJson), or written from them (toJson).
struct ChoiceTexts {
  std::string irradiance, refinement, sourceDirect, unreadSensors;
  explicit ChoiceTexts(const AlaSettings& s)
      : irradiance(kIrradianceModes.name(s.irradianceMode)),
        refinement(kSensorRefinements.name(s.oracle.refinement)),
        sourceDirect(kSourceDirects.name(s.oracle.sourceDirect)),
        unreadSensors(kUnreadSensors.name(s.unreadSensors)) {}
};

// Every field once, by its JSON name and range (lighting/core/settings_json.h).
template <typename Settings, typename Visitor>
void visitFields(Settings& s, ChoiceTexts& t, Visitor&& v) {
  v.count("agents", s.agents, 1, 2000000000);
  v.count("photons", s.photons, 1, 2000000000);
  v.text("model_file", s.modelFile);
  v.integer("max_crossings", s.maxCrossings, 1, 1024);
  v.integer("max_bounces", s.maxBounces, 0, 64);
  v.integer("direct_samples", s.directSamples, 1, 1024);
  v.flag("shadow_oracle", s.shadowOracle);
  v.flag("keep_swarm", s.keepSwarm);
  auto& o = s.oracle;
  v.number("shadow_radius", o.shadowRadius, 1e-6, 1.0);
  v.integer("shadow_min_agents", o.shadowMinAgents, 1, 1024);
  v.number("penumbra_median", o.penumbraMedian, 1e-6, 1e6);
  v.integer("irradiance_lookup", o.irradianceLookup, 1, 1024);
  v.number("irradiance_normal_cos", o.irradianceNormalCos, -0.999, 0.999);
  v.integer("irradiance_min_sensors", o.irradianceMinSensors, 1, 1024);
  v.number("irradiance_median_factor", o.irradianceMedianFactor, 1e-6, 1e6);
  v.integer("recompute_rays", o.recomputeRays, 1, 65536);
  v.integer("refine_passes", o.refinePasses, 0, 64);
  v.integer("refine_rays", o.refineRays, 1, 65536);
  v.integer("source_lookup", o.sourceLookup, 1, 1024);
  v.text("source_direct", t.sourceDirect);
  v.flag("source_shadow_oracle", s.sourceShadowOracle);
  v.text("unread_sensors", t.unreadSensors);
  v.text("refinement", t.refinement);
  v.integer("transport_rays", o.transportRays, 1, 65536);
  v.integer("transport_steps", o.transportSteps, 1, 100000);
  v.number("transport_tolerance", o.transportTolerance, 0.0, 1.0);
  v.text("irradiance", t.irradiance);
  v.integer("guide_agents", o.guideAgents, 0, 10000);
  v.number("guide_radius", o.guideRadius, 1e-6, 1.0);
  v.integer("guide_min_agents", o.guideMinAgents, 1, 10000);
  visitGatherCacheFields(s.gather, v);
}

}  // namespace

AlaSettings AlaSettings::fromJson(const framework::json::Node& object) {
  AlaSettings s;
  if (!object.isObject()) object.fail("expected an object of ALA settings");
  ChoiceTexts t(s);
  visitFields(s, t, SettingsReader{object});
  choose(object, "irradiance", t.irradiance, kIrradianceModes, s.irradianceMode);
  choose(object, "refinement", t.refinement, kSensorRefinements, s.oracle.refinement);
  choose(object, "source_direct", t.sourceDirect, kSourceDirects, s.oracle.sourceDirect);
  choose(object, "unread_sensors", t.unreadSensors, kUnreadSensors, s.unreadSensors);
  try {
    s.gather.validate("ala settings");
  } catch (const std::invalid_argument& e) {
    object.fail(e.what());
  }
  return s;
}

nlohmann::json AlaSettings::toJson() const {
  nlohmann::json out = nlohmann::json::object();
  ChoiceTexts t(*this);
  visitFields(*this, t, SettingsWriter{out});
  return out;
}

}  // namespace lighting
