#pragma once
// An exact kd-tree over points of any dimension, written once for the framework's spatial index
// (agents: vec3 positions or N floats of state) and the renderer's point trees (photons,
// sensors, cache records).
//
// Built once: median splits on the widest axis of each node's box, leaves of at most kLeafSize
// points, the coordinates copied in leaf order so that a leaf is one contiguous run; no random
// numbers, so the tree depends on the points alone. The two halves of a large node are built in
// parallel with TBB (in the caller's task arena) into the same layout a serial build gives. A
// query descends to the nearer child first and visits the farther one only when the splitting
// plane is within the current k-th distance. Results are exact and ordered by (squared distance,
// tie key): the caller's key (a point's index, or its agent id) orders equal distances, so
// neither the membership of the k-th place nor the order ever depends on the tree's shape or on
// the visiting order. A point counts when its squared distance is strictly below the bound.
// Squared distances are the squares of the coordinate differences added in float, in axis
// order (dx*dx + dy*dy + dz*dz in 3-D). Queries are const and thread-safe.
//
// KdTreeOf<D> fixes the dimension at compile time (KdTree = KdTreeOf<3>, whose loops the
// compiler unrolls); KdTreeOf<kAnyDimension> takes it at build time.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace framework {

struct KdNeighbour {
  std::uint32_t index;  // into the points given to build()
  float distance2;      // squared Euclidean distance
};

inline constexpr std::size_t kAnyDimension = 0;

template <std::size_t Dim>
class KdTreeOf {
 public:
  // `position(i)` returns point i as something with x, y, z members, for i < n.
  template <typename PositionOf>
  requires(Dim == 3) void build(std::size_t n, PositionOf&& position) {
    buildRows(n, 3, [&](std::size_t i, float* x) {
      const auto& p = position(i);
      x[0] = p.x;
      x[1] = p.y;
      x[2] = p.z;
    });
  }
  // `fill(i, x)` writes the `dimensions` coordinates of point i to x, for i < n.
  template <typename Fill>
  void buildRows(std::size_t n, std::size_t dimensions, Fill&& fill) {
    if (Dim != kAnyDimension && dimensions != Dim)
      throw std::invalid_argument("KdTreeOf: the tree's dimension is fixed");
    if (dimensions == 0 || dimensions >= kLeaf) throw std::invalid_argument("KdTreeOf: bad dimension");
    dims_ = dimensions;
    nodes_.clear();
    data_.clear();
    if (n == 0) return;
    const std::size_t s = stride();
    data_.resize(n * s);
    for (std::size_t i = 0; i < n; ++i) {
      fill(i, &data_[i * s]);
      data_[i * s + dims()] = std::bit_cast<float>(static_cast<std::uint32_t>(i));
    }
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    nodes_.reserve(2 * n / kLeafSize + 2);
    buildNode(nodes_, order, 0, static_cast<std::uint32_t>(n));
    std::vector<float> leafOrder(n * s);
    for (std::size_t i = 0; i < n; ++i) std::copy_n(&data_[order[i] * s], s, &leafOrder[i * s]);
    data_ = std::move(leafOrder);
    nodes_.shrink_to_fit();
  }

  bool empty() const { return nodes_.empty(); }
  std::size_t dims() const { return Dim == kAnyDimension ? dims_ : Dim; }
  // The nodes and the leaf-ordered copy of the points (the coordinates and an index each).
  std::size_t bytes() const { return nodes_.capacity() * sizeof(Node) + data_.capacity() * sizeof(float); }

