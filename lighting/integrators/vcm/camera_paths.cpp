#include "lighting/integrators/vcm/camera_paths.h"

#include <algorithm>

namespace lighting {

Rgb CameraPaths::Li(const Scene& scene, const Ray& cameraRay, Sampler& sampler, RayCounts& counts) const {
  SubPathState state;
  // Tech. rep. (31): the camera's density of this ray, in the image plane's measure.
  const float cosAtCamera = dot(it_.plane->camera->forward(), cameraRay.direction);
  state.dVCM = mis(it_.factors.lightPaths / it_.plane->solidAnglePdf(cosAtCamera));
  // The light sub-path this one connects to: one of the iteration's, drawn by its own number.
  const std::uint32_t paths = it_.lightPaths->pathCount();
  const std::uint32_t path = std::min(paths - 1, static_cast<std::uint32_t>(sampler.next1D() * paths));
  const bool mergeOnly = it_.strategy.kind == Strategy::Kind::Merge;

  Rgb L(0.0f);
  Ray ray = cameraRay;
  Vec3 previous = ray.origin;
  for (;; ++state.length) {
    SurfaceHit hit;
    if (!scene.intersect(ray, hit)) break;  // no environment light
    const Vec3 wo = -ray.direction;
    if (hit.light >= 0) {  // emitters do not reflect
      arrive(state, length(hit.p - previous), std::fabs(dot(hit.ns, wo)));
      L += state.throughput * emission(scene, hit, previous, state);
      break;
    }
    if (hit.material < 0) break;
    const Material& m = scene.materials[static_cast<std::size_t>(hit.material)];
    const VertexBsdf v{&m, hit, wo, continuationProbability(m)};
    const float cosIn = v.cosWo();
    if (!(cosIn > 0) || m.type == MaterialType::Emission) break;
    arrive(state, length(hit.p - previous), cosIn);
    if (state.length >= it_.maxDepth) break;  // no segment left for a connection
    if (!v.delta()) {
      L += state.throughput * (direct(scene, v, state, sampler, counts) +
                               connect(scene, v, state, path, counts) + merge(v, state));
      if (mergeOnly) break;  // the family merges at the first camera vertex alone
    }
    Vec3 wi;
    if (!scatter(v, sampler, TransportMode::Radiance, it_.factors, state, wi)) break;
    ray = scene.spawnRay(hit, wi);
    ++counts.indirect;
    previous = hit.p;
  }
  return L;
}

Rgb CameraPaths::emission(const Scene& scene, const SurfaceHit& hit, const Vec3& previous,
                          const SubPathState& state) const {
  const Light& light = scene.lights[static_cast<std::size_t>(hit.light)];
  const Vec3 wo = normalize(previous - hit.p);
  const Rgb Le = light.emitted(hit.ng, wo);
  if (isBlack(Le)) return Rgb(0.0f);
  if (!it_.strategy.weighted()) return it_.strategy.selects(0, state.length + 1) ? Le : Rgb(0.0f);
  if (state.length == 1) return Le;  // seen directly: no other technique samples it
  // Tech. rep. (43): the light side's weight is 0, the camera side's two terms.
  const float pick = scene.lightPmf(hit.light);
  const float cosAtLight = std::fabs(dot(hit.ng, wo));
  const float directPdfA = pick * lightDirectAreaPdf(light, previous, hit.p, hit.ng);
  const float emissionPdf = pick * lightEmissionPdf(light, cosAtLight);
  const float wCamera = mis(directPdfA) * state.dVCM + mis(emissionPdf) * state.dVC;
  return Le / (1.0f + wCamera);
}

Rgb CameraPaths::direct(const Scene& scene, const VertexBsdf& v, const SubPathState& state, Sampler& sampler,
                        RayCounts& counts) const {
  float pick = 0;
  const int index = scene.sampleLight(sampler.next1D(), pick);
  const Vec2 u = sampler.next2D();
  if (!it_.strategy.weighted() && !it_.strategy.selects(1, state.length + 1)) return Rgb(0.0f);
  if (index < 0 || !(pick > 0)) return Rgb(0.0f);
  const Light& light = scene.lights[static_cast<std::size_t>(index)];
  LightSample ls;
  if (!light.sampleLi(v.hit.p, u, ls) || !(ls.pdf > 0) || isBlack(ls.radiance)) return Rgb(0.0f);
  const BsdfEval e = evaluate(v, ls.wi);
  if (e.black()) return Rgb(0.0f);
  // A point light: its 1 / d^2 taken as the density of the direction (SmallVCM's convention),
  // so that the ratios below read the same for every light.
  const float dist2 = ls.distance * ls.distance;
  const float directPdfW = ls.delta ? dist2 : ls.pdf;
  const Rgb Le = ls.delta ? ls.radiance * dist2 : ls.radiance;
  const float cosAtLight = ls.delta ? 1.0f : std::fabs(dot(ls.normal, ls.wi));
  if (!(cosAtLight > 0)) return Rgb(0.0f);
  float weight = 1.0f;
  if (it_.strategy.weighted()) {
    // Tech. rep. (44), (45): a BSDF ray's density of the light point against the light
    // sample's, and the emission's density of this vertex against the light sample's.
    const float wLight = ls.delta ? 0.0f : mis(e.dirPdf / (pick * directPdfW));
    const float wCamera = mis(lightEmissionPdf(light, cosAtLight) * e.cos / (directPdfW * cosAtLight)) *
                          (it_.factors.vmWeight + state.dVCM + state.dVC * mis(e.revPdf));
    weight = 1.0f / (wLight + 1.0f + wCamera);
  }
  const Rgb value = e.fCos * Le * (weight / (pick * directPdfW));
  if (isBlack(value)) return value;
  ++counts.shadow;
  return scene.occluded(scene.spawnRayTo(v.hit, ls.point)) ? Rgb(0.0f) : value;
}

Rgb CameraPaths::connect(const Scene& scene, const VertexBsdf& v, const SubPathState& state,
                         std::uint32_t path, RayCounts& counts) const {
  Rgb sum(0.0f);
  if (it_.strategy.kind == Strategy::Kind::Merge) return sum;
  const LightPaths& lights = *it_.lightPaths;
  for (std::uint32_t i = lights.pathStart(path); i < lights.pathStart(path + 1); ++i) {
    const LightVertex& lv = lights.vertices()[i];
    if (lv.length + 1 + state.length > it_.maxDepth) break;  // a path's vertices grow in length
    if (!it_.strategy.weighted() && !it_.strategy.selects(lv.length + 1, state.length + 1)) continue;
    Vec3 dir = lv.bsdf.hit.p - v.hit.p;
    const float dist2 = lengthSquared(dir);
    if (!(dist2 > 0)) continue;
    dir = dir / std::sqrt(dist2);
    const BsdfEval ec = evaluate(v, dir), el = evaluate(lv.bsdf, -dir);
    if (ec.black() || el.black()) continue;
    float weight = 1.0f;
    if (it_.strategy.weighted()) {
      // Tech. rep. (40), (41): each side's density of the other's end vertex, in area measure.
      const float cameraPdfA = ec.dirPdf * el.cos / dist2, lightPdfA = el.dirPdf * ec.cos / dist2;
      const float wLight = mis(cameraPdfA) * (it_.factors.vmWeight + lv.dVCM + lv.dVC * mis(el.revPdf));
      const float wCamera = mis(lightPdfA) * (it_.factors.vmWeight + state.dVCM + state.dVC * mis(ec.revPdf));
      weight = 1.0f / (wLight + 1.0f + wCamera);
    }
    const Rgb value = lv.throughput * ec.fCos * el.fCos * (weight / dist2);
    if (isBlack(value)) continue;
    ++counts.shadow;
    if (!scene.occluded(scene.spawnRayTo(v.hit, lv.bsdf.hit.p))) sum += value;
  }
  return sum;
}

Rgb CameraPaths::merge(const VertexBsdf& v, const SubPathState& state) const {
  Rgb sum(0.0f);
  const bool mergeOnly = it_.strategy.kind == Strategy::Kind::Merge;
  if (!it_.grid || (!it_.strategy.weighted() && !(mergeOnly && state.length == 1))) return sum;
  it_.grid->forEachNear(v.hit.p, [&](const LightVertex& lv) {
    if (lv.length + state.length > it_.maxDepth) return;
    // The light arrived at lv from lv.bsdf.wo: evaluated here as if it had arrived here.
    const BsdfEval e = evaluate(v, lv.bsdf.wo);
    if (e.black()) return;
    float weight = 1.0f;
    if (!mergeOnly) {  // tech. rep. (38), (39)
      const float wLight = lv.dVCM * it_.factors.vcWeight + lv.dVM * mis(e.dirPdf);
      const float wCamera = state.dVCM * it_.factors.vcWeight + state.dVM * mis(e.revPdf);
      weight = 1.0f / (wLight + 1.0f + wCamera);
    }
    sum += lv.throughput * e.fCos * (weight / e.cos);  // f, without the cosine: a density estimate
  });
  return sum * it_.factors.vmNormalization;
}

}  // namespace lighting
