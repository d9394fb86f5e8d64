// The same seed gives the same bytes whatever the thread count.

#include <chrono>
#include <sstream>
#include <thread>

#include "lighting/app/registry.h"
#include "lighting/film/image.h"
#include "tests/lighting/test_util.h"

namespace {

TEST(Determinism, PathTracerOneAndTwoThreadsGiveIdenticalExr) {
  auto scene = lighting::loadScene(testutil::sourcePath("scenes/cornell-box.json"));
  auto dir = testutil::tempDir("determinism");
  auto one = testutil::render(*scene, "path", 64, 64, 4, 7, 1);
  auto two = testutil::render(*scene, "path", 64, 64, 4, 7, 2);
  lighting::writeImage((dir / "one.exr").string(), one.image);
  // Written a second later: a time stamp in the header would make the files differ.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  lighting::writeImage((dir / "two.exr").string(), two.image);
  std::string a = testutil::fileBytes((dir / "one.exr").string()),
              b = testutil::fileBytes((dir / "two.exr").string());
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "EXR bytes differ between 1 and 2 threads";
  EXPECT_EQ(one.rays.total(), two.rays.total());
  // And a different seed really changes the image (the test can fail).
  auto other = testutil::render(*scene, "path", 64, 64, 4, 8, 2);
  EXPECT_GT(lighting::compareImages(other.image, one.image).rmse, 0.0);
}

}  // namespace
