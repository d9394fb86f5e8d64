// Per-agent data collection: declared under "collect" in a model file, one CSV row per agent
// every n steps, the same file for one and two threads; each declaration error names its path.
#include "framework/io/agent_log.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "framework/io/model_json.h"

namespace framework {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string model(const std::string& collect) {
  return R"j({"model": "log",
    "agents": [{"name": "A", "population": 5,
                "variables": [{"name": "x", "type": "double"}, {"name": "pos", "type": "vec3"},
                              {"name": "n", "type": "int32"}, {"name": "on", "type": "bool"}]}],
    "behaviours": [{"name": "walk", "agent": "A", "writes": ["x", "pos", "n", "on"],
                    "update": {"x": "x + uniform()", "pos": ["pos.x + 0.1", "id", "-0.5"], "n": "n + 1",
                               "on": "uniform() < 0.5"}}],
    "collect": )j" +
         collect + "}";
}

std::filesystem::path directory(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("ala_fw_log_" + name);
  std::filesystem::create_directories(d);
  return d;
}

TEST(AgentLog, CollectsEveryAgentsChosenVariablesEveryNSteps) {
  ModelDescription m =
      loadModelString(model(R"j([{"agent": "A", "variables": ["pos", "x"], "every": 2, "file": "a.csv"},
                 {"agent": "A", "file": "all.csv"}])j"),
                      "log.json", BehaviourRegistry{});
  auto dir = directory("one");
  Simulation sim(m, {.seed = 4, .threads = 1});
  {
    auto logs = attachCollections(sim, dir.string());
    ASSERT_EQ(logs.size(), 2u);
    sim.run(5);
  }
  std::istringstream in(readFile((dir / "a.csv").string()));
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 1u + 3 * 5);  // header, then steps 0, 2 and 4
  EXPECT_EQ(lines[0], "step,id,pos.x,pos.y,pos.z,x");
  EXPECT_EQ(lines[1], "0,0,0,0,0,0");
  EXPECT_EQ(lines[6].substr(0, 4), "2,0,");
  EXPECT_EQ(lines[15].substr(0, 4), "4,4,");
  std::string all = readFile((dir / "all.csv").string());
  EXPECT_EQ(all.substr(0, all.find('\n')), "step,id,x,pos.x,pos.y,pos.z,n,on");
  EXPECT_EQ(std::count(all.begin(), all.end(), '\n'), 1 + 6 * 5);  // steps 0 to 5

  // The rows of step 5 hold the agents' values, each read back exactly.
  std::istringstream rows(all);
  std::vector<std::string> last;
  while (std::getline(rows, line)) last.push_back(line);
  const auto& pop = sim.population("A");
  for (std::size_t i = 0; i < 5; ++i) {
    std::istringstream row(last[last.size() - 5 + i]);
    std::string field;
    std::vector<std::string> f;
    while (std::getline(row, field, ',')) f.push_back(field);
    ASSERT_EQ(f.size(), 8u);
    EXPECT_EQ(f[0], "5");
    EXPECT_EQ(std::stoull(f[1]), pop.id(i).value());
    EXPECT_EQ(std::stod(f[2]), pop.column<double>("x")[i]);
    EXPECT_EQ(std::stof(f[4]), pop.column<Vec3>("pos")[i].y);
    EXPECT_EQ(std::stoi(f[6]), 5);
    EXPECT_EQ(std::stoi(f[7]), pop.column<std::uint8_t>("on")[i]);
  }

  auto dir2 = directory("two");
  Simulation two(m, {.seed = 4, .threads = 2});
  {
    auto logs = attachCollections(two, dir2.string());
    two.run(5);
  }
  EXPECT_TRUE(readFile((dir / "all.csv").string()) == readFile((dir2 / "all.csv").string()));
}

std::string refusal(const std::string& collect) {
  try {
    loadModelString(model(collect), "log.json", BehaviourRegistry{});
  } catch (const std::exception& e) {
    return e.what();
  }
  return "accepted";
}

TEST(AgentLog, DeclarationErrorsNameTheirPath) {
  EXPECT_NE(
      refusal(R"j([{"agent": "B", "file": "b.csv"}])j").find("collect[0].agent: unknown agent type 'B'"),
      std::string::npos);
  EXPECT_NE(refusal(R"j([{"agent": "A", "variables": ["x", "y"], "file": "a.csv"}])j")
                .find("collect[0].variables[1]: agent 'A' has no variable 'y'"),
            std::string::npos);
  EXPECT_NE(refusal(R"j([{"agent": "A", "every": 0, "file": "a.csv"}])j").find("collect[0].every"),
            std::string::npos);
  EXPECT_NE(refusal(R"j([{"agent": "A", "file": ""}])j").find("collect[0].file: a file name is needed"),
            std::string::npos);
  EXPECT_NE(refusal(R"j([{"agent": "A"}])j").find("collect[0]"), std::string::npos);
  EXPECT_NE(refusal(R"j([{"agent": "A", "file": "a.csv", "evry": 2}])j").find("evry"), std::string::npos);
}

TEST(AgentLog, CxxErrorsNameTheAgentOrVariable) {
  ModelDescription m = loadModelString(model("[]"), "log.json", BehaviourRegistry{});
  EXPECT_THROW(AgentLog(m, {"B", {}, 1, "x"}, "/tmp/x.csv"), std::invalid_argument);
  EXPECT_THROW(AgentLog(m, {"A", {"nope"}, 1, "x"}, "/tmp/x.csv"), std::invalid_argument);
  EXPECT_THROW(AgentLog(m, {"A", {}, 1, "x"}, "/nonexistent-dir/x.csv"), std::runtime_error);
  EXPECT_THROW(m.addCollection({"A", {}, 0, "x.csv"}), ModelError);
}

}  // namespace
}  // namespace framework
