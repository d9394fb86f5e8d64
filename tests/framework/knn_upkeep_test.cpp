// Incremental kNN upkeep: after random motion, small and large, the updated table equals the
// table of a fresh kd-tree over the same points, row for row and distance for distance; and a
// model's kNN graph rebuilt every step has the edges of a rebuild, on one and two threads.
#include <gtest/gtest.h>

#include "framework/core/random.h"
#include "framework/graph/graph_builders.h"
#include "framework/graph/knn_upkeep.h"
#include "framework/io/model_json.h"
#include "framework/sim/agent_context.h"
#include "framework/sim/behaviour_setup.h"
#include "framework/sim/simulation.h"

namespace framework {
namespace {

std::vector<AgentId> idsFor(std::size_t n) {
  std::vector<AgentId> ids;
  for (std::size_t i = 0; i < n; ++i) ids.push_back(AgentId(i * 3 + 1));
  return ids;
}

void expectEqualsFresh(const KnnUpkeep& upkeep, const std::vector<Vec3>& points,
                       const std::vector<AgentId>& ids, std::size_t k, int step) {
  SpatialIndex fresh;
  fresh.build(points, ids);
  std::size_t row = 0;
  std::vector<float> d2;
  std::vector<std::uint32_t> table = fresh.kNearestOfEach(k, row, &d2);
  ASSERT_EQ(upkeep.rowLength(), row);
  EXPECT_TRUE(upkeep.table() == table) << "step " << step;
  EXPECT_TRUE(upkeep.distances2() == d2) << "step " << step;
}

TEST(KnnUpkeep, UpdatedTableEqualsAFreshOneUnderRandomMotion) {
  const std::size_t n = 3000, k = 8;
  CounterRng rng(7, 1);
  std::vector<Vec3> points(n);
  for (Vec3& p : points) p = Vec3(rng.nextFloat(), rng.nextFloat(), rng.nextFloat()) * 10.0f;
  std::vector<AgentId> ids = idsFor(n);
  KnnUpkeep upkeep(k);
  for (int step = 0; step < 40; ++step) {
    upkeep.update(points, ids);
    expectEqualsFresh(upkeep, points, ids, k, step);
    // Most points drift a little; every 10th step a few jump far.
    float amplitude = step % 7 == 6 ? 0.2f : 0.01f;
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 d(rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f);
      points[i] = points[i] + d * amplitude;
      if (step % 10 == 9 && i % 97 == 0)
        points[i] = Vec3(rng.nextFloat(), rng.nextFloat(), rng.nextFloat()) * 10.0f;
    }
  }
  const KnnUpkeep::Counts& c = upkeep.counts();
  std::printf("rebuilds %zu, updates %zu, rows verified %zu, requeried %zu\n", c.rebuilds, c.updates,
              c.verified, c.requeried);
  EXPECT_GT(c.updates, 20u);      // most calls were updates, not rebuilds
  EXPECT_GT(c.rebuilds, 1u);      // the large moves renewed the reference
  EXPECT_GT(c.verified, 20 * n);  // most rows were verified from their candidates
  EXPECT_GT(c.requeried, 0u);     // and the fallback ran
}

TEST(KnnUpkeep, ChangedIdsAndTinySetsRebuild) {
  std::vector<Vec3> points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(3, 0, 0)};
  std::vector<AgentId> ids = idsFor(3);
  KnnUpkeep upkeep(8);
  upkeep.update(points, ids);
  EXPECT_EQ(upkeep.rowLength(), 2u);
  points[2] = Vec3(0.5f, 0, 0);
  upkeep.update(points, ids);
  expectEqualsFresh(upkeep, points, ids, 8, 1);
  ids[1] = AgentId(100);
  upkeep.update(points, ids);
  EXPECT_EQ(upkeep.counts().rebuilds, 2u);
  expectEqualsFresh(upkeep, points, ids, 8, 2);
}

// A model whose agents random-walk, with a kNN graph rebuilt every step; births and deaths
// change the population (and so force rebuilds) now and then.
ModelDescription walkers() {
  BehaviourRegistry r;
  r.add("walk", [](BehaviourSetup& s) {
    auto pos = s.write<Vec3>("position");
    return AgentFunction([pos](AgentContext& a) {
      CounterRng rng = a.random();
      Vec3 d(rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f);
      a.set(pos, a.get(pos) + d * (a.step() % 5 == 4 ? 1.0f : 0.02f));
      if (a.step() % 6 == 5 && rng.nextFloat() < 0.01f) a.die();
      // Newborns near, not at, the parent: two points at one place are equally far from every
      // other, a tie at the k-th place that a rebuild breaks by the kd-tree's layout.
      if (a.step() % 6 == 2 && rng.nextFloat() < 0.01f)
        a.spawn(BirthType{0})
            .set("position", a.get(pos) + Vec3(rng.nextFloat(), rng.nextFloat(), 0.5f) * 0.01f);
    });
  });
  r.add("place", [](BehaviourSetup& s) {
    auto pos = s.write<Vec3>("position");
    return AgentFunction([pos](AgentContext& a) {
      CounterRng rng = a.random();
      a.set(pos, Vec3(rng.nextFloat(), rng.nextFloat(), rng.nextFloat()) * 10.0f);
    });
  });
  ModelDescription m("walkers", r);
  m.newAgent("W").newVariable<Vec3>("position").setPositionVariable("position").setInitialCount(2000);
  m.newKnnGraph("near", "W", 6).setRebuild(GraphRebuild::EveryStep);
  m.agent("W").newBehaviour("place", "place").setPhase(BehaviourPhase::Init).writes("position");
  m.agent("W").newBehaviour("walk", "walk").writes("position").allowDeath().births("W");
  return m;
}

bool sameEdges(const std::vector<GraphEdge>& a, const std::vector<GraphEdge>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i]) || a[i].weight != b[i].weight) return false;
  return true;
}

TEST(KnnUpkeep, EveryStepGraphHasTheEdgesOfARebuild) {
  ModelDescription m = walkers();
  Simulation one(m, {.seed = 2, .threads = 1}), two(m, {.seed = 2, .threads = 2});
  for (int step = 0; step < 25; ++step) {
    one.step();
    two.step();
    std::vector<GraphEdge> kept = one.graph("near").edges();
    EXPECT_TRUE(sameEdges(kept, two.graph("near").edges())) << "step " << step;
    one.rebuildGraph("near");  // a full rebuild from the same positions
    EXPECT_TRUE(sameEdges(kept, one.graph("near").edges())) << "step " << step;
  }
}

}  // namespace
}  // namespace framework
