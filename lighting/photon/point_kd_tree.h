#pragma once
// An exact kd-tree over the positions of a vector of records, with k-nearest and radius queries
// that are safe to call from many threads. The records must start with a `Vec3 position`.
//
// Built once (median splits on the widest axis of each node's box, leaves of at most kLeafSize
// points, the positions copied in leaf order so that a leaf is one contiguous run); no random
// numbers, so the tree depends on the records alone. A query descends to the nearer child first
// and visits the farther one only when the splitting plane is within the current k-th
// distance. Results are exact and ordered by (squared distance, record index), so ties never
// depend on the tree's shape or the visiting order; a record counts when its squared distance
// is strictly below the bound. Squared distances are dx*dx + dy*dy + dz*dz in float, in that
// order.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

#include "lighting/core/math.h"

namespace lighting {

struct Neighbour {
  std::uint32_t index;
  float distance2;
};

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
    nodes_.clear();
    points_.clear();
    if (records_.empty()) return;
    std::vector<std::uint32_t> order(records_.size());
    std::iota(order.begin(), order.end(), 0u);
    nodes_.reserve(2 * records_.size() / kLeafSize + 2);
    buildNode(order, 0, static_cast<std::uint32_t>(order.size()));
    points_.resize(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
      const Vec3& p = records_[order[i]].position;
      points_[i] = {p.x, p.y, p.z, order[i]};
    }
    nodes_.shrink_to_fit();
  }

  const std::vector<Record>& records() const { return records_; }
  std::size_t size() const { return records_.size(); }
  bool empty() const { return records_.empty(); }

  // The k nearest records with squared distance below maxDistance2, nearest first.
  void knn(const Vec3& p, int k, float maxDistance2, std::vector<Neighbour>& out) const {
    out.clear();
    if (nodes_.empty() || k <= 0) return;
    Query q{{p.x, p.y, p.z}, static_cast<std::size_t>(k), maxDistance2, out};
    out.reserve(q.k);
    nearest(0, q);
  }

  // Every record with squared distance below radius2, nearest first.
  void withinRadius(const Vec3& p, float radius2, std::vector<Neighbour>& out) const {
    out.clear();
    if (nodes_.empty()) return;
    const float q[3] = {p.x, p.y, p.z};
    within(0, q, radius2, out);
    std::sort(out.begin(), out.end(), before);
  }

  // Records plus the tree: its nodes and the leaf-ordered copy of the positions.
  std::size_t recordBytes() const { return records_.size() * sizeof(Record); }
  std::size_t treeBytes() const {
    return nodes_.capacity() * sizeof(Node) + points_.capacity() * sizeof(Point);
  }
  std::size_t bytes() const { return recordBytes() + treeBytes(); }

 private:
  static constexpr std::uint32_t kLeafSize = 8;
  static constexpr std::uint8_t kLeaf = 3;
  struct Node {
    float split;
    std::uint32_t right;       // inner node: the second child (the first is the next node)
    std::uint32_t begin, end;  // leaf: its run of points_
    std::uint8_t axis;         // 0, 1, 2, or kLeaf
  };
  struct Point {
    float x[3];
    std::uint32_t index;
  };
  struct Query {
    float p[3];
    std::size_t k;
    float bound;  // the k-th distance once k are held, else the caller's bound
    std::vector<Neighbour>& out;
  };

  static bool before(const Neighbour& a, const Neighbour& b) {
    return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && a.index < b.index);
  }
  static float distance2(const float* a, const float* b) {
    const float dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return dx * dx + dy * dy + dz * dz;
  }

  std::uint32_t buildNode(std::vector<std::uint32_t>& order, std::uint32_t begin, std::uint32_t end) {
    const auto at = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({0.0f, 0, begin, end, kLeaf});
    if (end - begin <= kLeafSize) return at;
    Vec3 lo = records_[order[begin]].position, hi = lo;
    for (std::uint32_t i = begin + 1; i < end; ++i) {
      const Vec3& p = records_[order[i]].position;
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    const Vec3 extent = hi - lo;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
    if (!(extent[axis] > 0)) return at;  // all points equal: one leaf, whatever its size
    const std::uint32_t mid = begin + (end - begin) / 2;
    auto coordinate = [&](std::uint32_t r) { return records_[r].position[axis]; };
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) {
                       return coordinate(a) < coordinate(b) || (coordinate(a) == coordinate(b) && a < b);
                     });
    const float split = coordinate(order[mid]);
    buildNode(order, begin, mid);
    const std::uint32_t right = buildNode(order, mid, end);
    Node& n = nodes_[at];
    n.split = split;
    n.right = right;
    n.axis = static_cast<std::uint8_t>(axis);
    return at;
  }

  // Points left of the split have coordinate <= split, right ones >= split (the median's ties
  // may fall on either side), so the far side is visited when the plane is within the bound.
  void nearest(std::uint32_t node, Query& q) const {
    const Node& n = nodes_[node];
    if (n.axis == kLeaf) {
      for (std::uint32_t i = n.begin; i < n.end; ++i) {
        const float d = distance2(q.p, points_[i].x);
        if (d > q.bound) continue;
        const Neighbour c{points_[i].index, d};
        if (q.out.size() == q.k) {
          if (!before(c, q.out.back())) continue;
          q.out.pop_back();
        } else if (!(d < q.bound)) {
          continue;  // not yet full: only the caller's strict bound applies
        }
        q.out.insert(std::upper_bound(q.out.begin(), q.out.end(), c, before), c);
        if (q.out.size() == q.k) q.bound = q.out.back().distance2;
      }
      return;
    }
    const float diff = q.p[n.axis] - n.split;
    const std::uint32_t near = diff < 0 ? node + 1 : n.right, far = diff < 0 ? n.right : node + 1;
    nearest(near, q);
    if (diff * diff <= q.bound) nearest(far, q);
  }

  void within(std::uint32_t node, const float* p, float radius2, std::vector<Neighbour>& out) const {
    const Node& n = nodes_[node];
    if (n.axis == kLeaf) {
      for (std::uint32_t i = n.begin; i < n.end; ++i) {
        const float d = distance2(p, points_[i].x);
        if (d < radius2) out.push_back({points_[i].index, d});
      }
      return;
    }
    const float diff = p[n.axis] - n.split;
    const std::uint32_t near = diff < 0 ? node + 1 : n.right, far = diff < 0 ? n.right : node + 1;
    within(near, p, radius2, out);
    if (diff * diff < radius2) within(far, p, radius2, out);
  }

  std::vector<Record> records_;
  std::vector<Node> nodes_;
  std::vector<Point> points_;
};

}  // namespace lighting
