// `mpirun -np 2 ala render` gives the bytes one process gives (docs/distributed.md): the photon
// and agent casting split by index range and joined in rank order, the tiles dealt round robin
// and gathered on rank 0 (with the AOV layers), the ALA deployment split by agent range and
// joined, for path, pm, ala, bdpt and vcm, with one and two threads per rank; the stats' pixel-loop counts
// summed over the ranks are those of one process. Registered
// only when the build has MPI and CMake found mpiexec (tests/CMakeLists.txt).

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "tests/mpi/mpi_util.h"

namespace {

// A small render of the Cornell box (glass ball: caustic photons too; 32x24: six tiles, some
// partial, dealt 3 and 3), its counts split unevenly over two ranks (20,000 photons: 10
// blocks; 2,500 agents: 3 share blocks).
std::string renderArgs(const std::string& integrator, const std::string& out, int threads) {
  std::string a = "render " + testutil::sourcePath("scenes/cornell-box.json") + " --integrator " +
                  integrator + " --width 32 --height 24 --spp 2 --seed 5 -q --threads " +
                  std::to_string(threads) + " -o " + out;
  if (integrator == "pm" || integrator == "ala") a += " --photons 20000";
  if (integrator == "ala") a += " --agents 2500";
  if (integrator == "ala-path") a += " --agents 2500 --photons 20000";
  return a;
}

// The stats' counts of the pixel loop that do not depend on how the tiles are dealt: the
// irradiance cache's lookups (pm, ala) and the ALA oracles' answers, summed over the ranks.
nlohmann::json pixelLoopCounts(const nlohmann::json& s) {
  nlohmann::json c = nlohmann::json::object();
  if (s.contains("irradiance_cache")) {
    c["lookups_interpolated"] = s["irradiance_cache"]["lookups_interpolated"];
    c["lookups_uncached"] = s["irradiance_cache"]["lookups_uncached"];
  }
  if (s.contains("oracle")) {
    c["shadow"] = s["oracle"]["shadow"];
    c["irradiance_recomputed"] = s["oracle"]["irradiance"]["recomputed"];
    c["irradiance_interpolated"] = s["oracle"]["irradiance"]["interpolated"];
  }
  if (s.contains("guide")) {  // ala-path: its guide field and what the pixel loop did with it
    c["guide"] = s["guide"];
    c["roulette"] = s["roulette"];
  }
  return c;
}

// The integrators' own phases in every rank's entry of the stats (TileIntegrator::rankPhaseTimes).
std::vector<std::string> rankPhases(const std::string& integrator) {
  if (integrator == "ala")
    return {"cast_s", "network_s", "deploy_s", "irradiance_refine_s", "cache_s", "caustic_s"};
  if (integrator == "pm") return {"cast_s", "maps_s", "cache_s"};
  if (integrator == "ala-path") return {"cast_s", "caustic_s", "guide_s"};
  if (integrator == "bdpt" || integrator == "vcm") return {"light_s", "grid_s", "camera_s"};
  return {};
}

// One process with 2 threads against each (ranks, threads) layout.
void expectSameBytesOverRanks(const std::string& integrator,
                              const std::vector<std::pair<int, int>>& layouts) {
  auto dir = testutil::tempDir(integrator);
  const std::string one = (dir / "one.exr").string();
  auto r = testutil::runAla(renderArgs(integrator, one, 2) + " --stats " + (dir / "one.json").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string reference = testutil::fileBytes(one);
  ASSERT_GT(reference.size(), 1000u);
  const nlohmann::json s1 = testutil::readJson((dir / "one.json").string());
  EXPECT_FALSE(s1.contains("ranks"));
  if (integrator == "pm" || integrator == "ala") {
    ASSERT_GT(pixelLoopCounts(s1).size(), 0u);
    EXPECT_GT(s1["irradiance_cache"]["lookups_interpolated"].get<std::uint64_t>(), 0u);
  }
  for (const auto& [ranks, threads] : layouts) {
    const std::string name = std::to_string(ranks) + "x" + std::to_string(threads);
    const std::string exr = (dir / (name + ".exr")).string(), stats = (dir / (name + ".json")).string();
    r = testutil::runCommand(mpitest::mpirun(ranks) + renderArgs(integrator, exr, threads) + " --stats " +
                             stats);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(testutil::fileBytes(exr) == reference)
        << integrator << ": the EXR of " << ranks << " ranks x " << threads
        << " threads differs from one process's";
    // Rank 0 wrote the stats: every rank's times, the rays of the whole image, and the pixel
    // loop's counts summed over the ranks (those of one process).
    nlohmann::json s = testutil::readJson(stats);
    ASSERT_TRUE(s.contains("ranks")) << s.dump(2);
    ASSERT_EQ(s["ranks"].size(), static_cast<std::size_t>(ranks));
    for (int k = 0; k < ranks; ++k) {
      EXPECT_EQ(s["ranks"][k]["rank"], k);
      EXPECT_EQ(s["ranks"][k]["threads"], threads);
      EXPECT_GE(s["ranks"][k]["comm_s"].get<double>(), 0.0);
      EXPECT_GT(s["ranks"][k]["render_s"].get<double>(), 0.0);
      for (const std::string& phase : rankPhases(integrator))
        EXPECT_GE(s["ranks"][k][phase].get<double>(), 0.0) << phase;
    }
    if (integrator == "ala") {
      for (int k = 0; k < ranks; ++k) EXPECT_GT(s["ranks"][k]["deploy_s"].get<double>(), 0.0);
    }
    EXPECT_EQ(s["rays"]["total"], s1["rays"]["total"]);
    EXPECT_EQ(s["rays"]["camera"], 32 * 24 * 2);
    EXPECT_EQ(pixelLoopCounts(s), pixelLoopCounts(s1)) << name;
    if (integrator == "ala") {  // the deployment joined over the ranks: the sensors one process deploys
      EXPECT_EQ(s["ala"]["sensors"], s1["ala"]["sensors"]);
      EXPECT_EQ(s["ala"]["sensors_per_kind"], s1["ala"]["sensors_per_kind"]);
      EXPECT_EQ(s["ala"]["network_edges"], s1["ala"]["network_edges"]);
    }
  }
}

TEST(Mpi, PathExrIsTheSameOnOneAndTwoRanks) { expectSameBytesOverRanks("path", {{2, 1}, {2, 2}}); }
TEST(Mpi, PmExrIsTheSameOnOneAndTwoRanks) { expectSameBytesOverRanks("pm", {{2, 1}, {2, 2}}); }
// bdpt and vcm: each iteration's light blocks (768 paths: three blocks of 256) shared by every
// rank, the tiles dealt round robin; over two ranks and over three (a block each).
TEST(Mpi, BdptExrIsTheSameOnOneAndTwoRanks) { expectSameBytesOverRanks("bdpt", {{2, 1}, {3, 1}}); }
TEST(Mpi, VcmExrIsTheSameOnOneAndTwoRanks) { expectSameBytesOverRanks("vcm", {{2, 2}, {3, 1}}); }
// Three ranks too: the 2,500 casts one block each, the agents' deployment in blocks of 256
// agents dealt over three ranks.
TEST(Mpi, AlaExrIsTheSameOnOneTwoAndThreeRanks) { expectSameBytesOverRanks("ala", {{2, 2}, {3, 1}}); }
// The casts and the caustic photons split over the ranks and joined; the guide built on each.
TEST(Mpi, AlaPathExrIsTheSameOnOneAndTwoRanks) { expectSameBytesOverRanks("ala-path", {{2, 1}, {3, 1}}); }

// The check can fail: another seed over two ranks gives other bytes.
TEST(Mpi, AnotherSeedOverTwoRanksGivesAnotherImage) {
  auto dir = testutil::tempDir("seed");
  const std::string a = (dir / "a.exr").string(), b = (dir / "b.exr").string();
  ASSERT_EQ(testutil::runAla(renderArgs("path", a, 1)).status, 0);
  std::string args = renderArgs("path", b, 1);
  args.replace(args.find("--seed 5"), 8, "--seed 6");
  auto r = testutil::runCommand(mpitest::mpirun(2) + args);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(testutil::fileBytes(a) == testutil::fileBytes(b));
}

TEST(Mpi, CommandsThatDoNotSplitRefuseSeveralRanks) {
  auto r =
      testutil::runCommand(mpitest::mpirun(2) + "info " + testutil::sourcePath("scenes/cornell-box.json"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("ala info runs in one process; only render and sweep split their work over ranks"),
            std::string::npos)
      << r.output;
}

// The AOV layers are gathered on rank 0 like the film: the multi-layer EXR and every layer's PNG
// are the bytes of one process (ala: every oracle layer carries decisions).
TEST(Mpi, AovLayersAreTheSameOnOneAndTwoRanks) {
  auto dir = testutil::tempDir("aov");
  std::filesystem::create_directories(dir / "one");
  std::filesystem::create_directories(dir / "two");
  auto r = testutil::runAla(renderArgs("ala", (dir / "one" / "a.exr").string(), 2) + " --aov all");
  ASSERT_EQ(r.status, 0) << r.output;
  r = testutil::runCommand(mpitest::mpirun(2) + renderArgs("ala", (dir / "two" / "a.exr").string(), 1) +
                           " --aov all");
  ASSERT_EQ(r.status, 0) << r.output;
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir / "one"))
    files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  // The EXR, the beauty PNG, albedo, normal, depth and the six oracle shares.
  ASSERT_EQ(files.size(), 11u);
  for (const std::string& f : files) {
    const std::string a = testutil::fileBytes((dir / "one" / f).string());
    ASSERT_GT(a.size(), 100u) << f;
    EXPECT_TRUE(a == testutil::fileBytes((dir / "two" / f).string())) << f << " differs over 2 ranks";
  }
}

// A crop over two ranks: its tiles (a crop not on the tile grid, 2 x 2 tiles) dealt and gathered
// like the film's, with its AOV layers: the bytes of one process.
TEST(Mpi, ACropIsTheSameOnOneAndTwoRanks) {
  auto dir = testutil::tempDir("crop");
  const std::string one = (dir / "one.exr").string(), two = (dir / "two.exr").string();
  const std::string crop = " --crop 3,2,29,21 --aov depth";
  auto r = testutil::runAla(renderArgs("pm", one, 2) + crop);
  ASSERT_EQ(r.status, 0) << r.output;
  r = testutil::runCommand(mpitest::mpirun(2) + renderArgs("pm", two, 1) + crop);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string a = testutil::fileBytes(one);
  ASSERT_GT(a.size(), 100u);
  EXPECT_TRUE(a == testutil::fileBytes(two)) << "the crop differs over 2 ranks";
}

}  // namespace
