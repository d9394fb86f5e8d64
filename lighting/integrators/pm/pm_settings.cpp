#include "lighting/integrators/pm/pm_settings.h"

#include <stdexcept>

#include "framework/core/strict_json.h"

namespace lighting {

namespace {
void require(bool ok, const char* field, const char* expected) {
  if (!ok) throw std::invalid_argument(std::string("pm settings: ") + field + ": expected " + expected);
}
}  // namespace

void PmSettings::validate() const {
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
  require(gatherTheta >= 2, "gather_theta", "an integer >= 2");
  require(gatherPhi >= 3, "gather_phi", "an integer >= 3");
  require(gatherExtra >= 0, "gather_extra", "an integer >= 0");
  require(guidePhotons >= 1, "guide_photons", "an integer >= 1");
  require(guideRadius > 0, "guide_radius", "a number > 0");
  require(gatherSpecularDepth >= 0, "gather_specular_depth", "an integer >= 0");
  require(cacheError > 0 && cacheError < 2, "cache_error", "a number in (0, 2)");
  require(cacheCoarseSpacing >= cacheFineSpacing && cacheFineSpacing >= 1, "cache_coarse_spacing",
          "integers with coarse >= fine >= 1");
  require(cacheMinPixels > 0 && cacheMaxPixels >= cacheMinPixels, "cache_min_pixels",
          "numbers with 0 < min <= max");
  require(directSamples >= 1, "direct_samples", "an integer >= 1");
}

PmSettings PmSettings::fromJson(const framework::json::Node& object) {
  PmSettings s;
  if (!object.isObject()) object.fail("expected an object of photon-mapper settings");
  auto flag = [&](const char* key, bool& field) {
    if (auto n = object.find(key)) field = n->boolean();
  };
  auto integer = [&](const char* key, int& field, int lo, int hi) {
    if (auto n = object.find(key)) field = static_cast<int>(n->integerInRange(lo, hi));
  };
  auto number = [&](const char* key, float& field, double lo, double hi) {
    if (auto n = object.find(key)) field = static_cast<float>(n->numberInRange(lo, hi, "a number"));
  };
  flag("caustics", s.caustics);
  flag("indirect", s.indirect);
  flag("shadow_photons", s.shadowPhotons);
  flag("irradiance_cache", s.irradianceCache);
  flag("gradients", s.gradients);
  flag("bound_gradients", s.boundGradients);
  integer("shadow_photon_depth", s.shadowPhotonDepth, 1, 64);
  integer("caustic_photons", s.causticPhotons, 1, 10000);
  number("caustic_radius", s.causticRadius, 1e-6, 1.0);
  number("cone_filter_k", s.coneFilterK, 1.0, 100.0);
  integer("irradiance_photons", s.irradiancePhotons, 1, 10000);
  number("irradiance_radius", s.irradianceRadius, 1e-6, 1.0);
  integer("radiance_stride", s.radianceStride, 1, 1000000);
  number("radiance_normal_cos", s.radianceNormalCos, -0.999, 0.999);
  integer("shadow_lookup", s.shadowLookup, 1, 10000);
  integer("shadow_min_photons", s.shadowMinPhotons, 1, 10000);
  number("shadow_radius", s.shadowRadius, 1e-6, 1.0);
  integer("gather_theta", s.gatherTheta, 2, 1024);
  integer("gather_phi", s.gatherPhi, 3, 1024);
  integer("gather_extra", s.gatherExtra, 0, 65536);
  integer("guide_photons", s.guidePhotons, 1, 10000);
  number("guide_radius", s.guideRadius, 1e-6, 1.0);
  integer("gather_specular_depth", s.gatherSpecularDepth, 0, 64);
  number("cache_error", s.cacheError, 1e-3, 1.999);
  integer("cache_coarse_spacing", s.cacheCoarseSpacing, 1, 4096);
  integer("cache_fine_spacing", s.cacheFineSpacing, 1, 4096);
  number("cache_min_pixels", s.cacheMinPixels, 1e-3, 1e5);
  number("cache_max_pixels", s.cacheMaxPixels, 1e-3, 1e5);
  integer("direct_samples", s.directSamples, 1, 1024);
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    object.fail(e.what());
  }
  return s;
}

}  // namespace lighting
