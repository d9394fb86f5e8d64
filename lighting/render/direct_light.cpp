#include "lighting/render/direct_light.h"

#include "lighting/core/sampling.h"
#include "lighting/render/bsdf.h"

namespace lighting {

Rgb estimateDirect(const Scene& scene, const SurfaceHit& hit, const Material& material, const Vec3& wo,
                   Sampler& sampler, RayCounts& counts, const DirectOptions& options) {
  float pmf = 0;
  int lightIndex = scene.sampleLight(sampler.next1D(), pmf);
  Vec2 u = sampler.next2D();
  if (lightIndex < 0 || pmf <= 0) return Rgb(0.0f);
  const Light& light = scene.lights[static_cast<std::size_t>(lightIndex)];
  LightSample ls;
  if (!light.sampleLi(hit.p, u, ls) || !(ls.pdf > 0) || isBlack(ls.radiance)) return Rgb(0.0f);
  Rgb f = bsdfEvalCos(material, hit, wo, ls.wi);
  if (isBlack(f)) return Rgb(0.0f);

  Visibility v = options.oracle ? options.oracle->visibility(hit, lightIndex) : Visibility::Unknown;
  if (v == Visibility::Unknown) {
    ++counts.shadow;
    v = scene.occluded(scene.spawnRayTo(hit, ls.point)) ? Visibility::Occluded : Visibility::Visible;
  } else {
    ++counts.shadowSkipped;
    ++(v == Visibility::Visible ? counts.shadowVisible : counts.shadowOccluded);
  }
  if (v == Visibility::Occluded) return Rgb(0.0f);

  float lightPdf = pmf * ls.pdf;
  float weight = 1.0f;
  if (options.mis && !ls.delta) weight = powerHeuristic(lightPdf, bsdfPdf(material, hit, wo, ls.wi));
  return f * ls.radiance * (weight / lightPdf);
}

float emissionMisWeight(const Scene& scene, const Vec3& from, float bsdfPdf, const Ray& ray,
                        const SurfaceHit& lightHit) {
  const Light& light = scene.lights[static_cast<std::size_t>(lightHit.light)];
  float lightPdf = scene.lightPmf(lightHit.light) *
                   light.pdfLi(from, ray.direction, length(lightHit.p - from), lightHit.ng);
  return powerHeuristic(bsdfPdf, lightPdf);
}

}  // namespace lighting
