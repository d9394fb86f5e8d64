// The integrator contract for bdpt and vcm: the same bytes on one and two threads, the
// settings refused at their JSON path, the statistics every integrator writes, AOV layers,
// interrupts (before the first iteration: no image; during the render: a partial image).

#include <atomic>
#include <chrono>
#include <thread>

#include "framework/core/strict_json.h"
#include "lighting/app/registry.h"
#include "lighting/core/interrupt.h"
#include "lighting/film/image.h"
#include "tests/lighting/test_util.h"

namespace {

std::unique_ptr<lighting::Scene> cornell() {
  return lighting::loadScene(testutil::sourcePath("scenes/cornell-box.json"));
}

class BidirContract : public ::testing::TestWithParam<std::string> {};

// The glass ball too: delta vertices on both sides, splats from light paths through it.
TEST_P(BidirContract, OneAndTwoThreadsGiveIdenticalImages) {
  auto scene = cornell();
  auto one = testutil::render(*scene, GetParam(), 40, 40, 4, 7, 1);
  auto two = testutil::render(*scene, GetParam(), 40, 40, 4, 7, 2);
  ASSERT_EQ(one.image.pixels.size(), two.image.pixels.size());
  EXPECT_TRUE(std::equal(one.image.pixels.begin(), one.image.pixels.end(), two.image.pixels.begin()))
      << GetParam() << ": the image differs between 1 and 2 threads";
  EXPECT_EQ(one.rays.total(), two.rays.total());
  EXPECT_GT(testutil::meanLuminance(one.image), 0.1);
  auto other = testutil::render(*scene, GetParam(), 40, 40, 4, 8, 2);
  EXPECT_GT(lighting::compareImages(other.image, one.image).rmse, 0.0);
}

TEST_P(BidirContract, StatsCarryTimesMemoryRaysAndIterations) {
  auto scene = cornell();
  auto r = testutil::render(*scene, GetParam(), 16, 16, 3, 1);
  const nlohmann::json& s = r.stats;
  EXPECT_EQ(s["integrator"], GetParam());
  EXPECT_EQ(s["iterations"], 3);
  EXPECT_EQ(s["light_paths_per_iteration"], 256);
  for (const char* key : {"total_s", "prepare_s", "render_s", "light_s", "camera_s"})
    EXPECT_GE(s["time"][key].get<double>(), 0.0) << key;
  EXPECT_GT(s["memory"]["light_vertices_bytes"].get<std::uint64_t>(), 0u);
  EXPECT_GT(s["memory"]["total_bytes"].get<std::uint64_t>(), s["memory"]["film_bytes"].get<std::uint64_t>());
  EXPECT_EQ(s["rays"]["camera"], 16 * 16 * 3);
  EXPECT_GT(s["rays"]["shadow"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(s.contains("radius"), GetParam() == "vcm");
  EXPECT_FALSE(s.contains("partial"));
  EXPECT_EQ(s["settings"]["strategy"], "mis");
}

TEST_P(BidirContract, AovLayersComeFromTheCameraSide) {
  auto scene = cornell();
  lighting::RenderOptions o = testutil::renderOptions(16, 16, 2, 1, 0, 8);
  o.aovs = lighting::AovSelection::parse("albedo,normal,depth");
  auto r = lighting::makeIntegrator(GetParam(), *scene)->render(*scene, o);
  ASSERT_EQ(r.aovs.size(), 3u);
  EXPECT_EQ(r.aovs[0].name, "albedo");
  EXPECT_GT(r.aovs[2].at(8 * 16 + 8, 0), 0.0f);  // the depth of the box's back wall
}

TEST_P(BidirContract, StoppedBeforeAnIterationReturnsNoImage) {
  auto scene = cornell();
  std::atomic<bool> stop{true};
  lighting::RenderOptions o = testutil::renderOptions(8, 8, 1, 1, 0, 8);
  o.stop = &stop;
  try {
    lighting::makeIntegrator(GetParam(), *scene)->render(*scene, o);
    FAIL() << "a stopped render returned";
  } catch (const lighting::Interrupted& e) {
    EXPECT_STREQ(e.what(), "tracing light sub-paths");
  }
}

TEST_P(BidirContract, StoppedDuringTheRenderKeepsTheIterationsDone) {
  auto scene = cornell();
  std::atomic<bool> stop{false};
  lighting::RenderOptions o = testutil::renderOptions(64, 64, 100000, 1, 2, 8);
  o.stop = &stop;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    stop = true;
  });
  const auto t0 = std::chrono::steady_clock::now();
  auto r = lighting::makeIntegrator(GetParam(), *scene)->render(*scene, o);
  stopper.join();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  EXPECT_TRUE(r.partial);
  EXPECT_EQ(r.stats["partial"], true);
  EXPECT_LT(r.stats["iterations"].get<int>(), 100000);
  EXPECT_GT(testutil::meanLuminance(r.image), 0.1);  // the iterations done are in the image
}

INSTANTIATE_TEST_SUITE_P(Bidirectional, BidirContract, ::testing::Values("bdpt", "vcm"));

// The message of makeIntegrator(name, settings) for a bad settings object.
std::string refusal(const std::string& integrator, const nlohmann::json& settings) {
  try {
    lighting::makeIntegrator(integrator, settings);
  } catch (const framework::json::InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(BidirSettings, BadValuesAreRefusedAtTheirPath) {
  EXPECT_EQ(refusal("vcm", {{"alpha", 1.5}}), "settings: vcm.alpha: expected a number in [0, 1], got 1.5");
  EXPECT_EQ(refusal("vcm", {{"radius_factor", 0}}),
            "settings: vcm.radius_factor: expected a number in [1e-06, 0.5], got 0");
  EXPECT_EQ(refusal("bdpt", {{"radius_factor", 0.01}}),
            "settings: bdpt.radius_factor: unknown key (nothing reads it; check the spelling)");
  EXPECT_EQ(refusal("bdpt", {{"strategy", "merge"}}),
            "settings: bdpt.strategy: expected \"mis\", \"s=K\" (K in 0-99), \"t=K\" (K in 1-99)");
  EXPECT_EQ(
      refusal("vcm", {{"strategy", "t=0"}}),
      "settings: vcm.strategy: expected \"mis\", \"s=K\" (K in 0-99), \"t=K\" (K in 1-99) or \"merge\"");
  EXPECT_EQ(refusal("vcm", {{"strategy", "s=2"}, {"alpha", 0.5}, {"radius_factor", 0.01}}), "accepted");
  EXPECT_EQ(refusal("bdpt", {{"light_paths", -1}}),
            "settings: bdpt.light_paths: expected an integer in [0, 268435456], got -1");
  auto settings = lighting::makeIntegrator("vcm", {{"alpha", 0.5}})->settings();
  EXPECT_EQ(
      settings,
      nlohmann::json({{"strategy", "mis"}, {"light_paths", 0}, {"alpha", 0.5}, {"radius_factor", 0.003}}));
}

}  // namespace
