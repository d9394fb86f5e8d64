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

// The density with which the caller's path picks its next direction at a surface point, when it
// is not the BSDF's alone (a guided path tracer's mixture of the BSDF and a guide): the light
// sample's MIS weight is taken against it.
class ScatterDensity {
 public:
  virtual ~ScatterDensity() = default;
  virtual float pdf(const Vec3& wi) const = 0;  // solid-angle density of the unit direction wi
};

struct DirectOptions {
  // Weight the light sample against BSDF sampling with the power heuristic (the caller then
  // adds MIS-weighted emission found by BSDF-sampled rays). Off: plain light sampling.
  bool mis = true;
  const ShadowOracle* oracle = nullptr;
  // The path's own density of directions for the MIS weight; null: the BSDF's (bsdfPdf).
  const ScatterDensity* scatter = nullptr;
  // The probability of choosing each light, one per scene light, summing to 1 (every light that
  // emits must have one above 0, or the estimate loses its light); null: the scene's (by power).
  const float* lightPmf = nullptr;
  // The probability with which the light sample is taken at all (its random number drawn first,
  // only when below 1): a caller that knows a point is in shadow traces its shadow ray that
  // seldom, and the sample that is taken counts 1 / probability, so the estimate keeps its mean
  // (the skipped samples count as answered "occluded"). The MIS weights take the light
  // strategy's density times it, and so must emissionMisWeight.
  float sampleProbability = 1.0f;
};

// The light `lightPmf` (one probability per light of the scene) picks for the number u, and its
// probability; -1 when there is none.
int sampleLightFrom(const float* lightPmf, std::size_t lights, float u, float& pmf);

// One light sample's contribution f * Li * |cos| / pdf (times the MIS weight) at a non-delta
// surface, seen from direction wo.
Rgb estimateDirect(const Scene& scene, const SurfaceHit& hit, const Material& material, const Vec3& wo,
                   Sampler& sampler, RayCounts& counts, const DirectOptions& options = {});

// MIS weight of emission found by a BSDF-sampled ray that left `from` with density
// `bsdfPdf` and hit light `light` at `lightHit`.
// `lightPmf` is the light selection of the light samples taken at `from` (DirectOptions), null
// for the scene's.
float emissionMisWeight(const Scene& scene, const Vec3& from, float bsdfPdf, const Ray& ray,
                        const SurfaceHit& lightHit, const float* lightPmf = nullptr,
                        float lightSampleProbability = 1.0f);

}  // namespace lighting
