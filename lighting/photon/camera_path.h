#pragma once
// The camera path shared by the photon-style integrators (pm and ala): through mirrors and
// glass to the first diffuse surface, then the terms both evaluate there.

#include "lighting/core/sampler.h"
#include "lighting/render/direct_light.h"
#include "lighting/render/integrator.h"
#include "lighting/scene/scene.h"

namespace lighting {

class PhotonMaps;

// The first diffuse surface a camera ray reaches through mirrors and glass (lobes chosen by
// `sampler`); `wo` points back along the last segment, `throughput` is the specular chain's
// weight and `distance` the path length. Emission met on the way is added to `emitted`.
bool firstDiffuseHit(const Scene& scene, Ray ray, Sampler& sampler, int maxDepth, SurfaceHit& hit, Vec3& wo,
                     Rgb& throughput, float& distance, RayCounts& counts, Rgb* emitted = nullptr);

// Direct light at that surface (light sampling, `directSamples` samples averaged, shadow rays
// asked of `oracle` first) plus the caustics of `caustics` (when not null), as radiance
// towards `wo`; `n` is the shading normal on wo's side.
Rgb directAndCaustics(const Scene& scene, const SurfaceHit& hit, const Vec3& wo, const Vec3& n,
                      Sampler& sampler, RayCounts& counts, const ShadowOracle* oracle, int directSamples,
                      const PhotonMaps* caustics);

}  // namespace lighting
