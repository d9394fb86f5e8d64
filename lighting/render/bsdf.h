#pragma once
// Scattering at a surface, shared by every integrator: Lambertian diffuse, perfect mirror and
// smooth dielectric (Fresnel-weighted choice between reflection and refraction).

#include "lighting/core/math.h"
#include "lighting/core/sampling.h"
#include "lighting/scene/material.h"
#include "lighting/scene/scene.h"

namespace lighting {

// Radiance: a camera path (refraction scales radiance by (eta_o / eta_i)^2).
// Importance: a light path (photons, agents), where flux is carried unscaled.
enum class TransportMode { Radiance, Importance };

struct BsdfSample {
  Vec3 wi;        // sampled incident direction (unit)
  Rgb weight;     // f * |cos| / pdf
  float pdf = 0;  // solid-angle density; 0 for delta lobes
  bool delta = false;
  bool transmitted = false;
};

// f(wo, wi) * |cos(n_s, wi)| for the non-delta part (black for mirror and glass).
Rgb bsdfEvalCos(const Material& m, const SurfaceHit& hit, const Vec3& wo, const Vec3& wi);
// Solid-angle density with which bsdfSample picks wi (0 for delta lobes).
float bsdfPdf(const Material& m, const SurfaceHit& hit, const Vec3& wo, const Vec3& wi);
// Samples wi given wo (both pointing away from the surface). False when the path ends.
bool bsdfSample(const Material& m, const SurfaceHit& hit, const Vec3& wo, Vec2 u, float uLobe,
                TransportMode mode, BsdfSample& out);

// Unpolarised Fresnel reflectance of a smooth dielectric; cosI > 0 on the incident side,
// eta = eta_incident / eta_transmitted.
float fresnelDielectric(float cosI, float eta);

inline Vec3 reflect(const Vec3& wo, const Vec3& n) { return n * (2.0f * dot(wo, n)) - wo; }

}  // namespace lighting
