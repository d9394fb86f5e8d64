// The photon maps' kd-tree against a brute-force scan: the same neighbours, the same squared
// distances, ordered by (distance, index), a strict bound; with duplicate points, ties and a
// flat cloud (every point in one plane, as photons on a floor).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "framework/core/random.h"
#include "lighting/photon/point_kd_tree.h"

namespace {

struct Record {
  lighting::Vec3 position;
  int tag;
};

std::vector<lighting::Neighbour> bruteForce(const std::vector<Record>& records, const lighting::Vec3& p,
                                            std::size_t k, float bound) {
  std::vector<lighting::Neighbour> all;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const lighting::Vec3& q = records[i].position;
    const float dx = p.x - q.x, dy = p.y - q.y, dz = p.z - q.z;
    const float d = dx * dx + dy * dy + dz * dz;
    if (d < bound) all.push_back({static_cast<std::uint32_t>(i), d});
  }
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && a.index < b.index);
  });
  if (all.size() > k) all.resize(k);
  return all;
}

void expectSame(const std::vector<lighting::Neighbour>& got, const std::vector<lighting::Neighbour>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].index, want[i].index) << "rank " << i;
    EXPECT_EQ(got[i].distance2, want[i].distance2) << "rank " << i;
  }
}

TEST(PointKdTree, MatchesBruteForceWithTiesDuplicatesAndFlatClouds) {
  framework::CounterRng rng(11, 2, 3, 4);
  auto uniform = [&] { return rng.nextFloat(); };
  for (int cloud = 0; cloud < 3; ++cloud) {
    SCOPED_TRACE(cloud);
    std::vector<Record> records;
    for (int i = 0; i < 3000; ++i) {
      lighting::Vec3 p{uniform(), cloud == 1 ? 0.5f : uniform(), uniform()};
      if (cloud == 2)
        p = {std::floor(p.x * 8) / 8, std::floor(p.y * 8) / 8, std::floor(p.z * 8) / 8};  // a lattice
      records.push_back({p, i});
      if (i % 7 == 0) records.push_back({p, -i});  // duplicates
    }
    const std::vector<Record> copy = records;
    lighting::PointKdTree<Record> tree;
    tree.build(std::move(records));
    ASSERT_EQ(tree.size(), copy.size());
    std::vector<lighting::Neighbour> got;
    std::size_t dropped = 0;
    for (int q = 0; q < 300; ++q) {
      lighting::Vec3 p{uniform(), cloud == 1 ? 0.5f : uniform(), uniform()};
      if (q % 3 == 0) p = copy[static_cast<std::size_t>(q) * 5 % copy.size()].position;  // on a point
      for (int k : {1, 8, 50}) {
        for (float bound : {0.001f, 0.02f, 1e30f}) {
          tree.knn(p, k, bound, got);
          expectSame(got, bruteForce(copy, p, static_cast<std::size_t>(k), bound));
        }
      }
      tree.withinRadius(p, 0.01f, got);
      const std::vector<lighting::Neighbour> all = bruteForce(copy, p, copy.size(), 0.01f);
      expectSame(got, all);
      // A filter (as the irradiance cache's own-radius test) keeps the others in the same order.
      auto keep = [&](std::uint32_t i, float d2) { return copy[i].tag % 3 != 0 && d2 > 1e-4f; };
      tree.withinRadiusIf(p, 0.01f, got, keep);
      std::vector<lighting::Neighbour> kept;
      for (const lighting::Neighbour& n : all)
        if (keep(n.index, n.distance2)) kept.push_back(n);
      dropped += all.size() - kept.size();
      expectSame(got, kept);
    }
    EXPECT_GT(dropped, 0u);  // the filter had something to drop
  }
}

TEST(PointKdTree, EmptyAndSinglePointTrees) {
  lighting::PointKdTree<Record> tree;
  std::vector<lighting::Neighbour> got{{1, 1.0f}};
  tree.knn({0, 0, 0}, 4, 1e30f, got);
  EXPECT_TRUE(got.empty());
  tree.build({{lighting::Vec3{1, 2, 3}, 0}});
  tree.knn({1, 2, 3}, 4, 1e30f, got);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].distance2, 0.0f);
  tree.knn({1, 2, 3}, 4, 0.0f, got);  // the bound is strict
  EXPECT_TRUE(got.empty());
}

}  // namespace
