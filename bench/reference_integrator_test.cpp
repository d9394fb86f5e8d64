// References rendered by bdpt or vcm (--reference-integrator) and vcm among the compared methods:
// tiny `error-time` runs through the command line, their JSON read back, and the ratios against
// vcm on synthetic curves.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "bench/bench.h"
#include "bench/error_time.h"
#include "bench/reference.h"
#include "bench/reference_test_util.h"
#include "lighting/app/registry.h"

namespace {

namespace fs = std::filesystem;

// A cache and an output folder of this test's own, removed at the end.
class ReferenceIntegrator : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("ala-reference-integrator-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    ::setenv("ALA_REFERENCE_CACHE", (root_ / "cache").c_str(), 1);
  }
  void TearDown() override {
    ::unsetenv("ALA_REFERENCE_CACHE");
    fs::remove_all(root_);
  }

  // `ala-bench error-time` on the caustics scene at 16x16, --quick, a 4-spp reference, with
  // `extra` options; returns the JSON it wrote.
  nlohmann::json errorTime(const std::vector<std::string>& extra) {
    CLI::App app;
    bench::registerErrorTime(app);
    std::vector<std::string> args = {
        "ala-bench", "error-time", std::string(ALA_SOURCE_DIR) + "/scenes/caustics.json",
        "--quick",   "--width",    "16",
        "--height",  "16",         "--reference-spp",
        "4",         "--out",      (root_ / "out").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    parse(app, args);
    std::ifstream in(root_ / "out" / "error-time-caustics-quick.json");
    return nlohmann::json::parse(in);
  }

  static void parse(CLI::App& app, std::vector<std::string> args) {
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    app.parse(static_cast<int>(argv.size()), argv.data());
  }

  fs::path root_;
};

// A vcm reference says so in the JSON (with vcm's settings) and has cache files of its own: a
// path-traced reference of the same scene, size and samples is rendered anew, not read from them.
TEST_F(ReferenceIntegrator, AVcmReferenceIsRecordedAndCachedApartFromThePathTracers) {
  const nlohmann::json vcm = errorTime({"--integrators", "path", "--reference-integrator", "vcm"});
  const nlohmann::json& ref = vcm["reference"];
  EXPECT_EQ(ref["integrator"], "vcm");
  EXPECT_EQ(ref["settings"]["alpha"], 0.75);
  EXPECT_FALSE(ref["cached"].get<bool>());
  const std::string vcmA = ref["halves"][0], vcmB = ref["halves"][1];
  EXPECT_NE(vcmA.find("-vcm-"), std::string::npos) << vcmA;
  EXPECT_TRUE(fs::exists(vcmA));
  EXPECT_TRUE(fs::exists(vcmB));

  const nlohmann::json path = errorTime({"--integrators", "path"});
  EXPECT_EQ(path["reference"]["integrator"], "path");
  EXPECT_FALSE(path["reference"]["cached"].get<bool>());  // rendered, not vcm's halves reused
  EXPECT_NE(path["reference"]["halves"][0], vcmA);
  EXPECT_NE(path["reference"]["halves"][1], vcmB);
  EXPECT_EQ(path["reference"]["halves"][0].get<std::string>().find("-vcm-"), std::string::npos);
  EXPECT_NE(path["reference"]["floor"], ref["floor"]);

  const nlohmann::json again = errorTime({"--integrators", "path", "--reference-integrator", "vcm"});
  EXPECT_TRUE(again["reference"]["cached"].get<bool>());
  EXPECT_EQ(again["reference"]["floor"], ref["floor"]);
}

// --integrators path,vcm: vcm's ladder is run and judged, and the ratios against vcm are there,
// null until ala and pm are run, with the reason.
TEST_F(ReferenceIntegrator, VcmIsAComparedMethod) {
  const nlohmann::json j = errorTime({"--integrators", "path,vcm"});
  EXPECT_EQ(j["integrators"], nlohmann::json::array({"path", "vcm"}));
  int vcmPoints = 0;
  for (const nlohmann::json& p : j["points"]) vcmPoints += p["integrator"] == "vcm";
  EXPECT_EQ(vcmPoints, 6);
  for (const char* kind : {"equal_error_time_ratio", "equal_time_error_ratio", "equal_error_memory_ratio"}) {
    ASSERT_TRUE(j[kind].contains("ala_over_vcm")) << kind;
    ASSERT_TRUE(j[kind].contains("pm_over_vcm")) << kind;
    EXPECT_TRUE(j[kind]["ala_over_vcm"].is_null()) << kind;
  }
  EXPECT_EQ(j["equal_error_time_ratio"]["read_at"]["ala_over_vcm"]["reason"], "not run: ala");
  EXPECT_EQ(j["equal_error_time_ratio"]["read_at"]["pm_over_vcm"]["reason"], "not run: pm");
}

// A value that is not an integrator is refused by the flag that took it, before anything renders.
TEST_F(ReferenceIntegrator, BadValuesAreRefusedNamingTheFlag) {
  const std::string scene = std::string(ALA_SOURCE_DIR) + "/scenes/caustics.json";
  auto refusal = [&](const std::vector<std::string>& extra) -> std::string {
    CLI::App app;
    bench::registerErrorTime(app);
    bench::registerPaper(app);
    std::vector<std::string> args = {"ala-bench"};
    args.insert(args.end(), extra.begin(), extra.end());
    try {
      parse(app, args);
    } catch (const CLI::ParseError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(refusal({"error-time", scene, "--reference-integrator", "ala"}).find("--reference-integrator"),
            std::string::npos);
  EXPECT_NE(refusal({"paper", scene, "--reference-integrator", "photon"}).find("--reference-integrator"),
            std::string::npos);
  EXPECT_NE(refusal({"error-time", scene, "--integrators", "path,vcmm"}).find("--integrators"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(root_ / "cache"));
  EXPECT_THROW(bench::loadReference(scene, 8, 8, 2, 1, {}, "pm"), std::invalid_argument);
}

// A vcm reference of crops renders only the crops' pixels, all in one render whose light
// sub-paths (one per judged pixel) serve every crop: byte for byte the crops of whole-film
// renders with that many light sub-paths, and the count is in its settings.
TEST_F(ReferenceIntegrator, AVcmReferenceOfCropsIsTheWholeFilmsPixelsWithItsLightPaths) {
  const std::string path = std::string(ALA_SOURCE_DIR) + "/scenes/caustics.json";
  const std::vector<bench::JudgeCrop> crops = bench::stratifiedCrops(32, 32, 4, 8, 3);
  const bench::Reference r = bench::loadReference(path, 32, 32, 4, 2, crops, "vcm");
  auto scene = lighting::loadScene(path);
  EXPECT_EQ(bench::cropLightPaths(crops, 32, 32), 4 * 8 * 8);
  EXPECT_EQ(r.settings["light_paths"], 4 * 8 * 8);
  bench::expectCropsOfTheHalves(r, *scene, "vcm", 32, 32, crops, {{"light_paths", 4 * 8 * 8}});
  EXPECT_NE(r.pathA.find("-crops4x8-"), std::string::npos) << r.pathA;
  EXPECT_NE(r.pathA.find("-vcm-"), std::string::npos) << r.pathA;
  EXPECT_EQ(r.cropFloors.size(), 4u);
}

// bdpt and vcm ladders: iterations doubling from render.spp / 8 (--quick: / 16).
TEST(ErrorTime, BidirectionalLaddersDoubleTheirIterations) {
  auto scene = lighting::loadScene(std::string(ALA_SOURCE_DIR) + "/scenes/caustics.json");
  for (const char* name : {"bdpt", "vcm"}) {
    auto full = bench::ladder(*scene, name, false), quick = bench::ladder(*scene, name, true);
    ASSERT_EQ(full.size(), 7u);
    ASSERT_EQ(quick.size(), 6u);
    EXPECT_EQ(full.front().spp, 4);
    EXPECT_EQ(full.back().spp, 256);
    EXPECT_EQ(quick.front().spp, 2);
    EXPECT_EQ(quick.back().spp, 64);
    EXPECT_EQ(full.front().photons, 0);
  }
}

// The ratios against vcm are read as the others are: pm = 1/t, ala = 2/t, vcm = 4/t at
// t = 1 .. 64. At equal error ala needs half vcm's time and pm a quarter; at equal time their
// errors are a half and a quarter of vcm's.
TEST(ErrorTime, RatiosAgainstVcmAreReadAsTheOthers) {
  bench::Curves c;
  c.integrators = {"pm", "ala", "vcm"};
  c.reference.floor = 1e-6;
  for (auto [name, k] : {std::pair{"pm", 1.0}, {"ala", 2.0}, {"vcm", 4.0}})
    for (double t : {1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0}) {
      bench::LadderPoint p;
      p.integrator = name;
      p.run.seconds = t;
      p.run.budget = {{"spp", 1}};
      p.run.memoryBytes = name == std::string("vcm") ? 400 : 100;
      p.score.relmse = k / t;
      p.score.judgement = bench::judgeAgainstFloor(k / t, 1e-6, 1024, name);
      c.points.push_back(p);
    }
  std::vector<std::string> refusals;
  const nlohmann::json time = bench::equalErrorTimeRatios(c, refusals);
  EXPECT_NEAR(time["ala_over_vcm"].get<double>(), 0.5, 1e-9);
  EXPECT_NEAR(time["pm_over_vcm"].get<double>(), 0.25, 1e-9);
  EXPECT_NEAR(time["ala_over_pm"].get<double>(), 2.0, 1e-9);
  EXPECT_TRUE(time["read_at"]["ala_over_vcm"]["seconds"].contains("vcm"));
  const nlohmann::json error = bench::equalTimeErrorRatios(c, refusals);
  EXPECT_NEAR(error["ala_over_vcm"].get<double>(), 0.5, 1e-9);
  EXPECT_NEAR(error["pm_over_vcm"].get<double>(), 0.25, 1e-9);
  EXPECT_NEAR(bench::equalErrorMemoryRatios(c)["ala_over_vcm"].get<double>(), 0.25, 1e-9);
  EXPECT_TRUE(refusals.empty());
}

}  // namespace
