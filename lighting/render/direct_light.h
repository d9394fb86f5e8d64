#pragma once
// Direct lighting by next-event estimation, written once for every integrator. A
// ShadowOracle may answer "is this light visible from here?" without a shadow ray: the
// photon mapper's shadow photons and the ALA penumbra sensors both plug in here.

#include "lighting/core/sampler.h"
#include "lighting/render/integrator.h"
#include "lighting/scene/scene.h"

namespace lighting {

enum class Visibility { Unknown, Visible, Occluded };

class ShadowOracle {
 public:
  virtual ~ShadowOracle() = default;
  // Visibility of light `light` from the surface point of `hit`; Unknown means "trace it".
  virtual Visibility visibility(const SurfaceHit& hit, int light) const = 0;
};

struct DirectOptions {
  // Weight the light sample against BSDF sampling with the power heuristic (the caller then
  // adds MIS-weighted emission found by BSDF-sampled rays). Off: plain light sampling.
  bool mis = true;
  const ShadowOracle* oracle = nullptr;
};

// One light sample's contribution f * Li * |cos| / pdf (times the MIS weight) at a non-delta
// surface, seen from direction wo.
Rgb estimateDirect(const Scene& scene, const SurfaceHit& hit, const Material& material, const Vec3& wo,
                   Sampler& sampler, RayCounts& counts, const DirectOptions& options = {});

// MIS weight of emission found by a BSDF-sampled ray that left `from` with density
// `bsdfPdf` and hit light `light` at `lightHit`.
float emissionMisWeight(const Scene& scene, const Vec3& from, float bsdfPdf, const Ray& ray,
                        const SurfaceHit& lightHit);

}  // namespace lighting
