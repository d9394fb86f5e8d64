#include "lighting/integrators/pm/pm_settings.h"

#include <stdexcept>

namespace lighting {

namespace {
void require(bool ok, const char* field, const char* expected) {
  if (!ok) throw std::invalid_argument(std::string("pm settings: ") + field + ": expected " + expected);
}
}  // namespace

void PmSettings::validate() const {
  require(shadowPhotonDepth >= 1, "shadowPhotonDepth", "an integer >= 1");
  require(causticPhotons >= 1, "causticPhotons", "an integer >= 1");
  require(causticRadius > 0, "causticRadius", "a number > 0");
  require(coneFilterK >= 1, "coneFilterK", "a number >= 1");
  require(irradiancePhotons >= 1, "irradiancePhotons", "an integer >= 1");
  require(irradianceRadius > 0, "irradianceRadius", "a number > 0");
  require(radianceStride >= 1, "radianceStride", "an integer >= 1");
  require(radianceNormalCos > -1 && radianceNormalCos < 1, "radianceNormalCos", "a number in (-1, 1)");
  require(shadowLookup >= 1, "shadowLookup", "an integer >= 1");
  require(shadowMinPhotons >= 1 && shadowMinPhotons <= shadowLookup, "shadowMinPhotons",
          "an integer in [1, shadowLookup]");
  require(shadowRadius > 0, "shadowRadius", "a number > 0");
  require(gatherTheta >= 2, "gatherTheta", "an integer >= 2");
  require(gatherPhi >= 3, "gatherPhi", "an integer >= 3");
  require(gatherExtra >= 0, "gatherExtra", "an integer >= 0");
  require(guidePhotons >= 1, "guidePhotons", "an integer >= 1");
  require(guideRadius > 0, "guideRadius", "a number > 0");
  require(gatherSpecularDepth >= 0, "gatherSpecularDepth", "an integer >= 0");
  require(cacheError > 0 && cacheError < 2, "cacheError", "a number in (0, 2)");
  require(cacheCoarseSpacing >= cacheFineSpacing && cacheFineSpacing >= 1, "cacheCoarseSpacing",
          "integers with coarse >= fine >= 1");
  require(cacheMinPixels > 0 && cacheMaxPixels >= cacheMinPixels, "cacheMinPixels",
          "numbers with 0 < min <= max");
  require(directSamples >= 1, "directSamples", "an integer >= 1");
}

}  // namespace lighting
