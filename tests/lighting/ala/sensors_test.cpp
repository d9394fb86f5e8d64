// The sensors of Table 1 against analytic values.

#include <gtest/gtest.h>

#include <cmath>

#include "lighting/ala/gold_miner.h"
#include "lighting/ala/sensors.h"
#include "lighting/app/registry.h"
#include "tests/lighting/test_util.h"

namespace {

std::unique_ptr<lighting::Scene> load(const std::string& name, const std::string& text) {
  auto dir = testutil::tempDir("ala-sensors-" + name);
  return lighting::loadScene(testutil::writeFile(dir / (name + ".json"), text));
}

// A floor with a point light of intensity 4 at height 2 (and an optional blocker at y = 1).
std::string floorScene(bool blocker) {
  std::string s = R"({
  "camera": {"position": [0, 5, -6], "look_at": [0, 0, 0], "fov": 60},
  "film": {"width": 16, "height": 16},
  "materials": [{"name": "white", "type": "diffuse", "albedo": [0.5, 0.5, 0.5]}],
  "lights": [{"name": "bulb", "type": "point", "position": [0, 2, 0], "intensity": [4, 4, 4]}],
  "shapes": [
    {"name": "floor", "type": "quad", "corner": [-4, 0, -4], "edge_u": [8, 0, 0], "edge_v": [0, 0, 8], "material": "white"})";
  if (blocker)
    s += R"(,
    {"name": "blocker", "type": "quad", "corner": [-1, 1, -1], "edge_u": [2, 0, 0], "edge_v": [0, 0, 2], "material": "white"})";
  return s + "]}";
}

TEST(AlaSensors, IrradianceOnAFloorUnderAPointLightIsIOverDSquared) {
  auto scene = load("floor", floorScene(false));
  lighting::Sampler rng(framework::CounterRng(1, 2));
  // At (0, 0, 0): E = I / h^2 = 1; at (1, 0, 0): E = I cos / d^2 = 4 * (2 / sqrt 5) / 5.
  lighting::IrradianceReading a = lighting::measureIrradiance(*scene, {{0, 0, 0}, {0, 1, 0}}, 4, 16, rng);
  EXPECT_NEAR(a.direct.x, 1.0f, 0.01f);
  EXPECT_NEAR(a.indirect.x, 0.0f, 1e-6f);  // nothing above the floor reflects
  lighting::IrradianceReading b = lighting::measureIrradiance(*scene, {{1, 0, 0}, {0, 1, 0}}, 4, 16, rng);
  EXPECT_NEAR(b.direct.x, 4.0f * (2.0f / std::sqrt(5.0f)) / 5.0f, 0.01f);
  EXPECT_NEAR(b.value, lighting::luminance(b.direct), 1e-5f);
}

TEST(AlaSensors, IrradianceIncludesOneBounceFromABlockerAbove) {
  // Under the blocker: direct 0; the blocker's underside is unlit too, so the indirect is 0.
  // Beside it (x = 3): the blocker's top is lit but faces away; indirect still 0.
  auto scene = load("floor-blocker", floorScene(true));
  lighting::Sampler rng(framework::CounterRng(1, 3));
  lighting::IrradianceReading r = lighting::measureIrradiance(*scene, {{0, 0, 0}, {0, 1, 0}}, 4, 32, rng);
  EXPECT_EQ(r.direct.x, 0.0f);
  EXPECT_EQ(r.indirect.x, 0.0f);
}

TEST(AlaSensors, PenumbraReadsZeroInOpenLightAndCrossingsOverDistanceInShadow) {
  auto scene = load("penumbra", floorScene(true));
  lighting::Sampler rng(framework::CounterRng(4, 5));
  lighting::PenumbraReading open = lighting::measurePenumbra(*scene, {{3, 0, 3}, {0, 1, 0}}, 0, 4, rng);
  EXPECT_EQ(open.value, 0.0f);
  EXPECT_EQ(open.blocked, 0);
  lighting::PenumbraReading shadow = lighting::measurePenumbra(*scene, {{0, 0, 0}, {0, 1, 0}}, 0, 4, rng);
  EXPECT_EQ(shadow.blocked, 4);
  // One surface crossed, 2 units from the light, in scene radii.
  EXPECT_NEAR(shadow.value, 1.0f / (2.0f / scene->radius()), 1e-4f);
}

TEST(AlaSensors, GeometryGradientInsideASphereIsRadiusOverTheChord) {
  // From any point of the inside of a sphere of radius R, a ray 45 degrees off the inward
  // normal meets the sphere again after a chord of 2 R cos 45 = sqrt(2) R.
  auto scene = load("sphere", R"({
    "camera": {"position": [0, 0, 0], "look_at": [0, 0, 1], "fov": 60},
    "film": {"width": 8, "height": 8},
    "materials": [{"name": "wall", "type": "diffuse", "albedo": [0.5, 0.5, 0.5]}],
    "lights": [{"name": "bulb", "type": "point", "position": [0, 0, 0], "intensity": [1, 1, 1]}],
    "shapes": [{"name": "shell", "type": "sphere", "center": [0, 0, 0], "radius": 2, "material": "wall"}]})");
  const float expected = scene->radius() / (std::sqrt(2.0f) * 2.0f);
  for (float rotation : {0.0f, 0.7f, 2.1f}) {
    lighting::Vec3 n = lighting::normalize(lighting::Vec3(1, 2, -0.5f));
    float g = lighting::measureGeometryGradient(*scene, {-n * 2.0f, n}, rotation, 1e-3f);
    EXPECT_NEAR(g, expected, 2e-3f * expected);
  }
  // Guard: a sensor facing open space reads 0, not infinity.
  auto open = load("open", floorScene(false));
  EXPECT_EQ(lighting::measureGeometryGradient(*open, {{0, 0, 0}, {0, 1, 0}}, 0.3f, 1e-3f), 0.0f);
}

TEST(AlaSensors, PlacementStaysOnTheSurfaceAndRefusesToCrossAnEdge) {
  auto scene = load("place", floorScene(false));
  lighting::SensorSite out;
  ASSERT_TRUE(lighting::placeSensor(*scene, {{0, 0, 0}, {0, 1, 0}}, {1, 0, 0}, 0.5f, out));
  EXPECT_NEAR(out.p.x, 0.5f, 1e-4f);
  EXPECT_NEAR(out.p.y, 0.0f, 1e-4f);
  // Past the floor's edge at x = 4 there is nothing to stand on.
  EXPECT_FALSE(lighting::placeSensor(*scene, {{3.8f, 0, 0}, {0, 1, 0}}, {1, 0, 0}, 0.5f, out));
}

TEST(AlaSensors, CoefficientOfInterestIsGuarded) {
  EXPECT_FLOAT_EQ(lighting::coefficientOfInterest(1.5f, 1.0f, 4.0f), 0.5f);
  EXPECT_FLOAT_EQ(lighting::coefficientOfInterest(0.0f, 1.0f, 4.0f), 1.0f);
  EXPECT_FLOAT_EQ(lighting::coefficientOfInterest(100.0f, 1.0f, 4.0f), 4.0f);
  EXPECT_FLOAT_EQ(lighting::coefficientOfInterest(0.0f, 0.0f, 4.0f), 0.0f);
  EXPECT_FLOAT_EQ(lighting::coefficientOfInterest(1.0f, 0.0f, 4.0f), 4.0f);
  EXPECT_FLOAT_EQ(lighting::coefficientOfInterest(std::nanf(""), 1.0f, 4.0f), 4.0f);
}

}  // namespace
