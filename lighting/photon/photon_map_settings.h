#pragma once
// The settings of the photon maps' density estimates, shared by every integrator that reads
// photon maps (the photon mapper; ALA for its caustic map). Search radii are fractions of the
// scene's bounding-sphere radius, so they scale with the scene. The photon mapper reads them
// from its "render.pm" object (PmSettings derives from this struct); see
// docs/photon-mapping.md for the reasons behind each default.

namespace lighting {

struct PhotonMapSettings {
  // --- Density estimation ---
  int causticPhotons = 60;          // k for the caustic estimate at camera hits
  float causticRadius = 0.04f;      // max search radius / scene radius
  float coneFilterK = 1.1f;         // Jensen's cone filter w = 1 - d / (k r)
  int irradiancePhotons = 50;       // k for the precomputed irradiance (Christensen 1999)
  float irradianceRadius = 0.15f;   // max search radius / scene radius
  int radianceStride = 8;           // every n-th diffuse photon becomes a radiance photon
  float radianceNormalCos = 0.85f;  // a radiance photon serves normals within ~32 degrees

  // --- Shadow-photon lookups (Jensen and Christensen 1995) ---
  float shadowRadius = 0.03f;  // max search radius / scene radius

  // --- Final-gather guide (Jensen 1995) ---
  int guidePhotons = 80;      // k nearest global photons that guide the extra gather rays
  float guideRadius = 0.15f;  // their max search radius / scene radius
};

}  // namespace lighting
