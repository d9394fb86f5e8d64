// The `ala` program as a user runs it: exit codes, messages, the files it writes (and does
// not write when the input is bad).

#include <sys/wait.h>

#include <array>
#include <cstdio>

#include "tests/lighting/test_util.h"

namespace {

using testutil::CommandResult;
CommandResult run(const std::string& args) { return testutil::runAla(args); }

std::string cornell() { return testutil::sourcePath("scenes/cornell-box.json"); }

TEST(Cli, RenderWritesExrPngAndStats) {
  auto dir = testutil::tempDir("cli-render");
  std::string exr = (dir / "sub" / "cb.exr").string(), stats = (dir / "cb.json").string();
  CommandResult r = run("render " + cornell() +
                        " --integrator path --spp 2 --width 40 --height 30 --threads 2 --seed 9 -o " + exr +
                        " --stats " + stats);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(std::filesystem::is_regular_file(exr));
  EXPECT_TRUE(std::filesystem::is_regular_file((dir / "sub" / "cb.png")));
  EXPECT_NE(r.output.find("wrote " + exr), std::string::npos) << r.output;
  auto s = testutil::readJson(stats);
  EXPECT_EQ(s["integrator"], "path");
  EXPECT_EQ(s["threads"], 2);
  EXPECT_EQ(s["seed"], 9);
  EXPECT_EQ(s["width"], 40);
  EXPECT_EQ(s["height"], 30);
  EXPECT_EQ(s["spp"], 2);
  for (const char* k : {"total_s", "prepare_s", "render_s"}) EXPECT_TRUE(s["time"][k].is_number()) << k;
  EXPECT_EQ(s["memory"]["film_bytes"], 40 * 30 * 12);
  std::uint64_t sum = 0;
  for (auto& [k, v] : s["memory"].items())
    if (k != "total_bytes") sum += v.get<std::uint64_t>();
  EXPECT_EQ(s["memory"]["total_bytes"].get<std::uint64_t>(), sum);
  EXPECT_EQ(s["rays"]["camera"], 40 * 30 * 2);
  EXPECT_GT(s["rays"]["shadow"].get<std::uint64_t>(), 0u);
  EXPECT_GT(s["rays"]["indirect"].get<std::uint64_t>(), 0u);
  EXPECT_TRUE(s["skipped"].is_array());
}

TEST(Cli, CompareReportsMetricsAsJson) {
  auto dir = testutil::tempDir("cli-compare");
  std::string a = (dir / "a.exr").string(), b = (dir / "b.exr").string();
  ASSERT_EQ(
      run("render " + cornell() + " --integrator path --spp 1 --width 16 --height 16 --seed 1 -q -o " + a)
          .status,
      0);
  ASSERT_EQ(
      run("render " + cornell() + " --integrator path --spp 1 --width 16 --height 16 --seed 2 -q -o " + b)
          .status,
      0);
  CommandResult same = run("compare " + a + " " + a);
  ASSERT_EQ(same.status, 0) << same.output;
  auto js = nlohmann::json::parse(same.output);
  EXPECT_EQ(js["rmse"], 0.0);
  EXPECT_EQ(js["relmse"], 0.0);
  EXPECT_EQ(js["nonfinite_pixels"], 0);
  CommandResult diff = run("compare " + a + " " + b);
  ASSERT_EQ(diff.status, 0) << diff.output;
  auto jd = nlohmann::json::parse(diff.output);
  EXPECT_GT(jd["rmse"].get<double>(), 0.0);
  EXPECT_GT(jd["relmse"].get<double>(), 0.0);
  EXPECT_EQ(run("compare " + a + " " + b + " --max-relmse 1e-12").status, 1);
}

TEST(Cli, BadSceneFailsWithPathAndWritesNothing) {
  auto dir = testutil::tempDir("cli-bad");
  std::string scene = testutil::writeFile(dir / "bad.json", R"({"camera": {"position": [0,0,0]}})");
  std::string exr = (dir / "never.exr").string();
  CommandResult r = run("render " + scene + " -q -o " + exr);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("ala: error: " + scene + ": camera: missing required key 'look_at'"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(exr));
  EXPECT_FALSE(std::filesystem::exists(dir / "never.png"));
}

TEST(Cli, BadArgumentsAreRejected) {
  auto dir = testutil::tempDir("cli-args");
  std::string exr = (dir / "x.exr").string();
  CommandResult negative = run("render " + cornell() + " --spp -3 -o " + exr);
  EXPECT_NE(negative.status, 0);
  EXPECT_NE(negative.output.find("--spp"), std::string::npos) << negative.output;
  CommandResult huge = run("render " + cornell() + " --width 100000 -o " + exr);
  EXPECT_NE(huge.status, 0);
  EXPECT_NE(huge.output.find("--width"), std::string::npos) << huge.output;
  CommandResult noAgents = run("render " + cornell() + " --integrator ala --agents 0 -o " + exr);
  EXPECT_NE(noAgents.status, 0);
  EXPECT_NE(noAgents.output.find("--agents"), std::string::npos) << noAgents.output;
  CommandResult unknown = run("render " + cornell() + " --integrator nonsense -q -o " + exr);
  EXPECT_EQ(unknown.status, 1);
  EXPECT_NE(unknown.output.find("unknown integrator 'nonsense'"), std::string::npos) << unknown.output;
  CommandResult ext = run("render " + cornell() + " -q -o " + (dir / "x.jpg").string());
  EXPECT_EQ(ext.status, 1);
  EXPECT_NE(ext.output.find("expected a path ending in .exr"), std::string::npos) << ext.output;
  EXPECT_FALSE(std::filesystem::exists(exr));
  CommandResult missing = run("compare " + (dir / "nope.exr").string() + " " + (dir / "nope2.exr").string());
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.output.find("cannot read image"), std::string::npos) << missing.output;
}

TEST(Cli, EverySubcommandHasHelp) {
  for (const char* sub : {"", "render ", "compare ", "info ", "simulate ", "show ", "ludd "}) {
    CommandResult r = run(std::string(sub) + "--help");
    EXPECT_EQ(r.status, 0) << sub;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << sub << r.output;
  }
}

}  // namespace
