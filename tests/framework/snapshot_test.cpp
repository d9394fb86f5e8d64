// Snapshots (JSON, PLY) and per-step reductions (CSV).
#include "framework/io/snapshot.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "framework/io/reduction_log.h"
#include "tests/framework/test_models.h"

namespace framework {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("ala_fw_" + name)).string();
}

TEST(Snapshot, JsonHoldsIdsVariablesSensorsAndGraphs) {
  Simulation sim(testing::cellModel(50), {.seed = 3, .threads = 1});
  sim.run(3);
  auto j = snapshotJson(sim);
  const auto& pop = sim.population("Cell");
  ASSERT_EQ(j["agents"]["Cell"].size(), pop.size());
  const auto& first = j["agents"]["Cell"][0];
  EXPECT_EQ(first["id"], pop.id(0).value());
  EXPECT_EQ(first["energy"].get<float>(), pop.column<float>("energy")[0]);
  EXPECT_EQ(first["position"][1].get<float>(), pop.column<Vec3>("position")[0].y);
  EXPECT_EQ(first["sensors"].size(), pop.sensors().count(0));
  EXPECT_EQ(first["sensors"][0]["kind"], "probe");
  EXPECT_EQ(j["graphs"]["near"]["edges"].size(), sim.graph("near").edgeCount());
  EXPECT_EQ(j["graphs"]["near"]["directed"], false);
  std::string path = tempPath("snapshot.json");
  writeSnapshotJson(sim, path);
  EXPECT_EQ(nlohmann::json::parse(readFile(path)), j);
}

TEST(Snapshot, PlyPointCloudWithEdges) {
  Simulation sim(testing::cellModel(40), {.seed = 3, .threads = 1});
  sim.run(2);
  const auto& pop = sim.population("Cell");
  std::string ply = agentsPly(sim, "Cell", "near");
  std::istringstream in(ply);
  std::string line;
  std::vector<std::string> header;
  while (std::getline(in, line) && line != "end_header") header.push_back(line);
  EXPECT_EQ(header[0], "ply");
  EXPECT_EQ(header[1], "format ascii 1.0");
  auto has = [&](const std::string& l) { return std::find(header.begin(), header.end(), l) != header.end(); };
  EXPECT_TRUE(has("element vertex " + std::to_string(pop.size())));
  EXPECT_TRUE(has("element edge " + std::to_string(sim.graph("near").edgeCount())));
  EXPECT_TRUE(has("property float energy"));
  EXPECT_TRUE(has("property int generation"));
  EXPECT_TRUE(has("property double id"));
  std::vector<std::string> body;
  while (std::getline(in, line)) body.push_back(line);
  ASSERT_EQ(body.size(), pop.size() + sim.graph("near").edgeCount());
  // First vertex: x y z id energy generation heard.
  std::istringstream v(body[0]);
  float x, y, z, energy;
  double id;
  v >> x >> y >> z >> id >> energy;
  EXPECT_EQ(x, pop.column<Vec3>("position")[0].x);
  EXPECT_EQ(id, static_cast<double>(pop.id(0).value()));
  EXPECT_EQ(energy, pop.column<float>("energy")[0]);  // shortest round-trip text is exact
  std::istringstream e(body[pop.size()]);
  std::size_t a, b;
  e >> a >> b;
  EXPECT_LT(a, pop.size());
  EXPECT_LT(b, pop.size());

  std::string sensors = sensorsPly(sim, "Cell");
  EXPECT_NE(sensors.find("element vertex " + std::to_string(pop.sensors().size()) + "\n"), std::string::npos);
  EXPECT_NE(sensors.find("comment kind 0 probe\n"), std::string::npos);
}

TEST(Snapshot, PlyColouredByAVariableSpansTheRampOverItsRange) {
  Simulation sim(testing::cellModel(40), {.seed = 3, .threads = 1});
  sim.run(2);
  const auto& pop = sim.population("Cell");
  auto energy = pop.column<float>("energy");
  auto [lo, hi] = std::minmax_element(energy.begin(), energy.end());
  ASSERT_LT(*lo, *hi);
  std::string ply = agentsPly(sim, "Cell", "", "energy");
  EXPECT_NE(ply.find("property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n"),
            std::string::npos);
  std::istringstream in(ply.substr(ply.find("end_header\n") + 11));
  std::string line;
  std::size_t row = 0;
  while (std::getline(in, line)) {
    std::istringstream v(line);
    std::vector<double> fields;
    for (double x; v >> x;) fields.push_back(x);
    ASSERT_GE(fields.size(), 3u);
    double r = fields[fields.size() - 3], g = fields[fields.size() - 2], b = fields[fields.size() - 1];
    if (energy[row] == *lo) {  // the ramp's ends are dark blue (0, 0, 128) and dark red (128, 0, 0)
      EXPECT_EQ(r, 0) << "the least energy is blue";
      EXPECT_EQ(g, 0);
      EXPECT_EQ(b, 128);
    }
    if (energy[row] == *hi) {
      EXPECT_EQ(r, 128) << "the most energy is red";
      EXPECT_EQ(g, 0);
      EXPECT_EQ(b, 0);
    }
    ++row;
  }
  EXPECT_EQ(row, pop.size());
  try {
    agentsPly(sim, "Cell", "", "position");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "PLY export: cannot colour by 'position': agent 'Cell' has no such scalar variable (scalar "
                 "variables: energy, generation, heard)");
  }
}

TEST(Snapshot, ReductionsCsvHasCountsAndMeans) {
  std::string path = tempPath("reductions.csv");
  {
    Simulation sim(testing::cellModel(300), {.seed = 8, .threads = 2});
    ReductionLog log(path);
    log.attach(sim);
    sim.run(4);
    auto row = ReductionLog::row(sim);
    const auto& pop = sim.population("Cell");
    EXPECT_EQ(row[0], 4.0);
    EXPECT_EQ(row[1], static_cast<double>(pop.size()));
    double sum = 0;
    for (float e : pop.column<float>("energy")) sum += e;
    EXPECT_DOUBLE_EQ(row[5], sum / static_cast<double>(pop.size()));  // after position x,y,z
  }
  std::string csv = readFile(path);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "step,Cell.count,Cell.position.x.mean,Cell.position.y.mean,Cell.position.z.mean,"
            "Cell.energy.mean,Cell.generation.mean,Cell.heard.mean");
  int rows = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(line.substr(0, line.find(',')), std::to_string(rows));
    ++rows;
  }
  EXPECT_EQ(rows, 5);  // the state before the first step, then one row per step
}

}  // namespace
}  // namespace framework
