#include "lighting/integrators/path/path_tracer.h"

#include "lighting/render/bsdf.h"
#include "lighting/render/direct_light.h"

namespace lighting {

namespace {
constexpr int kRouletteStartDepth = 3;
}

Rgb PathTracer::Li(const Scene& scene, const Ray& cameraRay, Sampler& sampler, RayCounts& counts) const {
  Rgb L(0.0f), beta(1.0f);
  Ray ray = cameraRay;
  bool specularBounce = true;  // the camera "bounce" sees emitters unweighted
  float prevPdf = 0;
  Vec3 prevP;
  // depth = index of the surface vertex; a path ending at vertex k has k + 1 segments.
  for (int depth = 0;; ++depth) {
    SurfaceHit hit;
    if (!scene.intersect(ray, hit)) break;  // no environment light
    Vec3 wo = -ray.direction;
    const Material& m = scene.materials[static_cast<std::size_t>(hit.material)];

    if (hit.light >= 0) {
      Rgb Le = scene.lights[static_cast<std::size_t>(hit.light)].emitted(hit.ng, wo);
      if (!isBlack(Le)) {
        float w = specularBounce ? 1.0f : emissionMisWeight(scene, prevP, prevPdf, ray, hit);
        L += beta * Le * w;
      }
      break;  // emitters do not reflect
    }
    if (depth + 2 > maxDepth_) break;  // no segment left for light to arrive through

    if (m.isDiffuse()) L += beta * estimateDirect(scene, hit, m, wo, sampler, counts);

    BsdfSample bs;
    Vec2 u = sampler.next2D();
    float uLobe = sampler.next1D();
    if (!bsdfSample(m, hit, wo, u, uLobe, TransportMode::Radiance, bs)) break;
    beta *= bs.weight;
    specularBounce = bs.delta;
    prevPdf = bs.pdf;
    prevP = hit.p;

    if (depth >= kRouletteStartDepth) {
      float q = std::max(0.05f, 1.0f - maxComponent(beta));
      if (sampler.next1D() < q) break;
      beta /= 1.0f - q;
    }
    if (isBlack(beta)) break;
    ray = scene.spawnRay(hit, bs.wi);
    ++counts.indirect;
  }
  return L;
}

}  // namespace lighting
