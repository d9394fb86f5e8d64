#pragma once
// The camera side of one iteration: a camera sub-path per pixel sample (the TileDriver's
// per-pixel streams), whose every non-delta vertex is connected to a light (next-event
// estimation, s = 1), to the vertices of one light sub-path of the iteration (s >= 2) and, for
// vcm, merged with the light vertices within the iteration's radius; emission it hits is the
// s = 0 technique. Each contribution carries its MIS weight (tech. rep. (37)-(45)).

#include "lighting/integrators/vcm/light_paths.h"
#include "lighting/integrators/vcm/vertex_grid.h"
#include "lighting/render/tile_driver.h"

namespace lighting {

// What the camera side reads of its iteration.
struct CameraIteration {
  const LightPaths* lightPaths = nullptr;
  const VertexGrid* grid = nullptr;  // null: no merging (bdpt)
  const ImagePlane* plane = nullptr;
  MisFactors factors;
  Strategy strategy;
  int maxDepth = 32;
};

class CameraPaths : public SampleEstimator {
 public:
  explicit CameraPaths(const CameraIteration& iteration) : it_(iteration) {}
  Rgb Li(const Scene& scene, const Ray& ray, Sampler& sampler, RayCounts& counts) const override;

 private:
  // s = 0: the camera sub-path hit a light at `hit`, its previous vertex at `previous`.
  Rgb emission(const Scene& scene, const SurfaceHit& hit, const Vec3& previous,
               const SubPathState& state) const;
  // s = 1: a light sample from the vertex.
  Rgb direct(const Scene& scene, const VertexBsdf& v, const SubPathState& state, Sampler& sampler,
             RayCounts& counts) const;
  // s >= 2, t >= 2: the vertex connected to every vertex of light sub-path `path`.
  Rgb connect(const Scene& scene, const VertexBsdf& v, const SubPathState& state, std::uint32_t path,
              RayCounts& counts) const;
  // Vertex merging with the light vertices around the vertex.
  Rgb merge(const VertexBsdf& v, const SubPathState& state) const;

  CameraIteration it_;
};

}  // namespace lighting
