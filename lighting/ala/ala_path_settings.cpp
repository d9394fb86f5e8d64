#include "lighting/ala/ala_path_settings.h"

#include "framework/core/strict_json.h"
#include "lighting/core/settings_json.h"

#include <optional>
#include <string>

namespace lighting {

namespace {
struct ChoiceTexts {
  std::string roulette, lightSelection, irradiance, source;
  explicit ChoiceTexts(const AlaPathSettings& s)
      : roulette(kGuidedRoulettes.name(s.roulette)),
        lightSelection(kGuidedLightSelections.name(s.lightSelection)),
        irradiance(kGuideIrradiances.name(s.irradiance)),
        source(kGuideSources.name(s.guide.source)) {}
};

// Every field once, by its JSON name and range (lighting/core/settings_json.h).
template <typename Settings, typename Visitor>
void visitFields(Settings& s, ChoiceTexts& t, Visitor&& v) {
  v.count("agents", s.agents, 1, 2000000000);
  v.count("photons", s.photons, 1, 2000000000);
  v.text("model_file", s.modelFile);
  v.integer("max_crossings", s.maxCrossings, 1, 1024);
  v.integer("max_bounces", s.maxBounces, 0, 64);
  v.number("guide_share", s.guideShare, 0.0, 0.95);
  v.text("guide_source", t.source);
  v.integer("guide_rays", s.guide.raysPerCell, 1, 1024);
  v.number("guide_filter", s.guide.filter, 0.0, 1.0);
  v.number("guide_cell", s.guide.cell, 1e-4, 1.0);
  v.integer("guide_camera_stride", s.cameraStride, 1, 4096);
  v.integer("guide_camera_vertices", s.cameraVertices, 0, 64);
  v.integer("guide_theta", s.guide.thetaCells, 1, 64);
  v.integer("guide_phi", s.guide.phiCells, 1, 128);
  v.integer("guide_min_agents", s.guide.minAgents, 1, 100000);
  v.number("guide_uniform", s.guide.uniform, 0.0, 1.0);
  v.number("guide_min_peak", s.guide.minPeak, 0.0, 1e6);
  v.number("shadow_probability", s.guide.shadowProbability, 0.001, 1.0);
  v.integer("shadow_probes", s.guide.shadowProbes, 1, 1024);
  v.number("caustic_share", s.causticShare, 0.0, 0.95);
  v.integer("caustic_lobes", s.guide.causticLobes, 0, 4096);
  v.number("caustic_kappa", s.guide.causticKappa, 1.0, 1e6);
  v.integer("guide_irradiance_lookup", s.guide.irradianceLookup, 1, 1024);
  v.text("roulette", t.roulette);
  v.number("roulette_window", s.rouletteWindow, 1.0, 1000.0);
  v.number("roulette_min_survival", s.rouletteMinSurvival, 0.001, 1.0);
  v.integer("max_split", s.maxSplit, 1, 16);
  v.number("guided_cast", s.guidedCast, 0.0, 0.9);
  v.text("light_selection", t.lightSelection);
  v.text("irradiance", t.irradiance);
  auto& o = s.oracle;
  v.integer("irradiance_lookup", o.irradianceLookup, 1, 1024);
  v.number("irradiance_normal_cos", o.irradianceNormalCos, -0.999, 0.999);
  v.integer("transport_rays", o.transportRays, 1, 65536);
  v.integer("transport_steps", o.transportSteps, 1, 100000);
  v.number("transport_tolerance", o.transportTolerance, 0.0, 1.0);
}
}  // namespace

AlaPathSettings AlaPathSettings::fromJson(const framework::json::Node& object) {
  AlaPathSettings s;
  if (!object.isObject()) object.fail("expected an object of ala-path settings");
  ChoiceTexts t(s);
  visitFields(s, t, SettingsReader{object});
  choose(object, "roulette", t.roulette, kGuidedRoulettes, s.roulette);
  choose(object, "light_selection", t.lightSelection, kGuidedLightSelections, s.lightSelection);
  choose(object, "irradiance", t.irradiance, kGuideIrradiances, s.irradiance);
  choose(object, "guide_source", t.source, kGuideSources, s.guide.source);
  return s;
}

nlohmann::json AlaPathSettings::toJson() const {
  nlohmann::json out = nlohmann::json::object();
  ChoiceTexts t(*this);
  visitFields(*this, t, SettingsWriter{out});
  return out;
}

}  // namespace lighting