  // The k nearest points with squared distance below `bound`, ordered; `tie(i)` is point i's key.
  template <typename Tie>
  void knn(const float* q, std::size_t k, float bound, std::vector<KdNeighbour>& out, const Tie& tie) const {
    out.clear();
    if (nodes_.empty() || k == 0) return;
    out.reserve(k);
    // Per axis, the squared distance from q to the slab of the cell being searched.
    using Offsets = std::conditional_t<Dim == kAnyDimension, std::vector<float>, std::array<float, Dim + 1>>;
    Offsets offsets{};
    if constexpr (Dim == kAnyDimension) offsets.resize(dims());
    Nearest<Tie> search{q, k, bound, out, tie, offsets.data()};
    nearest(0, search);
  }
  // For every point i of the tree, its k nearest points (i itself among them), as knn(point i,
  // k, infinity) gives them: visit(i, neighbours) is called once per point, from parallel TBB
  // tasks (in the caller's arena), leaf by leaf. Each search starts from the points of the
  // smallest subtree around i's leaf that holds k points (one contiguous run), so the bound is
  // tight before the descent from the root, which skips that subtree; consecutive searches
  // share leaves, which stay in cache. The results do not depend on any of that.
  template <typename Tie, typename Visit>
  void knnOfEach(std::size_t k, const Tie& tie, Visit&& visit) const {
    if (nodes_.empty() || k == 0) return;
    std::vector<std::uint32_t> parent(nodes_.size(), kNone), leaves;
    for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
      if (nodes_[i].axis == kLeaf) {
        leaves.push_back(i);
      } else {
        parent[i + 1] = i;
        parent[nodes_[i].right] = i;
      }
    }
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), 64), [&](const auto& range) {
      std::vector<KdNeighbour> out;
      out.reserve(k);
      using Offsets =
          std::conditional_t<Dim == kAnyDimension, std::vector<float>, std::array<float, Dim + 1>>;
      Offsets offsets{};
      if constexpr (Dim == kAnyDimension) offsets.resize(dims());
      for (std::size_t l = range.begin(); l != range.end(); ++l) {
        std::uint32_t around = leaves[l];
        while (nodes_[around].end - nodes_[around].begin < k && parent[around] != kNone)
          around = parent[around];
        const Node& seed = nodes_[around];
        for (std::uint32_t i = nodes_[leaves[l]].begin; i < nodes_[leaves[l]].end; ++i) {
          out.clear();
          Nearest<Tie> search{point(i),       k,     std::numeric_limits<float>::infinity(), out, tie,
                              offsets.data(), around};
          consider(seed.begin, seed.end, search);
          nearest(0, search);
          visit(indexAt(i), static_cast<const std::vector<KdNeighbour>&>(out));
        }
      }
    });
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

  // Squared distance as the queries compute it (3-D).
  static float distance2(const float* a, const float* b) requires(Dim == 3) {
    const float dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return dx * dx + dy * dy + dz * dz;
  }
  // The same in `dims` dimensions: the squares added in axis order (in 3-D the same float).
  static float distance2(const float* a, const float* b, std::size_t dims) {
    float sum = 0;
    for (std::size_t c = 0; c < dims; ++c) {
      const float d = a[c] - b[c];
      sum += d * d;
    }
    return sum;
  }

 private:
  static constexpr std::uint32_t kLeafSize = 8;
  static constexpr std::uint16_t kLeaf = 0xFFFF;
  // Nodes with more points than this build their two halves in parallel.
  static constexpr std::uint32_t kParallelBuild = 1u << 15;
  struct Node {
    float split;
    std::uint32_t right;       // inner node: the second child (the first is the next node)
    std::uint32_t begin, end;  // its run of points (an inner node: its subtree's)
    std::uint16_t axis;        // the split axis, or kLeaf
  };
  template <typename Tie>
  struct Nearest {
    const float* q;
    std::size_t k;
    float bound;  // the k-th distance once k are held, else the caller's bound
    std::vector<KdNeighbour>& out;
    const Tie& tie;
    float* offsets;                  // dims() of them
    std::uint32_t searched = kNone;  // a subtree whose points were considered already
  };
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;

  // Point i's coordinates, then its index as the bits of one more float.
  std::size_t stride() const { return dims() + 1; }
  const float* point(std::size_t i) const { return &data_[i * stride()]; }
  std::uint32_t indexAt(std::size_t i) const {
    return std::bit_cast<std::uint32_t>(data_[i * stride() + dims()]);
  }
  float distance(const float* a, const float* b) const {
    if constexpr (Dim == 3)
      return distance2(a, b);
    else
      return distance2(a, b, dims());
  }

  template <typename Tie>
  static bool before(const KdNeighbour& a, const KdNeighbour& b, const Tie& tie) {
    return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && tie(a.index) < tie(b.index));
  }

  // The axis of widest spread over order[begin, end), or -1 when all points are equal.
  int widestAxis(const std::vector<std::uint32_t>& order, std::uint32_t begin, std::uint32_t end) const {
    using Box = std::conditional_t<Dim == kAnyDimension, std::vector<float>, std::array<float, 2 * Dim + 1>>;
    Box box{};
    if constexpr (Dim == kAnyDimension) box.resize(2 * dims());
    float* lo = box.data();
    float* hi = box.data() + dims();
    const float* first = point(order[begin]);
    std::copy_n(first, dims(), lo);
    std::copy_n(first, dims(), hi);
    for (std::uint32_t i = begin + 1; i < end; ++i) {
      const float* x = point(order[i]);
      for (std::size_t a = 0; a < dims(); ++a) {
        lo[a] = std::min(lo[a], x[a]);
        hi[a] = std::max(hi[a], x[a]);
      }
    }
    std::size_t axis = 0;
    for (std::size_t a = 1; a < dims(); ++a)
      if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
    return hi[axis] - lo[axis] > 0 ? static_cast<int>(axis) : -1;
  }

  // Appends the subtree over order[begin, end) to `nodes` (its root first, then the first
  // child's subtree, then the second's); returns the root's position in `nodes`.
  std::uint32_t buildNode(std::vector<Node>& nodes, std::vector<std::uint32_t>& order, std::uint32_t begin,
                          std::uint32_t end) const {
    const auto at = static_cast<std::uint32_t>(nodes.size());
    nodes.push_back({0.0f, 0, begin, end, kLeaf});
    if (end - begin <= kLeafSize) return at;
    const int axis = widestAxis(order, begin, end);
    if (axis < 0) return at;  // all points equal: one leaf, whatever its size
    const std::uint32_t mid = begin + (end - begin) / 2;
    auto coordinate = [&](std::uint32_t i) { return point(i)[axis]; };
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) {
                       return coordinate(a) < coordinate(b) || (coordinate(a) == coordinate(b) && a < b);
                     });
    const float split = coordinate(order[mid]);
    std::uint32_t right = 0;
    if (end - begin > kParallelBuild) {
      // The halves into nodes of their own, then appended: the serial layout, node for node.
      std::vector<Node> second;
      tbb::parallel_invoke([&] { buildNode(nodes, order, begin, mid); },
                           [&] { buildNode(second, order, mid, end); });
      right = static_cast<std::uint32_t>(nodes.size());
      for (Node n : second) {
        if (n.axis != kLeaf) n.right += right;
        nodes.push_back(n);
      }
    } else {
      buildNode(nodes, order, begin, mid);
      right = buildNode(nodes, order, mid, end);
    }
    Node& n = nodes[at];
    n.split = split;
    n.right = right;
    n.axis = static_cast<std::uint16_t>(axis);
    return at;
  }

  // Offers the points [begin, end) (leaf order) to the search: each enters the ordered list when it is among
  // the k best so far (by distance, then tie key).
  template <typename Tie>
  void consider(std::uint32_t begin, std::uint32_t end, Nearest<Tie>& s) const {
    for (std::uint32_t i = begin; i < end; ++i) {
      const float d = distance(s.q, point(i));
      if (d > s.bound) continue;
      const KdNeighbour c{indexAt(i), d};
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
  }

  // Points left of a split have coordinate <= split and right ones >= split (the median's ties
  // fall on either side); a point beyond the plane is at least diff^2 away on its axis (rounding
  // is monotonic). In 3-D that plane test alone decides the far side: it costs less per node
  // than the sum below and, with leaves of 8 points, prunes nearly as well (the photon and
  // sensor queries of the pixel loop were 5-13% slower with the sum). In more dimensions, where
  // the plane test prunes little, every point of the far cell is at least offsets[a] away on
  // each axis a (the largest squared offset of q from the splits on that axis whose far side
  // holds the cell, 0 if none), and its distance, added in axis order, is at least the offsets
  // added in the same order (float addition is monotonic too): the far side is visited when
  // that sum is within the bound. The visits change, not the results.
  template <typename Tie>
  void nearest(std::uint32_t node, Nearest<Tie>& s) const {
    if (node == s.searched) return;
    const Node& n = nodes_[node];
    if (n.axis == kLeaf) {
      consider(n.begin, n.end, s);
      return;
    }
    const float diff = s.q[n.axis] - n.split;
    const std::uint32_t near = diff < 0 ? node + 1 : n.right, far = diff < 0 ? n.right : node + 1;
    nearest(near, s);
    if constexpr (Dim == 3) {
      if (diff * diff <= s.bound) nearest(far, s);
      return;
    }
    const float kept = s.offsets[n.axis];
    s.offsets[n.axis] = std::max(kept, diff * diff);
    float reach = 0;
    for (std::size_t a = 0; a < dims(); ++a) reach += s.offsets[a];
    if (reach <= s.bound) nearest(far, s);
    s.offsets[n.axis] = kept;
  }

  template <typename Keep>
  void collect(std::uint32_t node, const float* q, float bound, std::vector<KdNeighbour>& out,
               const Keep& keep) const {
    const Node& n = nodes_[node];
    if (n.axis == kLeaf) {
      for (std::uint32_t i = n.begin; i < n.end; ++i) {
        const float d = distance(q, point(i));
        if (d < bound && keep(indexAt(i), d)) out.push_back({indexAt(i), d});
      }
      return;
    }
    const float diff = q[n.axis] - n.split;
    const std::uint32_t near = diff < 0 ? node + 1 : n.right, far = diff < 0 ? n.right : node + 1;
    collect(near, q, bound, out, keep);
    if (diff * diff < bound) collect(far, q, bound, out, keep);
  }

  std::size_t dims_ = Dim;
  std::vector<Node> nodes_;
  std::vector<float> data_;  // leaf order, stride() floats per point
};

using KdTree = KdTreeOf<3>;

}  // namespace framework
