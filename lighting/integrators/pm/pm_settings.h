#pragma once
// Every parameter of the photon mapper, with its default and the reason for it. The photon
// count, seed, depth, spp and threads come from RenderOptions (`ala render --photons ...`);
// the rest default here and are set through the API (tests, benchmarks) or the scene's
// "render.pm" object (fromJson), and are listed in docs/photon-mapping.md.

#include <string>

namespace framework::json {
class Node;
}

namespace lighting {

struct PmSettings {
  // --- Stages (the skip rules of docs/photon-mapping.md switch them off automatically) ---
  bool caustics = true;         // caustic map, density estimation at camera hits
  bool indirect = true;         // global map, radiance photons, final gather, irradiance cache
  bool shadowPhotons = true;    // shadow photons and the shadow-ray oracle
  bool irradianceCache = true;  // off: a full final gather at every camera hit (slow; tests)

  // --- Photon tracing ---
  int shadowPhotonDepth = 4;  // surfaces a first-hit ray is continued through (J&C 1995)

  // --- Density estimation ---
  // Search radii are fractions of the scene's bounding-sphere radius, so they scale.
  int causticPhotons = 60;          // k for the caustic estimate at camera hits
  float causticRadius = 0.04f;      // max search radius / scene radius
  float coneFilterK = 1.1f;         // Jensen's cone filter w = 1 - d / (k r)
  int irradiancePhotons = 50;       // k for the precomputed irradiance (Christensen 1999)
  float irradianceRadius = 0.15f;   // max search radius / scene radius
  int radianceStride = 8;           // every n-th diffuse photon becomes a radiance photon
  float radianceNormalCos = 0.85f;  // a radiance photon serves normals within ~32 degrees

  // --- Shadow-photon oracle (Jensen and Christensen 1995) ---
  int shadowLookup = 24;       // nearest direct + shadow photons examined
  int shadowMinPhotons = 12;   // fewer of this light's photons nearby: trace the ray
  float shadowRadius = 0.03f;  // max search radius / scene radius

  // --- Final gather (Jensen 1996; Ward and Heckbert 1992 strata) ---
  int gatherTheta = 6;          // strata in sin^2(theta) (cosine-uniform)
  int gatherPhi = 18;           // strata in phi
  int gatherExtra = 84;         // extra rays given to strata in proportion to photon flux
  int guidePhotons = 80;        // k nearest global photons that guide the extra rays
  float guideRadius = 0.15f;    // their max search radius / scene radius
  int gatherSpecularDepth = 6;  // specular bounces a gather ray may follow to a diffuse hit

  // --- Irradiance cache (Ward et al. 1988, gradients Ward and Heckbert 1992) ---
  float cacheError = 0.3f;       // Ward's a: a record serves x when d/R + sqrt(1 - n.n_i) < a
  int cacheCoarseSpacing = 16;   // pixel spacing of the first candidate grid, halved per level
  int cacheFineSpacing = 2;      // the finest candidate grid
  float cacheMinPixels = 6.0f;   // record radius R clamped to [min, max] pixel footprints
  float cacheMaxPixels = 60.0f;  // (Tabellion and Lamourlette 2004)
  bool gradients = true;

  // --- Direct lighting ---
  int directSamples = 2;  // light samples per camera hit and per sample

  // Throws std::invalid_argument naming the first bad field.
  void validate() const;

  // The scene's "render.pm" object: every field above by its snake_case name
  // ("gather_extra": 84), each optional, read strictly (an unknown key is an InputError
  // naming its JSON path); cross-field rules are checked by validate() and reported at the
  // object's path.
  static PmSettings fromJson(const framework::json::Node& object);
};

}  // namespace lighting
