#pragma once
// An exact kd-tree over the positions of a vector of records (FLANN's single-index tree with
// L2 distance), with k-nearest and radius queries that are safe to call from many threads.
// The records must start with a `Vec3 position`; the tree reads them in place by stride.

#include <flann/flann.hpp>

#include <cstddef>
#include <memory>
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

  // Takes the records; the tree is built at once (deterministic: FLANN's single-index tree
  // splits by the data alone, no random numbers).
  void build(std::vector<Record> records) {
    records_ = std::move(records);
    index_.reset();
    if (records_.empty()) return;
    static_assert(offsetof(Record, position) == 0, "position must be the first member");
    flann::Matrix<float> points(reinterpret_cast<float*>(records_.data()), records_.size(), 3,
                                sizeof(Record));
    index_ = std::make_unique<Index>(points, flann::KDTreeSingleIndexParams(kLeafSize, true));
    index_->buildIndex();
  }

  const std::vector<Record>& records() const { return records_; }
  std::size_t size() const { return records_.size(); }
  bool empty() const { return records_.empty(); }

  // The k nearest records within sqrt(maxDistance2), nearest first; ties broken by index.
  void knn(const Vec3& p, int k, float maxDistance2, std::vector<Neighbour>& out) const {
    out.clear();
    if (!index_ || k <= 0) return;
    flann::KNNRadiusResultSet<float> result(maxDistance2, static_cast<std::size_t>(k));
    collect(p, result, out);
  }

  // Every record within sqrt(radius2), nearest first.
  void withinRadius(const Vec3& p, float radius2, std::vector<Neighbour>& out) const {
    out.clear();
    if (!index_) return;
    flann::RadiusResultSet<float> result(radius2);
    collect(p, result, out);
  }

  // Records plus the tree: FLANN's node pool and index permutation (usedMemory) and the
  // reordered copy of the positions it keeps for cache-friendly leaves.
  std::size_t recordBytes() const { return records_.size() * sizeof(Record); }
  std::size_t treeBytes() const {
    if (!index_) return 0;
    return static_cast<std::size_t>(index_->usedMemory()) + records_.size() * 3 * sizeof(float);
  }
  std::size_t bytes() const { return recordBytes() + treeBytes(); }

 private:
  using Index = flann::KDTreeSingleIndex<flann::L2_Simple<float>>;
  static constexpr int kLeafSize = 10;

  template <typename ResultSet>
  void collect(const Vec3& p, ResultSet& result, std::vector<Neighbour>& out) const {
    float query[3] = {p.x, p.y, p.z};
    index_->findNeighbors(result, query, flann::SearchParams(flann::FLANN_CHECKS_UNLIMITED, 0.0f, true));
    std::size_t n = result.size();
    if (n == 0) return;
    thread_local std::vector<std::size_t> indices;
    thread_local std::vector<float> dists;
    indices.resize(n);
    dists.resize(n);
    result.copy(indices.data(), dists.data(), n, true);
    out.resize(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = {static_cast<std::uint32_t>(indices[i]), dists[i]};
  }

  std::vector<Record> records_;
  std::unique_ptr<Index> index_;
};

}  // namespace lighting
