#pragma once
// Every parameter of the photon mapper, with its default and the reason for it, the photon
// count included (`ala render --photons`); seed, depth, spp and threads come from RenderOptions.
// Fields default here and are set through the API (tests, benchmarks) or the scene's
// "render.pm" object (fromJson), and are listed in docs/photon-mapping.md.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

#include "lighting/photon/gather_settings.h"
#include "lighting/photon/photon_map_settings.h"

namespace framework::json {
class Node;
}

namespace lighting {

// The density-estimation settings (PhotonMapSettings, shared with ALA's caustic map) and the
// final gather's and irradiance cache's (GatherCacheSettings, shared with ALA's gather) are the
// bases; the rest belongs to the photon mapper alone.
struct PmSettings : PhotonMapSettings, GatherCacheSettings {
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
