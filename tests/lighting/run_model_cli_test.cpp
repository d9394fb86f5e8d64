// `ala run MODEL`: a framework model file run from the command line, with checkpoints every n
// steps, a resume from one, per-agent CSV and a final snapshot. A run interrupted after step 7
// (its last periodic checkpoint at step 5) and resumed gives the bytes of an uninterrupted run:
// the CSV, the snapshot and the final checkpoint, across thread counts.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/lighting/test_util.h"

namespace {

std::string bytesOf(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(RunModelCli, InterruptedAndResumedRunGivesTheBytesOfAnUninterruptedOne) {
  // A crowd on a periodic radius graph rebuilt every step: messages, random numbers, births
  // and deaths.
  auto dir = testutil::tempDir("run");
  std::string model = testutil::sourcePath("framework/examples/crowd.json");
  auto run = [&](const std::string& args) {
    testutil::CommandResult r = testutil::runAla("run " + model + " --seed 3 " + args);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.output;
  };
  const std::string collect = " --collect P:position,mood --collect-every 2";
  const std::string at = (dir / "").string();
  run("--steps 10 --threads 2 --checkpoint " + at + "full.ck --every 5 -o " + at + "full.csv --snapshot " +
      at + "full.json" + collect);
  // Interrupted: stopped after step 7, its CSV written to step 6, its last periodic checkpoint
  // at step 5 (the run to step 5 writes the same one).
  run("--steps 7 --threads 1 -o " + at + "cut.csv" + collect);
  run("--steps 5 --threads 1 --checkpoint " + at + "five.ck --every 5");
  EXPECT_NE(bytesOf(dir / "cut.csv"), bytesOf(dir / "full.csv"));
  run("--steps 10 --threads 2 --resume " + at + "five.ck --checkpoint " + at + "cut.ck --every 5 -o " + at +
      "cut.csv --snapshot " + at + "cut.json" + collect);
  EXPECT_TRUE(bytesOf(dir / "cut.csv") == bytesOf(dir / "full.csv")) << "CSV differs";
  EXPECT_TRUE(bytesOf(dir / "cut.json") == bytesOf(dir / "full.json")) << "snapshot differs";
  EXPECT_TRUE(bytesOf(dir / "cut.ck") == bytesOf(dir / "full.ck")) << "final checkpoint differs";
  EXPECT_GT(bytesOf(dir / "full.csv").size(), 1000u);
  // Step 0 is the state after the init behaviours (placed agents), not the defaults.
  EXPECT_EQ(bytesOf(dir / "full.csv").find("\n0,0,0,0,0,0\n"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "cut.ck.partial"));
}

TEST(RunModelCli, BadOptionsAreRefusedNamingThem) {
  auto dir = testutil::tempDir("bad");
  std::string model = testutil::sourcePath("framework/examples/crowd.json");
  testutil::CommandResult r = testutil::runAla("run " + model + " --steps 1 --collect Q -o x.csv");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("--collect: " + model + " has no agent type 'Q'"), std::string::npos) << r.output;
  std::string notCheckpoint = testutil::writeFile(dir / "not.ck", "hello");
  r = testutil::runAla("run " + model + " --steps 1 --resume " + notCheckpoint);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find(notCheckpoint), std::string::npos) << r.output;
}

}  // namespace
