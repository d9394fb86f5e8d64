#pragma once
// Every parameter of the photon mapper, with its default and the reason for it, the photon
// count included (`ala render --photons`); seed, depth, spp and threads come from RenderOptions.
// Fields default here and are set through the API (tests, benchmarks) or the scene's
// "render.pm" object (fromJson), and are listed in docs/photon-mapping.md.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

#include "lighting/photon/photon_map_settings.h"

namespace framework::json {
class Node;
}

namespace lighting {

// The density-estimation settings (PhotonMapSettings, shared with ALA's caustic map) are the
// base; the rest belongs to the photon mapper alone.
struct PmSettings : PhotonMapSettings {
  // --- Stages (the skip rules of docs/photon-mapping.md switch them off automatically) ---
  bool caustics = true;         // caustic map, density estimation at camera hits
  bool indirect = true;         // global map, radiance photons, final gather, irradiance cache
  bool shadowPhotons = true;    // shadow photons and the shadow-ray oracle
  bool irradianceCache = true;  // off: a full final gather at every camera hit (slow; tests)

  // --- Photon tracing ---
  std::int64_t photons = 200000;  // photons emitted in all (`--photons`, the scene's render.photons)
  int shadowPhotonDepth = 4;      // surfaces a first-hit ray is continued through (J&C 1995)

  // --- Shadow-photon oracle (Jensen and Christensen 1995; its radius is in the base) ---
  int shadowLookup = 24;      // nearest direct + shadow photons examined
  int shadowMinPhotons = 12;  // fewer of this light's photons nearby: trace the ray

  // --- Final gather (Jensen 1996; Ward and Heckbert 1992 strata) ---
  int gatherTheta = 6;          // strata in sin^2(theta) (cosine-uniform)
  int gatherPhi = 18;           // strata in phi
  int gatherExtra = 84;         // extra rays given to strata in proportion to photon flux
  int gatherSpecularDepth = 6;  // specular bounces a gather ray may follow to a diffuse hit

  // --- Irradiance cache (Ward et al. 1988, gradients Ward and Heckbert 1992) ---
  float cacheError = 0.3f;       // Ward's a: a record serves x when d/R + sqrt(1 - n.n_i) < a
  int cacheCoarseSpacing = 16;   // pixel spacing of the first candidate grid, halved per level
  int cacheFineSpacing = 2;      // the finest candidate grid
  float cacheMinPixels = 6.0f;   // record radius R clamped to [min, max] pixel footprints
  float cacheMaxPixels = 60.0f;  // (Tabellion and Lamourlette 2004)
  bool gradients = true;
  // Gradients bounded after the radius clamp (Krivanek et al. 2006's limit applied to the
  // gradient: the extrapolation stays within E (1 +- 2a)); off only to measure what it buys.
  bool boundGradients = true;

  // --- Direct lighting ---
  int directSamples = 2;  // light samples per camera hit and per sample

  // Throws std::invalid_argument naming the first bad field.
  void validate() const;

  // The scene's "render.pm" object: every field above by its snake_case name
  // ("gather_extra": 84), each optional, read strictly (an unknown key is an InputError
  // naming its JSON path); cross-field rules are checked by validate() and reported at the
  // object's path.
  static PmSettings fromJson(const framework::json::Node& object);
  // Every field by its snake_case name: what the stats record as "settings".
  nlohmann::json toJson() const;
};

}  // namespace lighting
