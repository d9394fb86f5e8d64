#include "lighting/integrators/vcm/bidir_vertex.h"

#include <stdexcept>

namespace lighting {

float continuationProbability(const Material& m) {
  const Rgb& reflectance = m.isDiffuse() ? m.albedo : m.specular;
  return std::clamp(maxComponent(reflectance), 0.0f, 1.0f);
}

BsdfEval evaluate(const VertexBsdf& v, const Vec3& wi) {
  BsdfEval e;
  e.fCos = bsdfEvalCos(*v.material, v.hit, v.wo, wi);
  if (isBlack(e.fCos)) return e;
  e.cos = std::fabs(dot(v.hit.ns, wi));
  e.dirPdf = bsdfPdf(*v.material, v.hit, v.wo, wi) * v.continuation;
  e.revPdf = bsdfPdf(*v.material, v.hit, wi, v.wo) * v.continuation;
  return e;
}

MisFactors MisFactors::of(float lightPaths, float radius, bool connect, bool merge) {
  MisFactors f;
  f.lightPaths = lightPaths;
  f.radius = radius;
  const float eta = kPi * radius * radius * lightPaths;
  f.vmWeight = merge ? mis(eta) : 0.0f;
  f.vcWeight = connect && merge ? mis(1.0f / eta) : 0.0f;
  f.vmNormalization = merge ? 1.0f / eta : 0.0f;
  return f;
}

void arrive(SubPathState& state, float distance, float cosIn) {
  // Tech. rep. (31)-(36): the area density of the new vertex divides out the geometry factor.
  state.dVCM *= mis(distance * distance);
  const float invCos = 1.0f / mis(cosIn);
  state.dVCM *= invCos;
  state.dVC *= invCos;
  state.dVM *= invCos;
}

bool scatter(const VertexBsdf& v, Sampler& sampler, TransportMode mode, const MisFactors& factors,
             SubPathState& state, Vec3& wi) {
  BsdfSample bs;
  const Vec2 u = sampler.next2D();
  const float uLobe = sampler.next1D();
  if (!bsdfSample(*v.material, v.hit, v.wo, u, uLobe, mode, bs)) return false;
  if (!(sampler.next1D() < v.continuation)) return false;  // Russian roulette
  const float cosOut = std::fabs(dot(v.hit.ns, bs.wi));
  if (bs.delta) {
    // (53)-(55): the forward and reverse densities of a delta lobe are equal and cancel.
    state.dVCM = 0;
    state.dVC *= mis(cosOut);
    state.dVM *= mis(cosOut);
  } else {
    const float dirPdf = bs.pdf * v.continuation;
    const float revPdf = bsdfPdf(*v.material, v.hit, bs.wi, v.wo) * v.continuation;
    if (!(dirPdf > 0)) return false;
    const float g = mis(cosOut / dirPdf);
    state.dVC = g * (state.dVC * mis(revPdf) + state.dVCM + factors.vmWeight);
    state.dVM = g * (state.dVM * mis(revPdf) + state.dVCM * factors.vcWeight + 1.0f);
    state.dVCM = mis(1.0f / dirPdf);
  }
  state.throughput *= bs.weight / v.continuation;
  wi = bs.wi;
  return !isBlack(state.throughput);
}

float lightDirectAreaPdf(const Light& light, const Vec3& receiver, const Vec3& onLight, const Vec3& n) {
  switch (light.type()) {
    case LightType::Point:
      return 1.0f;
    case LightType::Quad:
      return 1.0f / light.area();  // sampleLi picks a point uniformly on the quad
    case LightType::Sphere: {
      // sampleLi draws a direction in the cone the sphere subtends: to area, times cos / d^2.
      const Vec3 d = onLight - receiver;
      const float dist = length(d);
      const Vec3 wi = d / dist;
      return light.pdfLi(receiver, wi, dist, n) * std::fabs(dot(n, wi)) / (dist * dist);
    }
  }
  return 0.0f;
}

float lightEmissionPdf(const Light& light, float cosAtLight) {
  switch (light.type()) {
    case LightType::Point:
      return 1.0f / (4.0f * kPi);
    case LightType::Quad:
      return cosAtLight * kInvPi / (light.area() * (light.twoSided() ? 2.0f : 1.0f));
    case LightType::Sphere:
      return cosAtLight * kInvPi / light.area();
  }
  return 0.0f;
}

ImagePlane::ImagePlane(const Camera& c, int w, int h) : camera(&c), width(w), height(h) {
  const float tanHalf = std::tan(0.5f * c.verticalFovDeg() * kPi / 180.0f);
  distance = static_cast<float>(h) / (2.0f * tanHalf);
}

Strategy Strategy::parse(const std::string& text, bool merging) {
  Strategy s;
  if (text == "mis") return s;
  if (merging && text == "merge") {
    s.kind = Kind::Merge;
    return s;
  }
  if (text.size() >= 3 && (text[0] == 's' || text[0] == 't') && text[1] == '=') {
    const std::string digits = text.substr(2);
    if (digits.size() <= 2 && digits.find_first_not_of("0123456789") == std::string::npos) {
      s.kind = text[0] == 's' ? Kind::FixedS : Kind::FixedT;
      s.k = std::stoi(digits);
      if (s.kind == Kind::FixedS || s.k >= 1) return s;
    }
  }
  throw std::invalid_argument(std::string("expected \"mis\", \"s=K\" (K in 0-99), \"t=K\" (K in 1-99)") +
                              (merging ? " or \"merge\"" : ""));
}

std::string Strategy::text() const {
  switch (kind) {
    case Kind::Mis:
      return "mis";
    case Kind::Merge:
      return "merge";
    case Kind::FixedS:
      return "s=" + std::to_string(k);
    case Kind::FixedT:
      return "t=" + std::to_string(k);
  }
  return "mis";
}

}  // namespace lighting
