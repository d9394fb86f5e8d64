#include "framework/graph/spatial_index.h"
#include "framework/core/huge_pages.h"
#include "framework/core/random.h"
#include "framework/graph/flann_trees.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

namespace framework {

namespace {
// Interleaves the bits of three 10-bit coordinates.
std::uint32_t spreadBits(std::uint32_t x) {
  x &= 0x3FF;
  x = (x | (x << 16)) & 0x030000FF;
  x = (x | (x << 8)) & 0x0300F00F;
  x = (x | (x << 4)) & 0x030C30C3;
  x = (x | (x << 2)) & 0x09249249;
  return x;
}

}  // namespace

std::vector<std::uint32_t> mortonOrder(std::span<const Vec3> p) {
  if (p.empty()) return {};
  Vec3 lo = p.front(), hi = p.front();
  for (const Vec3& x : p) {
    lo = Vec3(std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z));
    hi = Vec3(std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z));
  }
  auto cell = [](float v, float l, float h) {
    float t = h > l ? (v - l) / (h - l) : 0.0f;
    return static_cast<std::uint32_t>(std::clamp(t, 0.0f, 1.0f) * 1023.0f);
  };
  std::vector<std::uint64_t> keys(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::uint32_t code = spreadBits(cell(p[i].x, lo.x, hi.x)) | (spreadBits(cell(p[i].y, lo.y, hi.y)) << 1) |
                         (spreadBits(cell(p[i].z, lo.z, hi.z)) << 2);
    keys[i] = (std::uint64_t{code} << 32) | i;
  }
  tbb::parallel_sort(keys.begin(), keys.end());  // unique keys: the same order as std::sort
  std::vector<std::uint32_t> order(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) order[i] = static_cast<std::uint32_t>(keys[i]);
  return order;
}

void requireFinitePositions(std::span<const Vec3> points, std::span<const AgentId> ids,
                            std::string_view what) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    // Within +-1e18 the squared distance of two points (at most 3 * (2e18)^2 = 1.2e37) is a
    // finite float; beyond, it overflows and the kd-tree's searches lose points.
    constexpr float kMax = 1e18f;
    auto inside = [](float v) { return std::fabs(v) <= kMax; };  // false for NaN
    if (inside(p.x) && inside(p.y) && inside(p.z)) continue;
    auto text = [](float v) -> std::string {
      return std::isnan(v) ? "nan" : std::isinf(v) ? (v > 0 ? "inf" : "-inf") : std::to_string(v);
    };
    const bool finite = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    throw std::invalid_argument(
        std::string(what) + ": agent " +
        (i < ids.size() ? std::to_string(ids[i].value()) : "#" + std::to_string(i)) +
        (finite ? " has a position beyond +-1e18 (" : " has a non-finite position (") + text(p.x) + ", " +
        text(p.y) + ", " + text(p.z) +
        (finite ? "); spatial queries need squared distances that fit a float"
                : "); spatial queries need finite positions"));
  }
}

void requireFiniteRows(PointRows rows, std::span<const AgentId> ids, std::string_view what) {
  const std::size_t d = rows.dimensions;
  if (d == 3) {
    static_assert(sizeof(Vec3) == 3 * sizeof(float));
    requireFinitePositions({reinterpret_cast<const Vec3*>(rows.coordinates.data()), rows.size()}, ids, what);
    return;
  }
  // The sum of d squares of differences up to 2 * kMax stays below 1.2e37, as in 3-D.
  const float kMax = static_cast<float>(1e18 * std::sqrt(3.0 / static_cast<double>(d)));
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t c = 0; c < d; ++c) {
      const float v = rows.coordinates[i * d + c];
      if (std::fabs(v) <= kMax) continue;
      throw std::invalid_argument(
          std::string(what) + ": agent " +
          (i < ids.size() ? std::to_string(ids[i].value()) : "#" + std::to_string(i)) + " has coordinate " +
          std::to_string(c) + " = " + (std::isnan(v) ? "nan" : std::to_string(v)) +
          (std::isfinite(v) ? ", beyond +-" + std::to_string(kMax) +
                                  "; spatial queries need squared distances "
                                  "that fit a float"
                            : "; spatial queries need finite coordinates"));
    }
}

