#pragma once
// An exact kd-tree over 3-D points, written once for the framework's spatial index (agents) and
// the renderer's point trees (photons, sensors, cache records).
//
// Built once: median splits on the widest axis of each node's box, leaves of at most kLeafSize
// points, the positions copied in leaf order so that a leaf is one contiguous run; no random
// numbers, so the tree depends on the points alone. A query descends to the nearer child first
// and visits the farther one only when the splitting plane is within the current k-th distance.
// Results are exact and ordered by (squared distance, tie key): the caller's key (a point's
// index, or its agent id) orders equal distances, so neither the membership of the k-th place
// nor the order ever depends on the tree's shape or on the visiting order. A point counts when
// its squared distance is strictly below the bound. Squared distances are dx*dx + dy*dy + dz*dz
// in float, in that order. Queries are const and thread-safe.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

namespace framework {

struct KdNeighbour {
  std::uint32_t index;  // into the points given to build()
  float distance2;      // squared Euclidean distance
};

class KdTree {
 public:
  // `position(i)` returns point i as something with x, y, z members, for i < n.
  template <typename PositionOf>
  void build(std::size_t n, PositionOf&& position) {
    nodes_.clear();
    points_.clear();
    if (n == 0) return;
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    points_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& p = position(i);
      points_[i] = {{p.x, p.y, p.z}, static_cast<std::uint32_t>(i)};
    }
    nodes_.reserve(2 * n / kLeafSize + 2);
    buildNode(order, 0, static_cast<std::uint32_t>(n));
    std::vector<Point> leafOrder(n);
    for (std::size_t i = 0; i < n; ++i) leafOrder[i] = points_[order[i]];
    points_ = std::move(leafOrder);
    nodes_.shrink_to_fit();
  }

  bool empty() const { return nodes_.empty(); }
  // The nodes and the leaf-ordered copy of the points (3 floats and an index each).
  std::size_t bytes() const { return nodes_.capacity() * sizeof(Node) + points_.capacity() * sizeof(Point); }

  // The k nearest points with squared distance below `bound`, ordered; `tie(i)` is point i's key.
  template <typename Tie>
  void knn(const float* q, std::size_t k, float bound, std::vector<KdNeighbour>& out, const Tie& tie) const {
    out.clear();
    if (nodes_.empty() || k == 0) return;
    out.reserve(k);
    Nearest<Tie> search{q, k, bound, out, tie};
    nearest(0, search);
  }
  // Every point with squared distance below `bound`, ordered.
  template <typename Tie>
  void within(const float* q, float bound, std::vector<KdNeighbour>& out, const Tie& tie) const {
    within(q, bound, out, tie, [](std::uint32_t, float) { return true; });
  }
  // The same, keeping only the points for which keep(index, squared distance) holds: they are
  // dropped before the sort, and the survivors come out in the order within() gives them.
  template <typename Tie, typename Keep>
  void within(const float* q, float bound, std::vector<KdNeighbour>& out, const Tie& tie,
              const Keep& keep) const {
    out.clear();
    if (nodes_.empty()) return;
    collect(0, q, bound, out, keep);
    std::sort(out.begin(), out.end(),
              [&](const KdNeighbour& a, const KdNeighbour& b) { return before(a, b, tie); });
  }

  // Squared distance as the queries compute it.
  static float distance2(const float* a, const float* b) {
    const float dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return dx * dx + dy * dy + dz * dz;
  }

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
  template <typename Tie>
  struct Nearest {
    const float* q;
    std::size_t k;
    float bound;  // the k-th distance once k are held, else the caller's bound
    std::vector<KdNeighbour>& out;
    const Tie& tie;
  };

  template <typename Tie>
  static bool before(const KdNeighbour& a, const KdNeighbour& b, const Tie& tie) {
    return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && tie(a.index) < tie(b.index));
  }

  std::uint32_t buildNode(std::vector<std::uint32_t>& order, std::uint32_t begin, std::uint32_t end) {
    const auto at = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({0.0f, 0, begin, end, kLeaf});
    if (end - begin <= kLeafSize) return at;
    float lo[3], hi[3];
    for (int a = 0; a < 3; ++a) lo[a] = hi[a] = points_[order[begin]].x[a];
    for (std::uint32_t i = begin + 1; i < end; ++i)
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], points_[order[i]].x[a]);
        hi[a] = std::max(hi[a], points_[order[i]].x[a]);
      }
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
    if (!(hi[axis] - lo[axis] > 0)) return at;  // all points equal: one leaf, whatever its size
    const std::uint32_t mid = begin + (end - begin) / 2;
    auto coordinate = [&](std::uint32_t i) { return points_[i].x[axis]; };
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

  // Points left of a split have coordinate <= split and right ones >= split (the median's ties
  // fall on either side); a point beyond the plane is at least diff^2 away (rounding is
  // monotonic), so the far side is visited when diff^2 is within the bound.
  template <typename Tie>
  void nearest(std::uint32_t node, Nearest<Tie>& s) const {
    const Node& n = nodes_[node];
    if (n.axis == kLeaf) {
      for (std::uint32_t i = n.begin; i < n.end; ++i) {
        const float d = distance2(s.q, points_[i].x);
        if (d > s.bound) continue;
        const KdNeighbour c{points_[i].index, d};
        if (s.out.size() == s.k) {
          if (!before(c, s.out.back(), s.tie)) continue;
          s.out.pop_back();
        } else if (!(d < s.bound)) {
          continue;  // not yet full: the caller's bound is strict
        }
        s.out.insert(
            std::upper_bound(s.out.begin(), s.out.end(), c,
                             [&](const KdNeighbour& a, const KdNeighbour& b) { return before(a, b, s.tie); }),
            c);
        if (s.out.size() == s.k) s.bound = s.out.back().distance2;
      }
      return;
    }
    const float diff = s.q[n.axis] - n.split;
    const std::uint32_t near = diff < 0 ? node + 1 : n.right, far = diff < 0 ? n.right : node + 1;
    nearest(near, s);
    if (diff * diff <= s.bound) nearest(far, s);
  }

  template <typename Keep>
  void collect(std::uint32_t node, const float* q, float bound, std::vector<KdNeighbour>& out,
               const Keep& keep) const {
    const Node& n = nodes_[node];
    if (n.axis == kLeaf) {
      for (std::uint32_t i = n.begin; i < n.end; ++i) {
        const float d = distance2(q, points_[i].x);
        if (d < bound && keep(points_[i].index, d)) out.push_back({points_[i].index, d});
      }
      return;
    }
    const float diff = q[n.axis] - n.split;
    const std::uint32_t near = diff < 0 ? node + 1 : n.right, far = diff < 0 ? n.right : node + 1;
    collect(near, q, bound, out, keep);
    if (diff * diff < bound) collect(far, q, bound, out, keep);
  }

  std::vector<Node> nodes_;
  std::vector<Point> points_;
};

}  // namespace framework
