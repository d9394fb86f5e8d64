// Radius graphs against brute force: every pair within the radius, in an open or a periodic
// box (distances to the nearest image), each pair once, the same for any thread count.
#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <cmath>

#include "framework/core/random.h"
#include "framework/graph/graph_builders.h"

namespace framework {
namespace {

std::vector<GraphEdge> bruteForce(const std::vector<Vec3>& p, const std::vector<AgentId>& ids, float r,
                                  Vec3 period) {
  std::vector<GraphEdge> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      float d2 = 0;
      for (int c = 0; c < 3; ++c) {
        float d = std::abs(p[i][c] - p[j][c]);
        if (period[c] > 0) d = std::min(d, period[c] - d);
        d2 += d * d;
      }
      if (d2 <= r * r) out.push_back({ids[i], ids[j], std::sqrt(d2)});
    }
  return out;
}

TEST(RadiusGraph, MatchesBruteForceOpenAndPeriodic) {
  std::vector<Vec3> points;
  std::vector<AgentId> ids;
  CounterRng rng(5, 0);
  for (std::uint64_t i = 0; i < 600; ++i) {
    points.emplace_back(rng.nextFloat() * 4, rng.nextFloat() * 4, rng.nextFloat() * 4);
    ids.emplace_back(i);
  }
  SpatialIndex index;
  index.build(points, ids);
  for (Vec3 period : {Vec3(0, 0, 0), Vec3(4, 4, 4), Vec3(4, 0, 4)}) {
    std::vector<GraphEdge> expected = bruteForce(points, ids, 0.5f, period);
    std::vector<GraphEdge> one, two;
    tbb::task_arena(1).execute([&] { one = buildRadiusEdges(index, ids, 0.5f, period); });
    tbb::task_arena(2).execute([&] { two = buildRadiusEdges(index, ids, 0.5f, period); });
    ASSERT_EQ(one.size(), expected.size()) << "period " << period.x << " " << period.y << " " << period.z;
    for (std::size_t e = 0; e < expected.size(); ++e) {
      EXPECT_EQ(one[e], expected[e]);
      EXPECT_NEAR(one[e].weight, expected[e].weight, 1e-5f);
    }
    EXPECT_TRUE(one == two);
  }
}

}  // namespace
}  // namespace framework