std::string_view spatialIndexName(SpatialIndexKind kind) {
  return kind == SpatialIndexKind::Flann ? "flann" : "exact";
}

struct SpatialIndex::Impl {
  KdTree tree;                        // an exact 3-D index
  KdTreeOf<kAnyDimension> treeN;      // an exact index of any other dimension
  std::unique_ptr<FlannTrees> flann;  // a flann index
};

SpatialIndex::SpatialIndex() : impl_(std::make_unique<Impl>()) {}
SpatialIndex::~SpatialIndex() = default;
SpatialIndex::SpatialIndex(SpatialIndex&&) noexcept = default;
SpatialIndex& SpatialIndex::operator=(SpatialIndex&&) noexcept = default;

void SpatialIndex::build(std::span<const Vec3> points, std::span<const AgentId> ids, std::string_view what) {
  build(points, ids, what, SpatialIndexOptions{});
}

void SpatialIndex::build(std::span<const Vec3> points, std::span<const AgentId> ids, std::string_view what,
                         const SpatialIndexOptions& options) {
  if (points.size() != ids.size())
    throw std::invalid_argument("SpatialIndex::build: points and ids differ in size");
  requireFinitePositions(points, ids, what);
  dims_ = 3;
  points_.assign(points.begin(), points.end());
  coords_.clear();
  ids_.assign(ids.begin(), ids.end());
  buildIndex(options);
}

void SpatialIndex::build(PointRows rows, std::span<const AgentId> ids, std::string_view what,
                         const SpatialIndexOptions& options) {
  if (rows.dimensions == 3) {
    build({reinterpret_cast<const Vec3*>(rows.coordinates.data()), rows.size()}, ids, what, options);
    return;
  }
  if (rows.dimensions == 0 || rows.dimensions > 1000 || rows.coordinates.size() % rows.dimensions)
    throw std::invalid_argument("SpatialIndex::build: rows of 1 to 1000 coordinates expected");
  if (rows.size() != ids.size())
    throw std::invalid_argument("SpatialIndex::build: points and ids differ in size");
  requireFiniteRows(rows, ids, what);
  dims_ = rows.dimensions;
  points_.clear();
  coords_.assign(rows.coordinates.begin(), rows.coordinates.end());
  ids_.assign(ids.begin(), ids.end());
  buildIndex(options);
}

void SpatialIndex::buildIndex(const SpatialIndexOptions& options) {
  kind_ = options.kind;
  recall_ = 1;
  impl_->tree.buildRows(0, 3, [](std::size_t, float*) {});
  impl_->treeN.buildRows(0, 1, [](std::size_t, float*) {});
  impl_->flann.reset();
  const std::size_t n = ids_.size();
  if (kind_ == SpatialIndexKind::Flann) {
    if (!(options.precision > 0 && options.precision <= 1))
      throw std::invalid_argument("SpatialIndex::build: the precision must be in (0, 1]");
    if (n == 0) return;
    impl_->flann = std::make_unique<FlannTrees>(row(0), n, dims_, options.seed);
    calibrate(options);
  } else if (dims_ == 3) {
    impl_->tree.build(n, [&](std::size_t i) -> const Vec3& { return points_[i]; });
  } else {
    impl_->treeN.buildRows(n, dims_, [&](std::size_t i, float* x) { std::copy_n(row(i), dims_, x); });
  }
}

int SpatialIndex::flannChecks() const { return impl_->flann ? impl_->flann->checks() : 0; }

std::size_t SpatialIndex::bytes() const {
  return points_.size() * sizeof(Vec3) + coords_.size() * sizeof(float) + ids_.size() * sizeof(AgentId) +
         impl_->tree.bytes() + impl_->treeN.bytes() + (impl_->flann ? impl_->flann->bytes() : 0);
}

std::vector<SpatialIndex::Neighbour> SpatialIndex::kNearest(const Vec3& q, std::size_t k) const {
  std::vector<Neighbour> out;
  kNearest(q, k, out);
  return out;
}

