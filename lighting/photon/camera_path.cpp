#include "lighting/photon/camera_path.h"

#include "lighting/photon/photon_maps.h"
#include "lighting/render/bsdf.h"

namespace lighting {

bool walkToDiffuse(const Scene& scene, Ray ray, Sampler& sampler, int maxSegments, SpecularWalk& walk) {
  walk = SpecularWalk();
  for (; walk.segments < maxSegments;) {
    ++walk.segments;
    if (!scene.intersect(ray, walk.hit)) return false;
    if (walk.segments == 1) walk.firstDistance = walk.hit.t;
    walk.distance += walk.hit.t;
    walk.wo = -ray.direction;
    if (walk.hit.light >= 0) {
      walk.metEmitter = true;
      return false;
    }
    const Material& m = scene.materials[static_cast<std::size_t>(walk.hit.material)];
    if (m.isDiffuse()) {
      walk.n = dot(walk.hit.ng, walk.wo) >= 0 ? walk.hit.ns : -walk.hit.ns;
      return true;
    }
    BsdfSample bs;
    Vec2 u = sampler.next2D();
    if (!bsdfSample(m, walk.hit, walk.wo, u, sampler.next1D(), TransportMode::Radiance, bs)) return false;
    walk.weight *= bs.weight;
    if (isBlack(walk.weight)) return false;
    ray = scene.spawnRay(walk.hit, bs.wi);
  }
  return false;
}

bool firstDiffuseHit(const Scene& scene, Ray ray, Sampler& sampler, int maxDepth, SurfaceHit& hit, Vec3& wo,
                     Rgb& throughput, float& distance, RayCounts& counts, Rgb* emitted) {
  SpecularWalk walk;
  const bool diffuse = walkToDiffuse(scene, ray, sampler, maxDepth, walk);
  counts.indirect +=
      static_cast<std::uint64_t>(std::max(0, walk.segments - 1));  // the first is the camera ray
  hit = walk.hit;
  wo = walk.wo;
  throughput = walk.weight;
  distance = walk.distance;
  if (walk.metEmitter && emitted)  // seen directly or through mirrors and glass: L S* E
    *emitted +=
        walk.weight * scene.lights[static_cast<std::size_t>(walk.hit.light)].emitted(walk.hit.ng, walk.wo);
  return diffuse;
}

Rgb directAndCaustics(const Scene& scene, const SurfaceHit& hit, const Vec3& wo, const Vec3& n,
                      Sampler& sampler, RayCounts& counts, const ShadowOracle* oracle, int directSamples,
                      const PhotonMaps* caustics) {
  const Material& m = scene.materials[static_cast<std::size_t>(hit.material)];
  // Light sampling only, no MIS: the indirect estimates never count emission.
  DirectOptions options{false, oracle};
  Rgb direct(0.0f);
  for (int i = 0; i < directSamples; ++i)
    direct += estimateDirect(scene, hit, m, wo, sampler, counts, options);
  Rgb L = direct / static_cast<float>(directSamples);
  if (caustics) L += caustics->causticRadiance(hit.p, n, m.albedo);
  return L;
}

}  // namespace lighting
