// `ala simulate`: one snapshot set per phase, with the counts it reports; bad options are
// errors that name them.

#include <fstream>
#include <sstream>

#include "tests/lighting/test_util.h"

namespace {

std::string cornell() { return testutil::sourcePath("scenes/cornell-box.json"); }

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The count of PLY element `name` in the file's header (-1 if absent).
long plyCount(const std::string& path, const std::string& name) {
  std::istringstream in(slurp(path));
  for (std::string line; std::getline(in, line) && line != "end_header";)
    if (line.rfind("element " + name + " ", 0) == 0) return std::stol(line.substr(name.size() + 9));
  return -1;
}

TEST(SimulateCli, WritesOneSnapshotSetPerPhaseWithTheCountsItReports) {
  auto dir = testutil::tempDir("sim");
  testutil::CommandResult r = testutil::runAla(
      "simulate " + cornell() + " --agents 800 --threads 2 --seed 3 --snapshots " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["phases"], (nlohmann::json{"cast", "network", "deploy"}));
  ASSERT_EQ(j["steps"].size(), 3u);
  std::vector<std::string> csvLines;
  std::istringstream csv(slurp((dir / "steps.csv").string()));
  for (std::string l; std::getline(csv, l);) csvLines.push_back(l);
  ASSERT_EQ(csvLines.size(), 4u);
  EXPECT_EQ(csvLines[0].rfind(
                "step,phase,agents,sensors,penumbra.count,penumbra.value.mean,penumbra.value.std,", 0),
            0u)
      << csvLines[0];
  for (std::size_t k = 0; k < 3; ++k) {
    const nlohmann::json& s = j["steps"][k];
    const std::string stem =
        (dir / ("0" + std::to_string(k + 1) + "-" + s["phase"].get<std::string>())).string();
    const long agents = s["agents"].get<long>(), sensors = s["sensors"].get<long>();
    EXPECT_GT(agents, 500);
    EXPECT_EQ(plyCount(stem + ".agents.ply", "vertex"), agents);
    EXPECT_EQ(plyCount(stem + ".sensors.ply", "vertex"), sensors);
    EXPECT_EQ(plyCount(stem + ".network.ply", "edge"), s["network_edges"].get<long>());
    EXPECT_EQ(plyCount(stem + ".light_path.ply", "edge"), s["light_path_edges"].get<long>());
    nlohmann::json snap = testutil::readJson(stem + ".json");
    EXPECT_EQ(static_cast<long>(snap["agents"]["Agent"].size()), agents);
    EXPECT_EQ(csvLines[k + 1].rfind(std::to_string(k + 1) + "," + s["phase"].get<std::string>() + "," +
                                        std::to_string(agents) + "," + std::to_string(sensors) + ",",
                                    0),
              0u)
        << csvLines[k + 1];
    EXPECT_NE(slurp(stem + ".agents.ply").find("comment colour by crossings from 0 (blue) to "),
              std::string::npos);
  }
  // Networks appear with the network phase, sensors with the deployment.
  EXPECT_EQ(j["steps"][0]["network_edges"], 0);
  EXPECT_GT(j["steps"][1]["network_edges"].get<long>(), 0);
  EXPECT_EQ(j["steps"][1]["sensors"], 0);
  EXPECT_GT(j["steps"][2]["sensors"].get<long>(), 0);
  long perKind = 0;
  for (auto& [k, v] : j["steps"][2]["sensors_per_kind"].items()) perKind += v.get<long>();
  EXPECT_EQ(perKind, j["steps"][2]["sensors"].get<long>());
}

TEST(SimulateCli, UntilAPhaseStopsThereAndFormatsAreChosen) {
  auto dir = testutil::tempDir("sim-until");
  testutil::CommandResult r =
      testutil::runAla("simulate " + cornell() +
                       " --agents 300 --threads 2 --until network --format csv --snapshots " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  nlohmann::json j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["steps"].size(), 2u);
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "steps.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "01-cast.agents.ply"));
  EXPECT_FALSE(std::filesystem::exists(dir / "03-deploy.json"));
}

TEST(SimulateCli, BadOptionsNameThemselves) {
  auto dir = testutil::tempDir("sim-bad").string();
  auto expect = [&](const std::string& args, const std::string& message) {
    testutil::CommandResult r =
        testutil::runAla("simulate " + cornell() + " --agents 100 --snapshots " + dir + args);
    EXPECT_EQ(r.status, 1) << args;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
  };
  expect(" --steps 4", "--steps 4: the ALA swarm has 3 phases (cast, network, deploy)");
  expect(" --until deploi", "--until deploi: no phase 'deploi' (phases: cast, network, deploy)");
  expect(" --format ply,obj", "--format: unknown format 'obj' (expected ply, json, csv)");
  expect(" --color-by colour", "--color-by: PLY export: cannot colour by 'colour'");
}

}  // namespace