void SpatialIndex::kNearest(const Vec3& q, std::size_t k, std::vector<Neighbour>& out) const {
  if (dims_ != 3)
    throw std::logic_error("SpatialIndex::kNearest: a 3-D query of a " + std::to_string(dims_) + "-D index");
  const float query[3] = {q.x, q.y, q.z};
  kNearest(query, k, out);
}

void SpatialIndex::kNearest(const float* q, std::size_t k, std::vector<Neighbour>& out) const {
  k = std::min(k, size());
  constexpr float kAll = std::numeric_limits<float>::infinity();
  if (kind_ == SpatialIndexKind::Exact) {
    if (dims_ == 3)
      impl_->tree.knn(q, k, kAll, out, byId());
    else
      impl_->treeN.knn(q, k, kAll, out, byId());
    return;
  }
  // FLANN's candidates, with distances as the exact index computes them, in its order.
  if (!impl_->flann) {
    out.clear();
    return;
  }
  impl_->flann->knn(q, k, out);
  for (Neighbour& nb : out) nb.distance2 = KdTreeOf<kAnyDimension>::distance2(q, row(nb.index), dims_);
  std::sort(out.begin(), out.end(), [&](const Neighbour& a, const Neighbour& b) {
    return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && ids_[a.index] < ids_[b.index]);
  });
}

std::vector<SpatialIndex::Neighbour> SpatialIndex::withinRadius(const Vec3& q, float radius) const {
  if (dims_ != 3)
    throw std::logic_error("SpatialIndex::withinRadius: a 3-D query of a " + std::to_string(dims_) +
                           "-D index");
  const float query[3] = {q.x, q.y, q.z};
  return withinRadius(query, radius);
}

std::vector<SpatialIndex::Neighbour> SpatialIndex::withinRadius(const float* q, float radius) const {
  if (kind_ != SpatialIndexKind::Exact)
    throw std::logic_error("SpatialIndex::withinRadius: radius queries need the exact index");
  std::vector<Neighbour> out;
  if (ids_.empty() || !(radius >= 0)) return out;
  // The tree keeps points with distance strictly below its bound; the next float above r^2
  // makes the query inclusive.
  const float bound = std::nextafter(radius * radius, std::numeric_limits<float>::infinity());
  if (dims_ == 3)
    impl_->tree.within(q, bound, out, byId());
  else
    impl_->treeN.within(q, bound, out, byId());
  return out;
}

void SpatialIndex::rowOf(std::size_t i, std::size_t want, std::size_t rowLength,
                         std::vector<Neighbour>& found, std::vector<Neighbour>& row) const {
  kNearest(this->row(i), want, found);
  rowFrom(i, found, rowLength, row);
}

void SpatialIndex::rowFrom(std::size_t i, const std::vector<Neighbour>& found, std::size_t rowLength,
                           std::vector<Neighbour>& row) {
  row.clear();
  bool selfSeen = false;
  for (const Neighbour& nb : found) {
    if (nb.index == i) {
      selfSeen = true;
      continue;
    }
    row.push_back(nb);
  }
  // Every point is finite (build refuses others), so the search finds `want` points; a
  // shorter row would be read past its end.
  if (row.size() < rowLength + (selfSeen ? 0 : 1))
    throw std::logic_error("SpatialIndex::kNearestOfEach: the index returned too few neighbours");
  // Without the point itself among the results (other points at distance 0 with smaller
  // ids, or an approximate search that missed it), drop the farthest instead so that every
  // row has the same length.
  if (!selfSeen) row.pop_back();
}

