#pragma once
// For the bench's tests: the reference a set of crops must equal, built independently of
// loadReference: the two seeded halves rendered whole (with `extra` settings: a bidirectional
// reference's light sub-paths), their crops cut and averaged.

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "bench/crops.h"
#include "bench/reference.h"
#include "bench/run.h"

namespace bench {

inline void expectCropsOfTheHalves(const Reference& r, const lighting::Scene& scene,
                                   const std::string& integrator, int width, int height,
                                   const std::vector<JudgeCrop>& crops,
                                   const nlohmann::json& extra = nlohmann::json::object()) {
  RunSettings s;
  s.extra = extra;
  s.width = width;
  s.height = height;
  s.seed = kReferenceSeedA;
  const lighting::Image a = runIntegrator(scene, integrator, Budget{2, 0, 0}, s).image;
  s.seed = kReferenceSeedB;
  const lighting::Image b = runIntegrator(scene, integrator, Budget{2, 0, 0}, s).image;
  const lighting::Image expected = meanOfHalves(gatherCrops(a, crops), gatherCrops(b, crops));
  ASSERT_EQ(r.image.pixels.size(), expected.pixels.size());
  EXPECT_EQ(std::memcmp(r.image.pixels.data(), expected.pixels.data(),
                        expected.pixels.size() * sizeof(lighting::Rgb)),
            0);
}

}  // namespace bench
