// Analytic furnaces for the bidirectional integrators (the closed forms of
// tests/lighting/furnace_test.cpp): within 1% of the wall radiance, as the path tracer; and
// the light inside a glass ball against the path tracer.

#include "lighting/app/registry.h"
#include "tests/lighting/test_util.h"

namespace {

class BidirFurnace : public ::testing::TestWithParam<std::string> {};

TEST_P(BidirFurnace, PointLightInsideDiffuseSphere) {
  // a = 0.5, I = pi, R = 1: L = a I / (pi R^2 (1 - a)) = 1.
  auto scene = lighting::loadScene(testutil::sourcePath("tests/lighting/data/furnace-point.json"));
  auto r = testutil::render(*scene, GetParam(), 32, 32, 16, 3);
  std::cout << "[ furnace point ] " << GetParam() << ": mean " << testutil::meanChannel(r.image, 0)
            << " (analytic 1)\n";
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(testutil::meanChannel(r.image, c), 1.0, 0.01) << "channel " << c;
  EXPECT_EQ(r.stats["nonfinite_samples"], 0);
}

TEST_P(BidirFurnace, SphereLightInsideDiffuseSphere) {
  const double a = 0.5, Le = 10.0, rho = 0.2;
  const double expected = a * Le * rho * rho / (1.0 - a + a * rho * rho);
  auto scene = lighting::loadScene(testutil::sourcePath("tests/lighting/data/furnace-sphere-light.json"));
  auto r = testutil::render(*scene, GetParam(), 32, 32, 16, 5);
  std::cout << "[ furnace sphere light ] " << GetParam() << ": mean " << testutil::meanChannel(r.image, 0)
            << " (analytic " << expected << ")\n";
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(testutil::meanChannel(r.image, c), expected, 0.01 * expected) << "channel " << c;
  EXPECT_EQ(r.stats["nonfinite_samples"], 0);
}

// The light inside a glass ball: every path reaches the wall through delta vertices, so only
// camera paths that hit the light (s = 0), light tracing (t = 1) and connections from wall
// vertices carry it; next-event estimation sees nothing. Against the path tracer, to 3% as pm
// and ala (tests/lighting/furnace_test.cpp).
TEST_P(BidirFurnace, LightInsideGlassBallAgainstThePathTracer) {
  auto scene = lighting::loadScene(testutil::sourcePath("tests/lighting/data/furnace-glass-shell.json"));
  const double reference = testutil::meanChannel(testutil::render(*scene, "path", 24, 24, 256, 5).image, 0);
  auto r = testutil::render(*scene, GetParam(), 24, 24, 128, 1);
  const double mean = testutil::meanChannel(r.image, 0);
  std::cout << "[ furnace glass ball ] " << GetParam() << ": mean " << mean << " (path " << reference
            << ")\n";
  EXPECT_NEAR(mean, reference, 0.03 * reference);
}

// Fewer light sub-paths than pixels (render.<name>.light_paths, what a reference of crops
// traces) change the noise, not the expectation: the sphere-light furnace within 1%, and the
// light inside a glass ball (light tracing and merging carry it) within 3% of the path tracer.
TEST_P(BidirFurnace, FewerLightPathsThanPixelsKeepTheExpectation) {
  const nlohmann::json quarter = {{"light_paths", 256}};
  const double a = 0.5, Le = 10.0, rho = 0.2;
  const double expected = a * Le * rho * rho / (1.0 - a + a * rho * rho);
  auto sphere = lighting::loadScene(testutil::sourcePath("tests/lighting/data/furnace-sphere-light.json"));
  lighting::RenderOptions o = testutil::renderOptions(32, 32, 16, 5, 0, sphere->defaults.maxDepth);
  auto r = lighting::makeIntegrator(GetParam(), *sphere, {}, quarter)->render(*sphere, o);
  EXPECT_EQ(r.stats["light_paths_per_iteration"], 256);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(testutil::meanChannel(r.image, c), expected, 0.01 * expected) << "channel " << c;

  auto glass = lighting::loadScene(testutil::sourcePath("tests/lighting/data/furnace-glass-shell.json"));
  const double reference = testutil::meanChannel(testutil::render(*glass, "path", 24, 24, 256, 5).image, 0);
  lighting::RenderOptions g = testutil::renderOptions(24, 24, 128, 1, 0, glass->defaults.maxDepth);
  const double mean = testutil::meanChannel(
      lighting::makeIntegrator(GetParam(), *glass, {}, {{"light_paths", 144}})->render(*glass, g).image, 0);
  std::cout << "[ furnace glass ball, 144 light paths ] " << GetParam() << ": mean " << mean << " (path "
            << reference << ")\n";
  EXPECT_NEAR(mean, reference, 0.03 * reference);
}

INSTANTIATE_TEST_SUITE_P(Bidirectional, BidirFurnace, ::testing::Values("bdpt", "vcm"));

}  // namespace
