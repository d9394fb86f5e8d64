#include "lighting/photon/gather_settings.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lighting {

void GatherCacheSettings::validate(const char* owner) const {
  auto require = [&](bool ok, const char* field, const char* expected) {
    if (!ok) throw std::invalid_argument(std::string(owner) + ": " + field + ": expected " + expected);
  };
  require(gatherTheta >= 2, "gather_theta", "an integer >= 2");
  require(gatherPhi >= 3, "gather_phi", "an integer >= 3");
  require(gatherExtra >= 0, "gather_extra", "an integer >= 0");
  require(uncachedRays >= 0, "uncached_rays", "an integer >= 0");
  require(gatherSpecularDepth >= 0, "gather_specular_depth", "an integer >= 0");
  require(fullGatherSpp >= 0, "full_gather_spp", "an integer >= 0");
  require(cacheError > 0 && cacheError < 2, "cache_error", "a number in (0, 2)");
  require(cacheCoarseSpacing >= cacheFineSpacing && cacheFineSpacing >= 1, "cache_coarse_spacing",
          "integers with coarse >= fine >= 1");
  require(cacheMinPixels > 0 && cacheMaxPixels >= cacheMinPixels, "cache_min_pixels",
          "numbers with 0 < min <= max");
}

GatherCacheSettings GatherCacheSettings::recordGather(int spp) const {
  GatherCacheSettings g = *this;
  if (spp >= fullGatherSpp) return g;
  g.gatherTheta = std::max(2, static_cast<int>(std::lround(0.75 * gatherTheta)));
  g.gatherPhi = std::max(3, static_cast<int>(std::lround(0.75 * gatherPhi)));
  return g;
}

GatherCacheSettings GatherCacheSettings::uncachedGather(int spp) const {
  const int record = gatherTheta * gatherPhi + gatherExtra;
  const int rays = uncachedRays > 0 ? uncachedRays : std::max(kMinUncachedRays, record / std::max(spp, 1));
  GatherCacheSettings g = *this;
  if (rays >= record) return g;
  // Strata in the ratio 1 : 3 (theta : phi), as the defaults; the remainder as extra rays.
  g.gatherTheta = std::max(2, static_cast<int>(std::lround(std::sqrt(rays / 3.0))));
  g.gatherPhi = std::max(3, rays / g.gatherTheta);
  g.gatherExtra = std::max(0, rays - g.gatherTheta * g.gatherPhi);
  return g;
}

}  // namespace lighting
