#pragma once
// Warps from the unit square to directions and points, with their densities.

#include "lighting/core/math.h"

namespace lighting {

struct Vec2 {
  float x = 0, y = 0;
};

// Cosine-weighted hemisphere around +z (Malley's method on a concentric disk).
inline Vec3 sampleCosineHemisphere(Vec2 u) {
  float ox = 2.0f * u.x - 1.0f, oy = 2.0f * u.y - 1.0f;
  float r = 0, phi = 0;
  if (ox == 0 && oy == 0) {
    r = 0;
  } else if (std::fabs(ox) > std::fabs(oy)) {
    r = ox;
    phi = (kPi / 4) * (oy / ox);
  } else {
    r = oy;
    phi = kPi / 2 - (kPi / 4) * (ox / oy);
  }
  float x = r * std::cos(phi), y = r * std::sin(phi);
  float z = std::sqrt(std::max(0.0f, 1.0f - x * x - y * y));
  return {x, y, z};
}
inline float cosineHemispherePdf(float cosTheta) { return cosTheta > 0 ? cosTheta * kInvPi : 0.0f; }

inline Vec3 sampleUniformSphere(Vec2 u) {
  float z = 1.0f - 2.0f * u.x;
  float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  float phi = 2.0f * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}
constexpr float uniformSpherePdf() { return 1.0f / (4.0f * kPi); }

// Uniform over the cone of directions within acos(cosThetaMax) of +z.
inline Vec3 sampleUniformCone(Vec2 u, float cosThetaMax) {
  float cosTheta = 1.0f - u.x * (1.0f - cosThetaMax);
  float sinTheta = std::sqrt(std::max(0.0f, 1.0f - cosTheta * cosTheta));
  float phi = 2.0f * kPi * u.y;
  return {sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta};
}
inline float uniformConePdf(float cosThetaMax) { return 1.0f / (2.0f * kPi * (1.0f - cosThetaMax)); }

// Veach's power heuristic with beta = 2, written to survive infinite pdfs.
inline float powerHeuristic(float pdfA, float pdfB) {
  if (std::isinf(pdfA)) return 1.0f;
  float a = pdfA * pdfA, b = pdfB * pdfB;
  return a + b > 0 ? a / (a + b) : 0.0f;
}

}  // namespace lighting
