#pragma once
// The four sensors of Table 1, as measurements at a point of a surface. Each is a framework
// sensor kind of the ALA agent (ala_model.json); the gold miner (gold_miner.h) decides where
// and how many. Distances are measured in scene radii, so the medians of Table 1 mean the
// same thing at any scene scale; every division is guarded.
//
//   irradiance  E = direct (light sampling with shadow rays) + one-bounce indirect (a small
//               cosine-sampled gather, through mirrors and glass, whose diffuse hits return
//               albedo / pi times their own direct irradiance, one light sample each).
//               Value: luminance of E.
//   penumbra    for `samples` points on the light (sampleLi, stratified), the surfaces
//               crossed between the sensor and that point, averaged, divided by the mean
//               distance to those points (in scene radii, at least 1e-3). A sensor whose own
//               surface faces away from the light counts one crossing (its surface).
//   geometry    mean of radius / d_k over three directions 45 degrees off the normal,
//               120 degrees apart in azimuth (random rotation); d_k is clamped to at least
//               minDistance scene radii; a direction that leaves the scene counts 0.
//   proximity   agent density around the sensor, as the expected number of agents within
//               `radius` (k-nearest estimate, k = 16, framework SpatialIndex).

#include <cstdint>

#include "framework/graph/spatial_index.h"
#include "lighting/ala/casting.h"
#include "lighting/core/sampler.h"
#include "lighting/photon/final_gather.h"
#include "lighting/scene/scene.h"

namespace lighting {

// A point on a surface with the unit normal of the side being sensed.
struct SensorSite {
  Vec3 p;
  Vec3 n;
};

// Places a sensor `distance` (world units) from the agent at `site` along the unit tangent
// `tangent`, projected back onto a surface facing the same way (a ray along -n from above the
// target point). False when a wall lies in the way, nothing is below, or the surface found
// turns away (cosine with n below 0.9) or is an emitter.
bool placeSensor(const Scene& scene, const SensorSite& agent, const Vec3& tangent, float distance,
                 SensorSite& out);

struct PenumbraReading {
  float value = 0;
  int samples = 0, blocked = 0;  // light samples and how many met at least one surface
};
PenumbraReading measurePenumbra(const Scene& scene, const SensorSite& s, int light, int samples, Sampler& rng,
                                int maxCrossings = kMaxCrossings);

float measureGeometryGradient(const Scene& scene, const SensorSite& s, float rotation, float minDistance);

struct IrradianceReading {
  Rgb direct, indirect;
  float value = 0;  // luminance of direct + indirect
};
// Follows `ray` through mirrors and glass (sampled lobes, at most `maxSpecular` bounces) to
// the first diffuse surface: its hit, the unit normal on the arriving side and the specular
// chain's weight. False when the ray leaves, meets an emitter (direct or caustic light,
// estimated elsewhere) or the chain ends.
bool traceToDiffuse(const Scene& scene, Ray ray, Sampler& rng, int maxSpecular, SurfaceHit& hit, Vec3& n,
                    Rgb& weight, std::uint64_t* rays = nullptr);

// Direct irradiance by light sampling (`lightSamples` shadow rays).
Rgb directIrradiance(const Scene& scene, const SensorSite& s, int lightSamples, Sampler& rng,
                     std::uint64_t* rays = nullptr);
// A cosine-distributed gather at `s`, written once for the sensors and the oracle: each of
// `rays` rays walks through mirrors and glass to a diffuse surface (traceToDiffuse), where
// `irradianceAt(site, rng)` gives the irradiance arriving there; the result is
// pi / rays * sum of weight * albedo / pi * E (cosine-distributed rays).
template <typename IrradianceAt>
Rgb cosineGather(const Scene& scene, const SensorSite& s, int rays, Sampler& rng, std::uint64_t* rayCount,
                 IrradianceAt&& irradianceAt) {
  Rgb sum(0.0f);
  if (rays <= 0) return sum;
  const Frame f(s.n);
  SurfaceHit from;
  from.p = s.p;
  from.ng = from.ns = s.n;
  for (int k = 0; k < rays; ++k) {
    Vec3 dir = normalize(f.toWorld(sampleCosineHemisphere(rng.next2D())));
    SurfaceHit hit;
    Vec3 n;
    Rgb weight;
    if (!traceToDiffuse(scene, scene.spawnRay(from, dir), rng, kGatherSpecularDepth, hit, n, weight,
                        rayCount))
      continue;
    const Material& m = scene.materials[static_cast<std::size_t>(hit.material)];
    sum += weight * m.albedo * kInvPi * irradianceAt(SensorSite{hit.p, n}, rng);
  }
  return sum * (kPi / static_cast<float>(rays));
}

// One-bounce indirect irradiance from `gatherRays` cosine-distributed rays (through mirrors
// and glass to the first diffuse surface).
Rgb oneBounceIndirect(const Scene& scene, const SensorSite& s, int gatherRays, Sampler& rng,
                      std::uint64_t* rays = nullptr);
IrradianceReading measureIrradiance(const Scene& scene, const SensorSite& s, int lightSamples, int gatherRays,
                                    Sampler& rng);

float measureProximity(const framework::SpatialIndex& agents, const Vec3& p, float radius);

// Total surface area of the scene's non-emitting shapes (for the proximity normalisation).
double surfaceArea(const Scene& scene);

}  // namespace lighting
