// Light must not cross surfaces: scenes where the path tracer's answer is exactly 0,
// or known, and where a density estimate, a cache record, a sensor or a voter found on the far
// side of a wall, a table top or a sphere would show as light where there is none. Every
// integrator is rendered; pm and ala must match path to the bounds.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "lighting/app/registry.h"
#include "lighting/film/image.h"
#include "tests/lighting/test_util.h"

namespace {

struct Region {
  double mean = 0, max = 0;
};

// Luminance statistics over the pixels [x0, x1) x [y0, y1).
Region luminanceOf(const lighting::Image& img, int x0, int y0, int x1, int y1) {
  Region r;
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      double l = lighting::luminance(img.at(x, y));
      r.mean += l;
      r.max = std::max(r.max, l);
      ++n;
    }
  if (n > 0) r.mean /= n;
  return r;
}

Region whole(const lighting::Image& img) { return luminanceOf(img, 0, 0, img.width, img.height); }

std::unique_ptr<lighting::Scene> load(const std::string& name) {
  return lighting::loadScene(testutil::sourcePath("tests/lighting/data/" + name));
}

// ---------------------------------------------------------------------------------------------
// Two rooms sharing one zero-thickness wall: the camera in the unlit room.
// ---------------------------------------------------------------------------------------------

// The lit room's mean, seen from the mirrored camera, is the scale of the bound
// (dark room <= 1e-4 x lit room).
double litRoomMean(const std::string& integrator) {
  auto scene = load("leak-two-rooms.json");
  scene->camera = lighting::Camera({-1.8f, 1.0f, 0.2f}, {0.0f, 0.6f, 1.6f}, {0, 1, 0}, 80.0f);
  return whole(testutil::render(*scene, integrator, 64, 64, 4, 1).image).mean;
}

class TwoRooms : public ::testing::TestWithParam<std::string> {};

TEST_P(TwoRooms, DarkRoomStaysDark) {
  const std::string integrator = GetParam();
  auto scene = load("leak-two-rooms.json");
  auto r = testutil::render(*scene, integrator, 64, 64, 4, 1);
  const Region dark = whole(r.image);
  const double lit = litRoomMean(integrator);
  std::cout << "[ two rooms ] " << integrator << ": dark room mean " << dark.mean << ", max " << dark.max
            << "; lit room mean " << lit << "\n";
  ASSERT_GT(lit, 0.05) << "the lit room must be lit, or the bound means nothing";
  if (integrator == "path" || integrator == "ala-path") {  // exact: no path reaches it
    EXPECT_EQ(dark.max, 0.0);
  } else {
    EXPECT_LE(dark.mean, 1e-4 * lit);
    EXPECT_LE(dark.max, 1e-2 * lit);
  }
}

INSTANTIATE_TEST_SUITE_P(Leak, TwoRooms, ::testing::Values("path", "pm", "ala", "ala-path", "bdpt", "vcm"));

// ---------------------------------------------------------------------------------------------
// A thin table top 0.04 above a floor in its shadow: everything under it is 0.
// ---------------------------------------------------------------------------------------------

class TableTop : public ::testing::TestWithParam<std::string> {};

TEST_P(TableTop, NoLightUnderATableTop) {
  const std::string integrator = GetParam();
  auto scene = load("leak-table.json");
  auto r = testutil::render(*scene, integrator, 64, 32, 4, 1);
  const Region under = whole(r.image);
  const double top = 0.75 / 3.14159265 * 8.0 / (1.96 * 1.96);  // the lit table top's radiance
  std::cout << "[ table ] " << integrator << ": under the table mean " << under.mean << ", max " << under.max
            << " (table top " << top << ")\n";
  if (integrator == "path" || integrator == "ala-path") {  // exact: no path reaches it
    EXPECT_EQ(under.max, 0.0);
  } else {
    EXPECT_LE(under.mean, 1e-4 * top);
    EXPECT_LE(under.max, 1e-2 * top);
  }
}

INSTANTIATE_TEST_SUITE_P(Leak, TableTop, ::testing::Values("path", "pm", "ala", "ala-path", "bdpt", "vcm"));

