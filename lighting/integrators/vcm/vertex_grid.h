#pragma once
// The light vertices of an iteration in a hashed uniform grid of cells twice the merging
// radius wide (as SmallVCM's), for vertex merging: a query visits the 2 x 2 x 2 cells that
// cover its sphere. The build sorts (cell, vertex index) keys in parallel; a query visits each
// cell's vertices in index order, so a merge's sum does not depend on the threads.

#include <cstdint>
#include <vector>

#include "lighting/integrators/vcm/light_paths.h"

namespace lighting {

class VertexGrid {
 public:
  // Indexes `vertices` (kept by reference until the next build) for queries of `radius`.
  void build(const std::vector<LightVertex>& vertices, float radius);

  // Calls f(vertex) for every vertex within the radius of `p`, each once, in a fixed order.
  template <typename F>
  void forEachNear(const Vec3& p, F&& f) const {
    if (!vertices_ || vertices_->empty()) return;
    std::uint32_t buckets[8];
    const int n = bucketsAround(p, buckets);
    const float r2 = radius_ * radius_;
    for (int b = 0; b < n; ++b)
      for (std::uint32_t k = starts_[buckets[b]]; k < starts_[buckets[b] + 1]; ++k) {
        const LightVertex& v = (*vertices_)[order_[k]];
        if (lengthSquared(v.bsdf.hit.p - p) <= r2) f(v);
      }
  }

  std::size_t bytes() const {
    return order_.capacity() * sizeof(std::uint32_t) + starts_.capacity() * sizeof(std::uint32_t);
  }

 private:
  std::uint32_t bucketOf(std::int64_t x, std::int64_t y, std::int64_t z) const;
  // The distinct buckets of the 2 x 2 x 2 cells around p, sorted; returns how many.
  int bucketsAround(const Vec3& p, std::uint32_t out[8]) const;

  const std::vector<LightVertex>* vertices_ = nullptr;
  float radius_ = 0, invCell_ = 0;
  std::vector<std::uint32_t> order_;   // vertex indices by bucket, then by index
  std::vector<std::uint32_t> starts_;  // bucket b holds order_[starts_[b], starts_[b + 1])
};

}  // namespace lighting
