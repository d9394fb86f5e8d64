// `mpirun -np 2 ala render` gives the bytes one process gives (docs/distributed.md): the photon
// and agent casting split by index range and joined in rank order, the tiles dealt round robin
// and gathered on rank 0, for path, pm and ala, with one and two threads per rank. Registered
// only when the build has MPI and CMake found mpiexec (tests/CMakeLists.txt).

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
  if (integrator != "path") a += " --photons 20000";
  if (integrator == "ala") a += " --agents 2500";
  return a;
}

void expectSameBytesOverRanks(const std::string& integrator) {
  auto dir = testutil::tempDir(integrator);
  const std::string one = (dir / "one.exr").string();
  auto r = testutil::runAla(renderArgs(integrator, one, 2) + " --stats " + (dir / "one.json").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string reference = mpitest::fileBytes(one);
  ASSERT_GT(reference.size(), 1000u);
  for (int threads : {1, 2}) {
    const std::string two = (dir / ("two-" + std::to_string(threads) + ".exr")).string();
    const std::string stats = (dir / ("two-" + std::to_string(threads) + ".json")).string();
    r = mpitest::runShell(mpitest::mpirun(2) + renderArgs(integrator, two, threads) + " --stats " + stats);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(mpitest::fileBytes(two) == reference)
        << integrator << ": the EXR of 2 ranks x " << threads << " threads differs from one process's";
    // Rank 0 wrote the stats: every rank's times, and the rays of the whole image.
    nlohmann::json s = testutil::readJson(stats), s1 = testutil::readJson((dir / "one.json").string());
    ASSERT_TRUE(s.contains("ranks")) << s.dump(2);
    ASSERT_EQ(s["ranks"].size(), 2u);
    for (int k = 0; k < 2; ++k) {
      EXPECT_EQ(s["ranks"][k]["rank"], k);
      EXPECT_EQ(s["ranks"][k]["threads"], threads);
      EXPECT_GE(s["ranks"][k]["comm_s"].get<double>(), 0.0);
      EXPECT_GT(s["ranks"][k]["render_s"].get<double>(), 0.0);
    }
    EXPECT_EQ(s["rays"]["total"], s1["rays"]["total"]);
    EXPECT_EQ(s["rays"]["camera"], 32 * 24 * 2);
    EXPECT_FALSE(s1.contains("ranks"));
  }
}

TEST(Mpi, PathExrIsTheSameOnOneAndTwoRanks) { expectSameBytesOverRanks("path"); }
TEST(Mpi, PmExrIsTheSameOnOneAndTwoRanks) { expectSameBytesOverRanks("pm"); }
TEST(Mpi, AlaExrIsTheSameOnOneAndTwoRanks) { expectSameBytesOverRanks("ala"); }

// The check can fail: another seed over two ranks gives other bytes.
TEST(Mpi, AnotherSeedOverTwoRanksGivesAnotherImage) {
  auto dir = testutil::tempDir("seed");
  const std::string a = (dir / "a.exr").string(), b = (dir / "b.exr").string();
  ASSERT_EQ(testutil::runAla(renderArgs("path", a, 1)).status, 0);
  std::string args = renderArgs("path", b, 1);
  args.replace(args.find("--seed 5"), 8, "--seed 6");
  auto r = mpitest::runShell(mpitest::mpirun(2) + args);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(mpitest::fileBytes(a) == mpitest::fileBytes(b));
}

TEST(Mpi, CommandsThatDoNotSplitRefuseSeveralRanks) {
  auto r = mpitest::runShell(mpitest::mpirun(2) + "info " + testutil::sourcePath("scenes/cornell-box.json"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("ala info runs in one process; only render and sweep split their work over ranks"),
            std::string::npos)
      << r.output;
}

TEST(Mpi, AovLayersAreRefusedOverSeveralRanks) {
  auto dir = testutil::tempDir("aov");
  auto r = mpitest::runShell(mpitest::mpirun(2) + renderArgs("path", (dir / "a.exr").string(), 1) +
                             " --aov albedo");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("--aov: the AOV layers are not gathered over several ranks yet"), std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "a.exr"));
}

}  // namespace
