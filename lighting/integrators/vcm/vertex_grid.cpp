#include "lighting/integrators/vcm/vertex_grid.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>

namespace lighting {

std::uint32_t VertexGrid::bucketOf(std::int64_t x, std::int64_t y, std::int64_t z) const {
  // Teschner et al. 2003's spatial hash, over as many buckets as vertices.
  const auto h = (static_cast<std::uint64_t>(x) * 73856093u) ^ (static_cast<std::uint64_t>(y) * 19349663u) ^
                 (static_cast<std::uint64_t>(z) * 83492791u);
  return static_cast<std::uint32_t>(h % (starts_.size() - 1));
}

int VertexGrid::bucketsAround(const Vec3& p, std::uint32_t out[8]) const {
  std::int64_t lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const float c = p[a] * invCell_;
    const float cell = std::floor(c);
    lo[a] = static_cast<std::int64_t>(cell);
    // The sphere of radius r = half a cell reaches the neighbour on the side p is nearer to.
    hi[a] = c - cell < 0.5f ? lo[a] - 1 : lo[a] + 1;
    if (hi[a] < lo[a]) std::swap(lo[a], hi[a]);
  }
  int n = 0;
  for (std::int64_t x : {lo[0], hi[0]})
    for (std::int64_t y : {lo[1], hi[1]})
      for (std::int64_t z : {lo[2], hi[2]}) out[n++] = bucketOf(x, y, z);
  std::sort(out, out + n);
  return static_cast<int>(std::unique(out, out + n) - out);
}

void VertexGrid::build(const std::vector<LightVertex>& vertices, float radius) {
  vertices_ = &vertices;
  radius_ = radius;
  invCell_ = 1.0f / (2.0f * radius);
  const std::size_t n = vertices.size();
  const std::size_t buckets = std::max<std::size_t>(n, 1);
  starts_.assign(buckets + 1, 0);
  // Keys (bucket, index), computed and sorted in parallel; unique, so the order is total.
  std::vector<std::uint64_t> keys(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    const Vec3& p = vertices[i].bsdf.hit.p;
    const auto cell = [&](int a) { return static_cast<std::int64_t>(std::floor(p[a] * invCell_)); };
    keys[i] = (static_cast<std::uint64_t>(bucketOf(cell(0), cell(1), cell(2))) << 32) | i;
  });
  tbb::parallel_sort(keys.begin(), keys.end());
  order_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    order_[k] = static_cast<std::uint32_t>(keys[k]);
    ++starts_[(keys[k] >> 32) + 1];
  }
  for (std::size_t b = 0; b < buckets; ++b) starts_[b + 1] += starts_[b];
}

}  // namespace lighting
