// Furnaces for every integrator: a closed diffuse sphere of albedo a and radius R with
// an emitter inside, whose wall radiance is known in closed form with all bounces.
//   point light of intensity I at the centre: direct irradiance I / R^2 everywhere; a closed
//   sphere's wall sees only wall, so the irradiance from the wall is pi L and
//   L = a / pi (I / R^2 + pi L), i.e. L = a I / (pi R^2 (1 - a)) (a = 0.5, I = pi, R = 1: 1).
//   sphere light of radius r and radiance Le at the centre (absorbing what reaches it): with
//   rho = r / R the wall sees the light over a fraction rho^2 of its cosine-weighted
//   hemisphere, so L = a (Le rho^2 + L (1 - rho^2)), i.e. L = a Le rho^2 / (1 - a + a rho^2).
// The path tracer must be within 1% (tests/lighting/path_furnace_test.cpp), pm and ala within
// 2%, each with its default settings; the guided path tracer (ala-path), unbiased as the path
// tracer is, within 1% at the path tracer's samples.

#include "lighting/app/registry.h"
#include "tests/lighting/test_util.h"

namespace {

class Furnace : public ::testing::TestWithParam<std::string> {};

TEST_P(Furnace, PointLightInsideDiffuseSphere) {
  const std::string integrator = GetParam();
  auto scene = lighting::loadScene(testutil::sourcePath("tests/lighting/data/furnace-every-integrator.json"));
  const bool unbiased = integrator == "path" || integrator == "ala-path";
  auto r = testutil::render(*scene, integrator, 32, 32, unbiased ? 32 : 4, 1);
  const double tolerance = unbiased ? 0.01 : 0.02;
  std::cout << "[ furnace point ] " << integrator << ": mean " << testutil::meanChannel(r.image, 0)
            << " (analytic 1)\n";
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(testutil::meanChannel(r.image, c), 1.0, tolerance) << "channel " << c;
  EXPECT_EQ(r.stats["nonfinite_samples"], 0);
}

TEST_P(Furnace, SphereLightInsideDiffuseSphere) {
  const std::string integrator = GetParam();
  const double a = 0.5, Le = 10.0, rho = 0.2;
  const double expected = a * Le * rho * rho / (1.0 - a + a * rho * rho);
  auto scene = lighting::loadScene(testutil::sourcePath("tests/lighting/data/furnace-sphere-light.json"));
  scene->defaults.photons = 100000;  // pm (the file is the path tracer's: its default 200,000)
  scene->defaults.agents = 20000;    // ala and ala-path (default 50,000)
  const bool unbiased = integrator == "path" || integrator == "ala-path";
  auto r = testutil::render(*scene, integrator, 32, 32, unbiased ? 64 : 4, 5);
  const double tolerance = unbiased ? 0.01 : 0.02;
  std::cout << "[ furnace sphere light ] " << integrator << ": mean " << testutil::meanChannel(r.image, 0)
            << " (analytic " << expected << ")\n";
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(testutil::meanChannel(r.image, c), expected, tolerance * expected) << "channel " << c;
}

INSTANTIATE_TEST_SUITE_P(EveryIntegrator, Furnace, ::testing::Values("path", "pm", "ala", "ala-path"));

// The same closed sphere with the light inside a glass ball: every path from the light reaches
// the wall through glass, so no light sample from a diffuse point sees the light (L S+ D ... E
// only). The path tracer finds the light through the glass by BSDF sampling and is the
// reference; pm and ala must carry the light the caustic photons bring (ala: its irradiance
// sensors read the caustic map, oracle.h; without it ALA's mean was 0.0475 against the path
// tracer's 0.0941).
TEST(Furnace, LightInsideGlassBallPmAndAlaAgainstThePathTracer) {
  auto scene = lighting::loadScene(testutil::sourcePath("tests/lighting/data/furnace-glass-shell.json"));
  const double reference = testutil::meanChannel(testutil::render(*scene, "path", 24, 24, 256, 5).image, 0);
  for (const char* integrator : {"pm", "ala"}) {
    auto r = testutil::render(*scene, integrator, 24, 24, 4, 1);
    const double mean = testutil::meanChannel(r.image, 0);
    std::cout << "[ furnace glass ball ] " << integrator << ": mean " << mean << " (path " << reference
              << ")\n";
    EXPECT_NEAR(mean, reference, 0.03 * reference) << integrator;
  }
}

}  // namespace
