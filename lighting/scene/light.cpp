#include "lighting/scene/light.h"

namespace lighting {

Light Light::sphere(std::string name, const Vec3& center, float radius, const Rgb& radiance) {
  Light l;
  l.type_ = LightType::Sphere;
  l.name_ = std::move(name);
  l.center_ = center;
  l.radius_ = radius;
  l.radiance_ = radiance;
  l.area_ = 4.0f * kPi * radius * radius;
  return l;
}

Light Light::quad(std::string name, const Vec3& corner, const Vec3& edgeU, const Vec3& edgeV,
                  const Rgb& radiance, bool twoSided) {
  Light l;
  l.type_ = LightType::Quad;
  l.name_ = std::move(name);
  l.corner_ = corner;
  l.edgeU_ = edgeU;
  l.edgeV_ = edgeV;
  Vec3 c = cross(edgeU, edgeV);
  l.area_ = length(c);
  l.normal_ = c / l.area_;
  l.radiance_ = radiance;
  l.twoSided_ = twoSided;
  l.center_ = corner + (edgeU + edgeV) * 0.5f;
  return l;
}

Light Light::point(std::string name, const Vec3& position, const Rgb& intensity) {
  Light l;
  l.type_ = LightType::Point;
  l.name_ = std::move(name);
  l.center_ = position;
  l.radiance_ = intensity;
  return l;
}

namespace {
// 1 - cos(thetaMax) of the cone a sphere of radius r subtends at distance d, computed as
// sin^2 / (1 + cos) so that it stays accurate for small, distant lights.
float sphereConeOneMinusCos(float d, float r) {
  float sin2 = (r * r) / (d * d);
  float cosMax = std::sqrt(std::max(0.0f, 1.0f - sin2));
  return sin2 / (1.0f + cosMax);
}
}  // namespace

bool Light::sampleLi(const Vec3& receiver, Vec2 u, LightSample& out) const {
  switch (type_) {
    case LightType::Point: {
      Vec3 d = center_ - receiver;
      float dist2 = lengthSquared(d);
      if (!(dist2 > 0)) return false;
      out.distance = std::sqrt(dist2);
      out.wi = d / out.distance;
      out.radiance = radiance_ / dist2;
      out.pdf = 1.0f;
      out.point = center_;
      out.normal = -out.wi;
      out.delta = true;
      return true;
    }
    case LightType::Sphere: {
      Vec3 toCenter = center_ - receiver;
      float d = length(toCenter);
      if (!(d > radius_ * 1.0001f)) return false;  // receiver inside or on the light
      float oneMinusCos = sphereConeOneMinusCos(d, radius_);
      Vec3 axis = toCenter / d;
      // Uniform in the cone, written with 1 - cos(theta) so that it keeps its precision
      // for a small or distant light (where cos(theta) rounds to 1).
      float oneMinusCosTheta = u.x * oneMinusCos;
      float cosTheta = 1.0f - oneMinusCosTheta;
      float sin2Theta = std::max(0.0f, oneMinusCosTheta * (2.0f - oneMinusCosTheta));
      float sinTheta = std::sqrt(sin2Theta), phi = 2.0f * kPi * u.y;
      Vec3 local(sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta);
      Vec3 wi = normalize(Frame(axis).toWorld(local));
      float disc = std::max(0.0f, radius_ * radius_ - d * d * sin2Theta);
      float dist = d * cosTheta - std::sqrt(disc);
      out.wi = wi;
      out.distance = dist;
      out.point = receiver + wi * dist;
      out.normal = normalize(out.point - center_);
      out.radiance = radiance_;
      out.pdf = 1.0f / (2.0f * kPi * oneMinusCos);
      out.delta = false;
      return true;
    }
    case LightType::Quad: {
      Vec3 p = corner_ + edgeU_ * u.x + edgeV_ * u.y;
      Vec3 d = p - receiver;
      float dist2 = lengthSquared(d);
      if (!(dist2 > 0)) return false;
      float dist = std::sqrt(dist2);
      Vec3 wi = d / dist;
      float cosLight = -dot(wi, normal_);
      if (twoSided_) cosLight = std::fabs(cosLight);
      if (!(cosLight > 1e-7f)) return false;
      out.wi = wi;
      out.distance = dist;
      out.point = p;
      out.normal = (dot(wi, normal_) < 0) ? normal_ : -normal_;
      out.radiance = radiance_;
      out.pdf = dist2 / (cosLight * area_);
      out.delta = false;
      return true;
    }
  }
  return false;
}

float Light::pdfLi(const Vec3& receiver, const Vec3& wi, float dist, const Vec3& n) const {
  switch (type_) {
    case LightType::Point:
      return 0.0f;  // cannot be hit by a ray
    case LightType::Sphere: {
      float d = length(center_ - receiver);
      if (!(d > radius_ * 1.0001f)) return 0.0f;
      return 1.0f / (2.0f * kPi * sphereConeOneMinusCos(d, radius_));
    }
    case LightType::Quad: {
      float cosLight = std::fabs(dot(wi, n));
      if (!(cosLight > 1e-7f)) return 0.0f;
      return dist * dist / (cosLight * area_);
    }
  }
  return 0.0f;
}

Rgb Light::emitted(const Vec3& n, const Vec3& wo) const {
  if (type_ == LightType::Point) return Rgb(0.0f);
  if (type_ == LightType::Quad && !twoSided_ && dot(n, wo) <= 0) return Rgb(0.0f);
  if (type_ == LightType::Sphere && dot(n, wo) <= 0) return Rgb(0.0f);
  return radiance_;
}

Rgb Light::flux() const {
  switch (type_) {
    case LightType::Point:
      return radiance_ * (4.0f * kPi);
    case LightType::Sphere:
      return radiance_ * (kPi * area_);
    case LightType::Quad:
      return radiance_ * (kPi * area_ * (twoSided_ ? 2.0f : 1.0f));
  }
  return Rgb(0.0f);
}

LightEmission Light::sampleEmission(Vec2 uPosition, Vec2 uDirection) const {
  LightEmission e;
  e.flux = flux();
  switch (type_) {
    case LightType::Point: {
      Vec3 w = sampleUniformSphere(uDirection);
      e.ray.origin = center_;
      e.ray.direction = w;
      e.normal = w;
      break;
    }
    case LightType::Sphere: {
      Vec3 n = sampleUniformSphere(uPosition);
      e.ray.origin = center_ + n * radius_;
      e.ray.direction = normalize(Frame(n).toWorld(sampleCosineHemisphere(uDirection)));
      e.normal = n;
      break;
    }
    case LightType::Quad: {
      Vec3 n = normal_;
      Vec2 ud = uDirection;
      if (twoSided_) {  // pick a side with the first coordinate, then reuse it
        if (ud.x < 0.5f) {
          ud.x *= 2.0f;
        } else {
          ud.x = 2.0f * ud.x - 1.0f;
          n = -n;
        }
      }
      e.ray.origin = corner_ + edgeU_ * uPosition.x + edgeV_ * uPosition.y;
      e.ray.direction = normalize(Frame(n).toWorld(sampleCosineHemisphere(ud)));
      e.normal = n;
      break;
    }
  }
  return e;
}

}  // namespace lighting
