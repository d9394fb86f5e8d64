#pragma once
// The camera path shared by the photon-style integrators (pm and ala): through mirrors and
// glass to the first diffuse surface, then the terms both evaluate there.

#include "lighting/core/sampler.h"
#include "lighting/render/direct_light.h"
#include "lighting/render/integrator.h"
#include "lighting/scene/scene.h"

namespace lighting {

class PhotonMaps;

// The walk every photon-style estimate makes, written once: `ray` through mirrors and glass
// (one lobe sampled per bounce: two numbers for the direction, then one for the lobe) to the
// first diffuse surface, for at most `maxSegments` intersections. The camera path, the final
// gather's rays and the ALA sensors' and oracle's gathers all walk with it.
struct SpecularWalk {
  SurfaceHit hit;                   // the last surface met: diffuse, or the emitter that ended the walk
  Vec3 wo;                          // back along the last segment
  Vec3 n;                           // at a diffuse end: the shading normal on wo's side
  Rgb weight{1.0f};                 // the specular chain's throughput
  float firstDistance = kInfinity;  // length of the first segment (infinite if it left the scene)
  float distance = 0;               // length of the whole walk
  int segments = 0;                 // intersections traced
  bool metEmitter = false;          // the walk ended on an emitter (seen directly or through S*)
};
// True at a diffuse surface; false when the walk leaves the scene, meets an emitter, is absorbed
// (a lobe with no weight) or runs out of segments.
bool walkToDiffuse(const Scene& scene, Ray ray, Sampler& sampler, int maxSegments, SpecularWalk& walk);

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
