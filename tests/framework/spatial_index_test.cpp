// Spatial queries refuse points they cannot answer for: a NaN or infinite position would make
// the kd-tree return fewer neighbours than asked (no distance to NaN is smaller than another),
// and kNearestOfEach used to read past the end of such a short row.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <stdexcept>

#include "framework/graph/knn_upkeep.h"
#include "framework/graph/spatial_index.h"
#include "framework/io/model_json.h"
#include "framework/sim/simulation.h"

namespace framework {
namespace {

std::string thrownBy(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

TEST(SpatialIndex, RefusesNonFinitePointsNamingTheAgent) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Vec3> points{{0, 0, 0}, {1, 0, 0}, {nan, 0, 0}, {0, 1, 0}};
  std::vector<AgentId> ids{AgentId(3), AgentId(5), AgentId(8), AgentId(9)};
  SpatialIndex index;
  EXPECT_EQ(thrownBy([&] { index.build(points, ids, "agent 'Bird', variable 'position'"); }),
            "agent 'Bird', variable 'position': agent 8 has a non-finite position (nan, 0.000000, 0.000000); "
            "spatial queries need finite positions");
  points[2] = Vec3(0, std::numeric_limits<float>::infinity(), 0);
  KnnUpkeep upkeep(2);
  EXPECT_EQ(thrownBy([&] { upkeep.update(points, ids, "w"); }),
            "w: agent 8 has a non-finite position (0.000000, inf, 0.000000); spatial queries need finite "
            "positions");
  // Finite again: every row is whole.
  points[2] = Vec3(2, 0, 0);
  index.build(points, ids);
  std::size_t row = 0;
  std::vector<std::uint32_t> table = index.kNearestOfEach(3, row);
  ASSERT_EQ(row, 3u);
  EXPECT_EQ(table[0], 1u);  // from (0,0,0): (1,0,0) and (0,1,0) at 1 (lower id first), then (2,0,0)
  EXPECT_EQ(table[1], 3u);
  EXPECT_EQ(table[2], 2u);
}

// A behaviour that writes NaN into one agent's position: the graph rebuilt at the step's end
// (kNN kept by KnnUpkeep, radius from a kd-tree) and Simulation::spatialIndex each refuse it,
// naming the graph, the agent type and the variable.
TEST(SpatialIndex, AStepThatMakesAPositionNaNIsRefusedNamingGraphAgentAndVariable) {
  for (std::string topology : {R"("topology": "knn", "k": 3)", R"("topology": "radius", "radius": 0.5)"}) {
    ModelDescription model = loadModelString(R"j({"model": "t",
      "agents": [{"name": "Bird", "population": 6, "position": "where",
                  "variables": [{"name": "where", "type": "vec3"}]}],
      "graphs": [{"name": "flock", "agent": "Bird", )j" +
                                                 topology +
                                                 R"j(, "rebuild": "every_step"}],
      "behaviours": [{"name": "fly", "agent": "Bird", "writes": ["where"],
                      "update": {"where": "id == 4 && step == 1 ? sqrt(-1) : id + step"}}]})j",
                                             "m.json", BehaviourRegistry{});
    Simulation sim(model, {.seed = 1, .threads = 2});
    sim.step();
    EXPECT_EQ(
        thrownBy([&] { sim.step(); }),
        "message graph 'flock': agent 'Bird', variable 'where': agent 4 has a non-finite position (nan, "
        "nan, nan); spatial queries need finite positions")
        << topology;
    EXPECT_EQ(thrownBy([&] { sim.spatialIndex("Bird"); }),
              "agent 'Bird', variable 'where': agent 4 has a non-finite position (nan, nan, nan); spatial "
              "queries need finite positions");
  }
}

}  // namespace
}  // namespace framework