std::vector<std::uint32_t> SpatialIndex::kNearestOfEach(std::size_t k, std::size_t& rowLength,
                                                        std::vector<float>* distances2) const {
  std::size_t n = size();
  rowLength = n == 0 ? 0 : std::min(k, n - 1);
  std::vector<std::uint32_t> table = hugePageVector<std::uint32_t>(n * rowLength);
  if (distances2) {
    distances2->clear();
    reserveHugePages(*distances2, n * rowLength);
    distances2->assign(n * rowLength, 0.0f);
  }
  if (rowLength == 0) return table;
  const std::size_t want = rowLength + 1;  // the point itself comes back too
  auto store = [&](std::size_t i, const std::vector<Neighbour>& row) {
    for (std::size_t j = 0; j < rowLength; ++j) {
      table[i * rowLength + j] = row[j].index;
      if (distances2) (*distances2)[i * rowLength + j] = row[j].distance2;
    }
  };
  // The exact trees search every point's neighbours leaf by leaf (KdTreeOf::knnOfEach); each
  // result goes to its own row, so the order changes speed, not results.
  auto fromTree = [&](const auto& tree) {
    tbb::enumerable_thread_specific<std::vector<Neighbour>> rows;
    tree.knnOfEach(want, byId(), [&](std::uint32_t i, const std::vector<Neighbour>& found) {
      std::vector<Neighbour>& row = rows.local();
      rowFrom(i, found, rowLength, row);
      store(i, row);
    });
  };
  if (kind_ == SpatialIndexKind::Exact && dims_ == 3) {
    fromTree(impl_->tree);
  } else if (kind_ == SpatialIndexKind::Exact) {
    fromTree(impl_->treeN);
  } else {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const auto& range) {
      std::vector<Neighbour> found, row;
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        rowOf(i, want, rowLength, found, row);
        store(i, row);
      }
    });
  }
  return table;
}

// The checks of the flann index: doubled from 4 (k + 1) until a sample of 100 points (drawn
// from the seed) finds, per point, at least the declared share of its exact k nearest others
// plus a margin of 0.02 (the sample's own spread), or until a query checks every point.
void SpatialIndex::calibrate(const SpatialIndexOptions& options) {
  const std::size_t n = size();
  const std::size_t k = std::min(options.k, n - 1);
  if (k == 0) {
    recall_ = 1;
    return;
  }
  const std::size_t m = std::min<std::size_t>(n, 100);
  std::set<std::uint32_t> picked;
  CounterRng random(options.seed, 0x63616c6962);  // "calib"
  while (picked.size() < m) picked.insert(static_cast<std::uint32_t>(random.nextBelow(n)));
  const std::vector<std::uint32_t> sample(picked.begin(), picked.end());
  // The exact k nearest others of each sampled point, by brute force.
  std::vector<std::uint32_t> exact(m * k);
  tbb::parallel_for(std::size_t{0}, m, [&](std::size_t s) {
    std::vector<Neighbour> best;
    auto before = [&](const Neighbour& a, const Neighbour& b) {
      return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && ids_[a.index] < ids_[b.index]);
    };
    for (std::uint32_t j = 0; j < n; ++j) {
      if (j == sample[s]) continue;
      const Neighbour c{j, KdTreeOf<kAnyDimension>::distance2(row(sample[s]), row(j), dims_)};
      if (best.size() == k && !before(c, best.back())) continue;
      best.insert(std::upper_bound(best.begin(), best.end(), c, before), c);
      if (best.size() > k) best.pop_back();
    }
    for (std::size_t j = 0; j < k; ++j) exact[s * k + j] = best[j].index;
  });
  const double target = std::min(1.0, options.precision + 0.02);
  int checks = static_cast<int>(std::max<std::size_t>(32, 4 * (k + 1)));
  for (;;) {
    impl_->flann->setChecks(checks);
    recall_ = recallOf(sample, exact, k);
    if (recall_ >= target || static_cast<std::size_t>(checks) >= n) break;
    checks = static_cast<int>(std::min<std::size_t>(2 * static_cast<std::size_t>(checks), n));
  }
}

double SpatialIndex::recallOf(std::span<const std::uint32_t> sample, std::span<const std::uint32_t> exact,
                              std::size_t k) const {
  std::vector<Neighbour> found, row;
  std::size_t hits = 0;
  for (std::size_t s = 0; s < sample.size(); ++s) {
    rowOf(sample[s], k + 1, k, found, row);
    for (std::size_t j = 0; j < k; ++j)
      for (const Neighbour& nb : row) hits += nb.index == exact[s * k + j];
  }
  return static_cast<double>(hits) / static_cast<double>(sample.size() * k);
}

}  // namespace framework
