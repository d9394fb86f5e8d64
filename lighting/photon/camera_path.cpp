#include "lighting/photon/camera_path.h"

#include "lighting/photon/photon_maps.h"
#include "lighting/render/bsdf.h"

namespace lighting {

bool firstDiffuseHit(const Scene& scene, Ray ray, Sampler& sampler, int maxDepth, SurfaceHit& hit, Vec3& wo,
                     Rgb& throughput, float& distance, RayCounts& counts, Rgb* emitted) {
  throughput = Rgb(1.0f);
  distance = 0;
  for (int depth = 0; depth + 1 <= maxDepth; ++depth) {
    if (depth > 0) ++counts.indirect;
    if (!scene.intersect(ray, hit)) return false;
    distance += hit.t;
    wo = -ray.direction;
    if (hit.light >= 0) {  // seen directly or through mirrors and glass: L S* E
      if (emitted)
        *emitted += throughput * scene.lights[static_cast<std::size_t>(hit.light)].emitted(hit.ng, wo);
      return false;
    }
    const Material& m = scene.materials[static_cast<std::size_t>(hit.material)];
    if (m.isDiffuse()) return true;
    BsdfSample bs;
    Vec2 u = sampler.next2D();
    if (!bsdfSample(m, hit, wo, u, sampler.next1D(), TransportMode::Radiance, bs)) return false;
    throughput *= bs.weight;
    if (isBlack(throughput)) return false;
    ray = scene.spawnRay(hit, bs.wi);
  }
  return false;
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
