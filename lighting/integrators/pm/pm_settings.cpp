#include "lighting/integrators/pm/pm_settings.h"

#include <nlohmann/json.hpp>

#include <stdexcept>

#include "framework/core/strict_json.h"
#include "lighting/core/settings_json.h"

namespace lighting {

namespace {
void require(bool ok, const char* field, const char* expected) {
  if (!ok) throw std::invalid_argument(std::string("pm settings: ") + field + ": expected " + expected);
}
}  // namespace

void PmSettings::validate() const {
  require(photons >= 1, "photons", "an integer >= 1");
  require(shadowPhotonDepth >= 1, "shadow_photon_depth", "an integer >= 1");
  require(causticPhotons >= 1, "caustic_photons", "an integer >= 1");
  require(causticRadius > 0, "caustic_radius", "a number > 0");
  require(coneFilterK >= 1, "cone_filter_k", "a number >= 1");
  require(irradiancePhotons >= 1, "irradiance_photons", "an integer >= 1");
  require(irradianceRadius > 0, "irradiance_radius", "a number > 0");
  require(radianceStride >= 1, "radiance_stride", "an integer >= 1");
  require(radianceNormalCos > -1 && radianceNormalCos < 1, "radiance_normal_cos", "a number in (-1, 1)");
  require(shadowLookup >= 1, "shadow_lookup", "an integer >= 1");
  require(shadowMinPhotons >= 1 && shadowMinPhotons <= shadowLookup, "shadow_min_photons",
          "an integer in [1, shadow_lookup]");
  require(shadowRadius > 0, "shadow_radius", "a number > 0");
  require(guidePhotons >= 1, "guide_photons", "an integer >= 1");
  require(guideRadius > 0, "guide_radius", "a number > 0");
  GatherCacheSettings::validate("pm settings");
  require(directSamples >= 1, "direct_samples", "an integer >= 1");
}

namespace {
// Every field once, by its JSON name and range (lighting/core/settings_json.h).
template <typename Settings, typename Visitor>
void visitFields(Settings& s, Visitor&& v) {
  v.count("photons", s.photons, 1, 2000000000);
  v.flag("caustics", s.caustics);
  v.flag("indirect", s.indirect);
  v.flag("shadow_photons", s.shadowPhotons);
  v.flag("irradiance_cache", s.irradianceCache);
  v.integer("shadow_photon_depth", s.shadowPhotonDepth, 1, 64);
  v.integer("caustic_photons", s.causticPhotons, 1, 10000);
  v.number("caustic_radius", s.causticRadius, 1e-6, 1.0);
  v.number("cone_filter_k", s.coneFilterK, 1.0, 100.0);
  v.integer("irradiance_photons", s.irradiancePhotons, 1, 10000);
  v.number("irradiance_radius", s.irradianceRadius, 1e-6, 1.0);
  v.integer("radiance_stride", s.radianceStride, 1, 1000000);
  v.number("radiance_normal_cos", s.radianceNormalCos, -0.999, 0.999);
  v.integer("shadow_lookup", s.shadowLookup, 1, 10000);
  v.integer("shadow_min_photons", s.shadowMinPhotons, 1, 10000);
  v.number("shadow_radius", s.shadowRadius, 1e-6, 1.0);
  v.integer("guide_photons", s.guidePhotons, 1, 10000);
  v.number("guide_radius", s.guideRadius, 1e-6, 1.0);
  v.integer("direct_samples", s.directSamples, 1, 1024);
  visitGatherCacheFields(s, v);
}

}  // namespace

PmSettings PmSettings::fromJson(const framework::json::Node& object) {
  PmSettings s;
  if (!object.isObject()) object.fail("expected an object of photon-mapper settings");
  visitFields(s, SettingsReader{object});
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    object.fail(e.what());
  }
  return s;
}

nlohmann::json PmSettings::toJson() const {
  nlohmann::json out = nlohmann::json::object();
  visitFields(*this, SettingsWriter{out});
  return out;
}

}  // namespace lighting
