#include "framework/graph/spatial_index.h"

#include <algorithm>
#include <cmath>
#include <flann/flann.hpp>
#include <limits>
#include <stdexcept>
#include <tbb/parallel_for.h>

namespace framework {

struct SpatialIndex::Impl {
  using Tree = flann::KDTreeSingleIndex<flann::L2_Simple<float>>;
  std::unique_ptr<Tree> tree;
};

SpatialIndex::SpatialIndex() : impl_(std::make_unique<Impl>()) {}
SpatialIndex::~SpatialIndex() = default;
SpatialIndex::SpatialIndex(SpatialIndex&&) noexcept = default;
SpatialIndex& SpatialIndex::operator=(SpatialIndex&&) noexcept = default;

void SpatialIndex::build(std::span<const Vec3> points, std::span<const AgentId> ids) {
  if (points.size() != ids.size())
    throw std::invalid_argument("SpatialIndex::build: points and ids differ in size");
  points_.assign(points.begin(), points.end());
  ids_.assign(ids.begin(), ids.end());
  impl_->tree.reset();
  if (points_.empty()) return;
  flann::Matrix<float> data(reinterpret_cast<float*>(points_.data()), points_.size(), 3);
  // reorder=false: the tree indexes our copy in place instead of keeping a second one.
  impl_->tree = std::make_unique<Impl::Tree>(data, flann::KDTreeSingleIndexParams(10, false));
  impl_->tree->buildIndex();
}

void SpatialIndex::order(std::vector<Neighbour>& result) const {
  std::sort(result.begin(), result.end(), [&](const Neighbour& a, const Neighbour& b) {
    return a.distance2 != b.distance2 ? a.distance2 < b.distance2 : ids_[a.index] < ids_[b.index];
  });
}

std::vector<SpatialIndex::Neighbour> SpatialIndex::kNearest(const Vec3& q, std::size_t k) const {
  std::vector<Neighbour> out;
  k = std::min(k, points_.size());
  if (k == 0) return out;
  flann::KNNSimpleResultSet<float> result(k);
  const float query[3] = {q.x, q.y, q.z};
  impl_->tree->findNeighbors(result, query, flann::SearchParams(-1, 0.0f, true));
  std::vector<std::size_t> indices(k);
  std::vector<float> dists(k);
  std::size_t n = std::min(result.size(), k);
  result.copy(indices.data(), dists.data(), n, true);
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    out.push_back({static_cast<std::uint32_t>(indices[i]), dists[i]});
  order(out);
  return out;
}

std::vector<SpatialIndex::Neighbour> SpatialIndex::withinRadius(const Vec3& q,
                                                                float radius) const {
  std::vector<Neighbour> out;
  if (points_.empty() || !(radius >= 0)) return out;
  // FLANN keeps points with distance strictly below its bound; the next float above r^2 makes
  // the query inclusive.
  float bound = std::nextafter(radius * radius, std::numeric_limits<float>::infinity());
  flann::RadiusResultSet<float> result(bound);
  const float query[3] = {q.x, q.y, q.z};
  impl_->tree->findNeighbors(result, query, flann::SearchParams(-1, 0.0f, true));
  std::size_t n = result.size();
  std::vector<std::size_t> indices(n);
  std::vector<float> dists(n);
  result.copy(indices.data(), dists.data(), n, true);
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    out.push_back({static_cast<std::uint32_t>(indices[i]), dists[i]});
  order(out);
  return out;
}

std::vector<std::uint32_t> SpatialIndex::kNearestOfEach(std::size_t k, std::size_t& rowLength,
                                                        std::vector<float>* distances2) const {
  std::size_t n = points_.size();
  rowLength = n == 0 ? 0 : std::min(k, n - 1);
  std::vector<std::uint32_t> table(n * rowLength);
  if (distances2) distances2->assign(n * rowLength, 0.0f);
  if (rowLength == 0) return table;
  const std::size_t want = rowLength + 1;  // the point itself comes back too
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const auto& range) {
    flann::KNNSimpleResultSet<float> result(want);
    std::vector<std::size_t> indices(want);
    std::vector<float> dists(want);
    std::vector<Neighbour> row;
    const flann::SearchParams params(-1, 0.0f, true);
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      result.clear();
      impl_->tree->findNeighbors(result, &points_[i].x, params);
      std::size_t got = std::min(result.size(), want);
      result.copy(indices.data(), dists.data(), got, true);
      row.clear();
      bool selfSeen = false;
      for (std::size_t j = 0; j < got; ++j) {
        if (indices[j] == i) {
          selfSeen = true;
          continue;
        }
        row.push_back({static_cast<std::uint32_t>(indices[j]), dists[j]});
      }
      order(row);
      // Without the point itself among the results (other points at distance 0), drop the
      // farthest instead so that every row has the same length.
      if (!selfSeen) row.pop_back();
      for (std::size_t j = 0; j < rowLength; ++j) {
        table[i * rowLength + j] = row[j].index;
        if (distances2) (*distances2)[i * rowLength + j] = row[j].distance2;
      }
    }
  });
  return table;
}

}  // namespace framework
