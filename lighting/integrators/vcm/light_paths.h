#pragma once
// One iteration's light sub-paths: N paths (one per pixel), each keyed by (seed, iteration,
// path index), traced in fixed blocks of paths in parallel. Each block keeps its own vertices
// and its own light-tracing splats (the t = 1 technique: a vertex connected to the camera), and
// the blocks are joined in block order, so the vertices, their order and the film's sums are the
// same whatever the thread count.

#include <cstdint>
#include <vector>

#include "framework/distributed/comm.h"
#include "lighting/integrators/vcm/bidir_vertex.h"
#include "lighting/render/tile_driver.h"

namespace lighting {

// A stored light sub-path vertex (non-delta surfaces only: no connection or merging at a delta
// vertex), with the MIS quantities of the sub-path up to it.
struct LightVertex {
  VertexBsdf bsdf;
  Rgb throughput;
  int length = 0;  // segments from the light
  float dVCM = 0, dVC = 0, dVM = 0;
};

// A light-tracing contribution to one pixel's sum.
struct Splat {
  std::uint32_t pixel = 0;
  Rgb value;
};

struct LightPathSettings {
  std::uint64_t seed = 0;
  int iteration = 0;
  int maxDepth = 32;
  MisFactors factors;
  Strategy strategy;
  bool keepVertices = true;  // for connections from camera vertices and for merging
  const std::atomic<bool>* stop = nullptr;
  // Over several ranks: each traces the blocks dealt to it round robin, and every rank receives
  // every block (vertices and splats), so all hold one process's iteration.
  const framework::Comm* comm = nullptr;
};

class LightPaths {
 public:
  static constexpr int kBlockSize = 256;  // paths per block: the unit of work and of order

  // Traces `count` light sub-paths (in the caller's TBB arena) and adds their light-tracing
  // splats to `film` (3 doubles per pixel) in block order. Returns false when `stop` was set
  // before every block was traced, on any rank (the iteration is then incomplete and nothing is
  // added). A collective over settings.comm's ranks.
  bool trace(const Scene& scene, const ImagePlane& plane, const LightPathSettings& settings,
             std::uint32_t count, std::vector<double>& film);

  const std::vector<LightVertex>& vertices() const { return vertices_; }
  // The vertices of path `path`: [pathStart(path), pathStart(path + 1)).
  std::uint32_t pathStart(std::uint32_t path) const { return starts_[path]; }
  std::uint32_t pathCount() const { return static_cast<std::uint32_t>(starts_.size()) - 1; }
  const RayCounts& counts() const { return counts_; }
  // The most the vertices (the blocks' and the joined) and the splats occupied in one iteration.
  std::size_t bytes() const { return bytes_; }

 private:
  std::vector<LightVertex> vertices_;
  std::vector<std::uint32_t> starts_{0};
  RayCounts counts_;
  std::size_t bytes_ = 0;
};

}  // namespace lighting
