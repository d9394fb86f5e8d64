// `ala sweep` over two ranks writes the CSV one process writes (but the measured columns), and
// refuses a bad parameter path before any work.

#include <sstream>

#include "tests/mpi/mpi_util.h"

namespace {

// The CSV without its measured columns: time_s, and memory_bytes (it includes what Embree
// allocated for the BVH, which varies from run to run even on one thread).
std::vector<std::vector<std::string>> withoutTimes(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> measured;  // last first
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    if (rows.empty())
      for (std::size_t i = cells.size(); i-- > 0;)
        if (cells[i] == "time_s" || cells[i] == "memory_bytes") measured.push_back(i);
    for (std::size_t i : measured)
      if (i < cells.size()) cells.erase(cells.begin() + static_cast<std::ptrdiff_t>(i));
    rows.push_back(cells);
  }
  return rows;
}

// Four members: spp 1 and 2, two runs each, of a 16x16 path-traced Cornell box.
const std::string kStudy =
    " --param film.width=16 --param film.height=16 --param render.integrator=path "
    "--param render.spp=1,2 --runs 2 --threads 1";

TEST(Mpi, SweepCsvIsTheSameOnOneAndTwoRanks) {
  auto dir = testutil::tempDir("sweep");
  const std::string scene = testutil::sourcePath("scenes/cornell-box.json");
  const std::string one = (dir / "one.csv").string(), two = (dir / "two.csv").string();
  auto r = testutil::runAla("sweep " + scene + kStudy + " -o " + one);
  ASSERT_EQ(r.status, 0) << r.output;
  r = testutil::runCommand(mpitest::mpirun(2) + "sweep " + scene + kStudy + " -o " + two);
  ASSERT_EQ(r.status, 0) << r.output;
  auto a = withoutTimes(one), b = withoutTimes(two);
  ASSERT_EQ(a.size(), 5u);  // the header and four members
  EXPECT_EQ(a[0], (std::vector<std::string>{"member", "film.width", "film.height", "render.integrator",
                                            "render.spp", "run", "seed", "mean_luminance"}));
  EXPECT_EQ(a, b) << "the CSV of 2 ranks differs from one process's";
  // Member order, the seeds (the scene's render.seed is 1), and figures that tell members apart.
  for (int m = 0; m < 4; ++m) {
    EXPECT_EQ(a[1 + m][0], std::to_string(m));
    EXPECT_EQ(a[1 + m][4], m < 2 ? "1" : "2");
    EXPECT_EQ(a[1 + m][6], m % 2 ? "2" : "1");
  }
  EXPECT_NE(a[1][7], a[2][7]) << "two seeds gave the same image";
  EXPECT_NE(a[1][7], a[3][7]) << "1 and 2 spp gave the same image";
}

TEST(Mpi, SweepRefusesABadPathBeforeAnyWork) {
  auto dir = testutil::tempDir("sweep-bad");
  const std::string out = (dir / "s.csv").string();
  auto r =
      testutil::runCommand(mpitest::mpirun(2) + "sweep " + testutil::sourcePath("scenes/cornell-box.json") +
                           " --param render.agentz=1,2 -o " + out);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("--param 'render.agentz': "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("has no 'agentz' at render"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  // A value of the right type that the scene refuses: named with its member, before any work.
  r = testutil::runAla("sweep " + testutil::sourcePath("scenes/cornell-box.json") +
                       " --param render.spp=4,0 -o " + out);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("cornell-box.json: member 1 (render.spp=0): render.spp: expected an integer"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
