#pragma once
// The records of a photon map, of the sensors or of the irradiance cache with an exact kd-tree
// over their positions (framework/graph/kd_tree.h): k-nearest and radius queries, safe to call
// from many threads, ordered by (squared distance, record index). The records must start with a
// `Vec3 position`.

#include <cstddef>
#include <vector>

#include "framework/graph/kd_tree.h"
#include "lighting/core/math.h"

namespace lighting {

using Neighbour = framework::KdNeighbour;

template <typename Record>
class PointKdTree {
 public:
  PointKdTree() = default;
  PointKdTree(const PointKdTree&) = delete;
  PointKdTree& operator=(const PointKdTree&) = delete;

  // Takes the records; the tree is built at once.
  void build(std::vector<Record> records) {
    static_assert(offsetof(Record, position) == 0, "position must be the first member");
    records_ = std::move(records);
    tree_.build(records_.size(), [&](std::size_t i) -> const Vec3& { return records_[i].position; });
  }

  const std::vector<Record>& records() const { return records_; }
  std::size_t size() const { return records_.size(); }
  bool empty() const { return records_.empty(); }

  // The k nearest records with squared distance below maxDistance2, nearest first.
  void knn(const Vec3& p, int k, float maxDistance2, std::vector<Neighbour>& out) const {
    const float q[3] = {p.x, p.y, p.z};
    tree_.knn(q, k > 0 ? static_cast<std::size_t>(k) : 0, maxDistance2, out, byIndex);
  }

  // Every record with squared distance below radius2, nearest first.
  void withinRadius(const Vec3& p, float radius2, std::vector<Neighbour>& out) const {
    const float q[3] = {p.x, p.y, p.z};
    tree_.within(q, radius2, out, byIndex);
  }
  // The same, keeping only the records for which keep(index, squared distance) holds (dropped
  // before the sort; the others in the same order).
  template <typename Keep>
  void withinRadiusIf(const Vec3& p, float radius2, std::vector<Neighbour>& out, const Keep& keep) const {
    const float q[3] = {p.x, p.y, p.z};
    tree_.within(q, radius2, out, byIndex, keep);
  }

  // Records plus the tree: its nodes and the leaf-ordered copy of the positions.
  std::size_t recordBytes() const { return records_.size() * sizeof(Record); }
  std::size_t treeBytes() const { return tree_.bytes(); }
  std::size_t bytes() const { return recordBytes() + treeBytes(); }

 private:
  static std::uint32_t byIndex(std::uint32_t i) { return i; }
  std::vector<Record> records_;
  framework::KdTree tree_;
};

}  // namespace lighting
