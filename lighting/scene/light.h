#pragma once
// Light sources: spherical and quad area lights (which are also visible geometry) and point
// lights. Each can be sampled from a receiving point (next-event estimation, with the
// solid-angle density needed for multiple importance sampling) and can emit photons or agents.

#include <string>

#include "lighting/core/math.h"
#include "lighting/core/sampling.h"

namespace lighting {

enum class LightType { Sphere, Quad, Point };

struct LightSample {
  Vec3 wi;             // unit direction from the receiver towards the light
  float distance = 0;  // receiver to the sampled point
  Rgb radiance;        // arriving radiance (area lights) or intensity / d^2 (point light)
  float pdf = 0;       // solid-angle density of wi; 1 for a point light (delta)
  Vec3 point, normal;  // sampled point on the light and its outward normal
  bool delta = false;
};

// A ray leaving a light, carrying `flux` (W). Divide by the number of emitted rays.
struct LightEmission {
  Ray ray;
  Vec3 normal;  // surface normal at the origin (the direction itself for a point light)
  Rgb flux;
};

class Light {
 public:
  static Light sphere(std::string name, const Vec3& center, float radius, const Rgb& radiance);
  static Light quad(std::string name, const Vec3& corner, const Vec3& edgeU, const Vec3& edgeV,
                    const Rgb& radiance, bool twoSided);
  static Light point(std::string name, const Vec3& position, const Rgb& intensity);

  LightType type() const { return type_; }
  const std::string& name() const { return name_; }
  bool isDelta() const { return type_ == LightType::Point; }

  // Samples a direction from `receiver` towards the light; false if it sees none of it.
  bool sampleLi(const Vec3& receiver, Vec2 u, LightSample& out) const;
  // Solid-angle density with which sampleLi would pick the point `onLight` (normal `n`)
  // seen from `receiver` along unit `wi` at distance `dist`.
  float pdfLi(const Vec3& receiver, const Vec3& wi, float dist, const Vec3& n) const;
  // Radiance leaving the light's surface with outward normal n towards direction wo.
  Rgb emitted(const Vec3& n, const Vec3& wo) const;
  // Total emitted flux (W per channel).
  Rgb flux() const;
  // A ray leaving the light, distributed as the emitted flux; its `flux` is the light's total.
  LightEmission sampleEmission(Vec2 uPosition, Vec2 uDirection) const;

  // Geometry, for building the visible shape and for tests.
  const Vec3& center() const { return center_; }  // sphere centre or point position
  float radius() const { return radius_; }
  const Vec3& corner() const { return corner_; }
  const Vec3& edgeU() const { return edgeU_; }
  const Vec3& edgeV() const { return edgeV_; }
  const Vec3& normal() const { return normal_; }
  const Rgb& radiance() const { return radiance_; }  // intensity for a point light
  bool twoSided() const { return twoSided_; }
  float area() const { return area_; }

 private:
  LightType type_ = LightType::Point;
  std::string name_;
  Vec3 center_, corner_, edgeU_, edgeV_, normal_;
  float radius_ = 0, area_ = 0;
  Rgb radiance_;
  bool twoSided_ = false;
};

}  // namespace lighting
