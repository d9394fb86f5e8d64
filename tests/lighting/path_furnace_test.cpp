// Analytic furnace tests of the path tracer: closed diffuse spheres whose wall radiance is
// known in closed form.

#include "lighting/app/registry.h"
#include "tests/lighting/test_util.h"

namespace {

TEST(PathFurnace, PointLightInsideDiffuseSphereGivesRadianceOne) {
  // a = 0.5, I = pi, R = 1: L = a I / (pi R^2 (1 - a)) = 1 (pbrt-v4's analytic case).
  auto scene = lighting::loadScene(testutil::sourcePath("tests/lighting/data/furnace-point.json"));
  auto r = testutil::render(*scene, "path", 48, 48, 32, 3);
  std::cout << "point-light furnace: mean radiance " << testutil::meanChannel(r.image, 0)
            << " (analytic 1)\n";
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(testutil::meanChannel(r.image, c), 1.0, 0.01) << "channel " << c;
  EXPECT_EQ(r.rays.nonfiniteSamples, 0u);
}

TEST(PathFurnace, SphericalLightInsideDiffuseSphereMatchesClosedForm) {
  // Exercises both strategies of MIS: light sampling of a sphere light and BSDF rays that hit it.
  const double a = 0.5, Le = 10.0, rho = 0.2;
  const double expected = a * Le * rho * rho / (1.0 - a + a * rho * rho);
  auto scene = lighting::loadScene(testutil::sourcePath("tests/lighting/data/furnace-sphere-light.json"));
  auto r = testutil::render(*scene, "path", 48, 48, 64, 5);
  std::cout << "sphere-light furnace: mean radiance " << testutil::meanChannel(r.image, 0) << " (analytic "
            << expected << ")\n";
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(testutil::meanChannel(r.image, c), expected, 0.01 * expected) << "channel " << c;
}

}  // namespace
