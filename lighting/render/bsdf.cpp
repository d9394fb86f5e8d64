#include "lighting/render/bsdf.h"

namespace lighting {

namespace {
// The shading normal turned towards wo; a diffuse surface reflects on both of its sides.
Vec3 facingNormal(const SurfaceHit& hit, const Vec3& wo) { return dot(hit.ng, wo) >= 0 ? hit.ns : -hit.ns; }
// Reflection only: wo and wi on the same side of the *geometric* surface, or light leaks
// through it when shading normals bend.
bool sameGeometricSide(const SurfaceHit& hit, const Vec3& wo, const Vec3& wi) {
  return dot(hit.ng, wo) * dot(hit.ng, wi) > 0;
}
}  // namespace

float fresnelDielectric(float cosI, float eta) {
  cosI = std::clamp(cosI, 0.0f, 1.0f);
  float sin2T = eta * eta * std::max(0.0f, 1.0f - cosI * cosI);
  if (sin2T >= 1.0f) return 1.0f;  // total internal reflection
  float cosT = std::sqrt(1.0f - sin2T);
  float rs = (eta * cosI - cosT) / (eta * cosI + cosT);
  float rp = (cosI - eta * cosT) / (cosI + eta * cosT);
  return 0.5f * (rs * rs + rp * rp);
}

Rgb bsdfEvalCos(const Material& m, const SurfaceHit& hit, const Vec3& wo, const Vec3& wi) {
  if (m.type != MaterialType::Diffuse || !sameGeometricSide(hit, wo, wi)) return Rgb(0.0f);
  float cosTheta = dot(facingNormal(hit, wo), wi);
  if (cosTheta <= 0) return Rgb(0.0f);
  return m.albedo * (kInvPi * cosTheta);
}

float bsdfPdf(const Material& m, const SurfaceHit& hit, const Vec3& wo, const Vec3& wi) {
  if (m.type != MaterialType::Diffuse || !sameGeometricSide(hit, wo, wi)) return 0.0f;
  return cosineHemispherePdf(dot(facingNormal(hit, wo), wi));
}

bool bsdfSample(const Material& m, const SurfaceHit& hit, const Vec3& wo, Vec2 u, float uLobe,
                TransportMode mode, BsdfSample& out) {
  switch (m.type) {
    case MaterialType::Diffuse: {
      Vec3 n = facingNormal(hit, wo);
      Vec3 local = sampleCosineHemisphere(u);
      if (local.z <= 0) return false;
      out.wi = normalize(Frame(n).toWorld(local));
      if (!sameGeometricSide(hit, wo, out.wi)) return false;
      out.pdf = cosineHemispherePdf(local.z);
      out.weight = m.albedo;  // (albedo / pi) * cos / (cos / pi)
      out.delta = false;
      out.transmitted = false;
      return true;
    }
    case MaterialType::Mirror: {
      Vec3 n = facingNormal(hit, wo);
      out.wi = reflect(wo, n);
      out.weight = m.specular;
      out.pdf = 0;
      out.delta = true;
      out.transmitted = false;
      return dot(out.wi, hit.ng) * dot(wo, hit.ng) > 0;
    }
    case MaterialType::Glass: {
      bool entering = dot(wo, hit.ng) > 0;
      Vec3 n = entering ? hit.ns : -hit.ns;
      float etaO = entering ? 1.0f : m.ior;  // medium on wo's side
      float etaT = entering ? m.ior : 1.0f;
      float eta = etaO / etaT;
      float cosO = dot(wo, n);
      float F = fresnelDielectric(cosO, eta);
      out.pdf = 0;
      out.delta = true;
      if (uLobe < F) {
        out.wi = reflect(wo, n);
        out.weight = m.specular;  // F / F
        out.transmitted = false;
        return true;
      }
      float sin2T = eta * eta * std::max(0.0f, 1.0f - cosO * cosO);
      float cosT = std::sqrt(std::max(0.0f, 1.0f - sin2T));
      out.wi = normalize(-wo * eta + n * (eta * cosO - cosT));
      out.weight = m.specular;  // (1 - F) / (1 - F)
      if (mode == TransportMode::Radiance) out.weight *= eta * eta;
      out.transmitted = true;
      return true;
    }
    case MaterialType::Emission:
      return false;
  }
  return false;
}

}  // namespace lighting
