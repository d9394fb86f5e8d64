#pragma once
// Unbiased path tracing: next-event estimation with multiple importance sampling (power
// heuristic), Fresnel glass, Russian roulette. The converged reference for every comparison.

#include "lighting/render/integrator.h"

namespace lighting {

// The path tracer's parameters (spp, max_depth, seed) are the RenderOptions every integrator
// shares; it has no settings of its own.
class PathTracer : public TileIntegrator {
 public:
  std::string name() const override { return "path"; }
  nlohmann::json settings() const override { return nlohmann::json::object(); }

 protected:
  void prepare(const Scene& scene, const RenderOptions& options) override { maxDepth_ = options.maxDepth; }
  Rgb Li(const Scene& scene, const Ray& ray, Sampler& sampler, RayCounts& counts) const override;

 private:
  int maxDepth_ = 32;
};

}  // namespace lighting
