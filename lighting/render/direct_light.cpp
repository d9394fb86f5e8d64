#include "lighting/render/direct_light.h"

#include "lighting/core/sampling.h"
#include "lighting/render/bsdf.h"

namespace lighting {

Rgb estimateDirect(const Scene& scene, const SurfaceHit& hit, const Material& material, const Vec3& wo,
                   Sampler& sampler, RayCounts& counts, const DirectOptions& options) {
  if (options.sampleProbability < 1.0f && sampler.next1D() >= options.sampleProbability) {
    ++counts.shadowSkipped;
    ++counts.shadowOccluded;
    return Rgb(0.0f);
  }
  float pmf = 0;
  const float uLight = sampler.next1D();
  int lightIndex = options.lightPmf ? sampleLightFrom(options.lightPmf, scene.lights.size(), uLight, pmf)
                                    : scene.sampleLight(uLight, pmf);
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

  float lightPdf = pmf * ls.pdf * options.sampleProbability;
  float weight = 1.0f;
  if (options.mis && !ls.delta)
    weight = powerHeuristic(
        lightPdf, options.scatter ? options.scatter->pdf(ls.wi) : bsdfPdf(material, hit, wo, ls.wi));
  return f * ls.radiance * (weight / lightPdf);
}

int sampleLightFrom(const float* lightPmf, std::size_t lights, float u, float& pmf) {
  pmf = 0;
  int last = -1;
  float cdf = 0;
  for (std::size_t i = 0; i < lights; ++i) {
    if (!(lightPmf[i] > 0)) continue;
    last = static_cast<int>(i);
    cdf += lightPmf[i];
    if (u < cdf) break;
  }
  if (last >= 0) pmf = lightPmf[static_cast<std::size_t>(last)];  // a rounding of the sum: the last one
  return last;
}

float emissionMisWeight(const Scene& scene, const Vec3& from, float bsdfPdf, const Ray& ray,
                        const SurfaceHit& lightHit, const float* lightPmf, float lightSampleProbability) {
  const Light& light = scene.lights[static_cast<std::size_t>(lightHit.light)];
  const float pmf =
      lightPmf ? lightPmf[static_cast<std::size_t>(lightHit.light)] : scene.lightPmf(lightHit.light);
  float lightPdf =
      lightSampleProbability * pmf * light.pdfLi(from, ray.direction, length(lightHit.p - from), lightHit.ng);
  return powerHeuristic(bsdfPdf, lightPdf);
}

}  // namespace lighting