// ---------------------------------------------------------------------------------------------
// A closed sphere, the lamp outside, the camera inside: 0.
// ---------------------------------------------------------------------------------------------

class ClosedSphere : public ::testing::TestWithParam<std::string> {};

TEST_P(ClosedSphere, NoLightInsideAClosedSphereLitFromOutside) {
  const std::string integrator = GetParam();
  auto scene = load("leak-sphere-outside.json");
  auto r = testutil::render(*scene, integrator, 32, 32, 4, 1);
  const Region inside = whole(r.image);
  const double top = 0.75 / 3.14159265 * 8.0 / (0.6 * 0.6);  // outside, at the top of the shell
  std::cout << "[ sphere ] " << integrator << ": inside mean " << inside.mean << ", max " << inside.max
            << " (outside top " << top << ")\n";
  if (integrator == "path" || integrator == "ala-path") {  // exact: no path reaches it
    EXPECT_EQ(inside.max, 0.0);
  } else {
    EXPECT_LE(inside.mean, 1e-4 * top);
    EXPECT_LE(inside.max, 1e-2 * top);
  }
}

INSTANTIATE_TEST_SUITE_P(Leak, ClosedSphere,
                         ::testing::Values("path", "pm", "ala", "ala-path", "bdpt", "vcm"));

}  // namespace

namespace {

// ---------------------------------------------------------------------------------------------
// A partition with a doorway: the camera in the room lit only through the door looks straight
// at the partition, whose base projects onto row 40 of 64 (columns 16-25 and 39-47 are the
// partition on either side of the doorway). A leak draws a bright line along the base.
// ---------------------------------------------------------------------------------------------

Region partitionBase(const lighting::Image& img) {
  Region left = luminanceOf(img, 16, 37, 26, 44), right = luminanceOf(img, 39, 37, 48, 44);
  return {(left.mean * 10 + right.mean * 9) / 19, std::max(left.max, right.max)};
}

class Doorway : public ::testing::TestWithParam<std::string> {};

TEST_P(Doorway, PartitionBaseNoBrighterThanThePathTracer) {
  const std::string integrator = GetParam();
  auto scene = load("leak-doorway.json");
  // The reference as two independent halves: its noise is |A - B| / 2 per band.
  auto a = testutil::render(*scene, "path", 64, 64, 256, 11),
       b = testutil::render(*scene, "path", 64, 64, 256, 12);
  const double refA = partitionBase(a.image).mean, refB = partitionBase(b.image).mean;
  const double ref = 0.5 * (refA + refB), noise = 0.5 * std::fabs(refA - refB);
  auto r = testutil::render(*scene, integrator, 64, 64, 4, 1);
  const Region base = partitionBase(r.image);
  std::cout << "[ doorway ] " << integrator << ": partition base mean " << base.mean << ", max " << base.max
            << "; path " << ref << " +- " << noise << "\n";
  EXPECT_LE(base.mean, 1.1 * ref + 3 * noise);
}

INSTANTIATE_TEST_SUITE_P(Leak, Doorway, ::testing::Values("pm", "ala", "bdpt", "vcm"));

// ---------------------------------------------------------------------------------------------
// The camera close inside a box corner (camera at [1, 1, 1] in scenes/cornell-box.json): the
// irradiance cache's gradients must not extrapolate beyond what the records saw.
// ---------------------------------------------------------------------------------------------

TEST(CacheGradients, CameraInABoxCornerStaysWithinThePathTracersRange) {
  auto scene = lighting::loadScene(testutil::sourcePath("scenes/cornell-box.json"));
  scene->camera = lighting::Camera({1, 1, 1}, {2.78f, 2.73f, 0.0f}, {0, 1, 0}, 39.3f);
  auto path = testutil::render(*scene, "path", 64, 64, 64, 3);
  auto pm = testutil::render(*scene, "pm", 64, 64, 4, 1);
  const Region p = whole(path.image), q = whole(pm.image);
  std::cout << "[ corner ] pm mean " << q.mean << ", max " << q.max << "; path mean " << p.mean << ", max "
            << p.max << "\n";
  EXPECT_LE(q.max, 1.5 * p.max);
  EXPECT_NEAR(q.mean, p.mean, 0.05 * p.mean);
}

}  // namespace
