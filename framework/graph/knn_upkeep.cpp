#include "framework/graph/knn_upkeep.h"
#include "framework/graph/kd_tree.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace framework {

namespace {

// The squared distance as the kd-tree computes it (kd_tree.h: the squares of the
// component differences, added in float, in order), so that rows sort exactly as its results.
float distance2(const Vec3& a, const Vec3& b) { return KdTree::distance2(&a.x, &b.x); }

struct Candidate {
  std::uint32_t index;
  float distance2;
};

// Float rounding in the distances: a bound must clear the k-th distance by this much.
double slack(double a, double b) { return 1e-5 * (std::abs(a) + std::abs(b)) + 1e-30; }

}  // namespace

KnnUpkeep::KnnUpkeep(std::size_t k, std::size_t extra)
    : k_(k), m_(k + (extra ? extra : std::max<std::size_t>(4, k))) {
  if (k == 0) throw std::invalid_argument("KnnUpkeep: k must be positive");
}

void KnnUpkeep::rebuild(std::span<const Vec3> points, std::span<const AgentId> ids, std::string_view what) {
  ++counts_.rebuilds;
  ids_.assign(ids.begin(), ids.end());
  reference_.assign(points.begin(), points.end());
  index_.build(points, ids, what);
  std::vector<float> d2;
  candidates_ = index_.kNearestOfEach(m_, mRow_, &d2);
  const std::size_t n = points.size();
  row_ = n == 0 ? 0 : std::min(k_, n - 1);
  table_.assign(n * row_, 0);
  d2_.assign(n * row_, 0.0f);
  bound_.assign(n, 0.0);
  for (std::size_t i = 0; i < n && mRow_ > 0; ++i)
    bound_[i] = std::sqrt(static_cast<double>(d2[i * mRow_ + mRow_ - 1]));
}

void KnnUpkeep::update(std::span<const Vec3> points, std::span<const AgentId> ids, std::string_view what) {
  if (points.size() != ids.size())
    throw std::invalid_argument("KnnUpkeep::update: points and ids differ in size");
  requireFinitePositions(points, ids, what);
  // A new reference when the agents changed; the rows are then computed as after any move
  // (of 0), so that ties at the k-th place go to the lower id whatever the history.
  if (ids_.size() != ids.size() || !std::equal(ids.begin(), ids.end(), ids_.begin()) || ids.empty())
    rebuild(points, ids, what);
  else
    ++counts_.updates;
  const std::size_t n = points.size();
  std::vector<double> moved(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      double dx = static_cast<double>(points[i].x) - reference_[i].x,
             dy = static_cast<double>(points[i].y) - reference_[i].y,
             dz = static_cast<double>(points[i].z) - reference_[i].z;
      moved[i] = std::sqrt(dx * dx + dy * dy + dz * dz);
    }
  });
  const double farthest = n ? *std::max_element(moved.begin(), moved.end()) : 0.0;
  const bool everyone = mRow_ + 1 >= n;  // every other point is a candidate: always exact
  std::vector<std::uint8_t> requeried(n, 0);
  auto before = [&](const Candidate& a, const Candidate& b) {
    return a.distance2 != b.distance2 ? a.distance2 < b.distance2 : ids[a.index] < ids[b.index];
  };
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const auto& range) {
    std::vector<Candidate> row;
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      row.clear();
      for (std::size_t j = 0; j < mRow_; ++j) {
        std::uint32_t c = candidates_[i * mRow_ + j];
        row.push_back({c, distance2(points[i], points[c])});
      }
      std::partial_sort(row.begin(), row.begin() + static_cast<std::ptrdiff_t>(row_), row.end(), before);
      double kth = row_ ? std::sqrt(static_cast<double>(row[row_ - 1].distance2)) : 0.0;
      double reach = bound_[i] - moved[i] - farthest;
      if (!everyone && !(kth + slack(kth, bound_[i]) < reach)) {
        // Not verified: every point now within `kth` of i was within kth + farthest of i's
        // current position at the reference.
        requeried[i] = 1;
        double radius = kth + farthest;
        radius += slack(radius, 0) + 1e-6 * radius;
        row.clear();
        for (const SpatialIndex::Neighbour& nb : index_.withinRadius(points[i], static_cast<float>(radius)))
          if (nb.index != i) row.push_back({nb.index, distance2(points[i], points[nb.index])});
        std::partial_sort(row.begin(), row.begin() + static_cast<std::ptrdiff_t>(row_), row.end(), before);
      }
      for (std::size_t j = 0; j < row_; ++j) {
        table_[i * row_ + j] = row[j].index;
        d2_[i * row_ + j] = row[j].distance2;
      }
    }
  });
  std::size_t again = static_cast<std::size_t>(std::count(requeried.begin(), requeried.end(), 1));
  counts_.requeried += again;
  counts_.verified += n - again;
  // Many rows past their bounds: renew the reference (the table just computed stands).
  if (again * 10 > n) {
    std::vector<std::uint32_t> table = std::move(table_);
    std::vector<float> d2 = std::move(d2_);
    rebuild(points, ids, what);
    table_ = std::move(table);
    d2_ = std::move(d2);
  }
}

}  // namespace framework
