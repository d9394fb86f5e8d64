#pragma once
// Photon records (Jensen, "Realistic Image Synthesis Using Photon Mapping", 2001). Each map
// stores only what its lookups read, so that the memory figures mean something.

#include <cstdint>

#include "lighting/core/math.h"
#include "lighting/photon/same_surface.h"

namespace lighting {

// A photon stored on a diffuse surface: the global (indirect), caustic and direct maps.
// `position` comes first: the kd-tree reads positions in place through a stride.
struct Photon {
  Vec3 position;
  Vec3 wi;                  // unit direction towards where the photon came from
  Vec3 normal;              // surface normal on the side the photon arrived on
  Rgb power;                // flux carried (W), already divided by the number of emitted photons
  std::int32_t light = -1;  // the light that emitted it (the shadow oracle is per light)
};

// A shadow photon (Jensen and Christensen 1995): where a photon's ray, continued through
// its first hit, meets a further surface. Its presence says "this light is blocked here".
struct ShadowPhoton {
  Vec3 position;
  Vec3 normal;  // on the side facing the light
  std::int32_t light = -1;
};

// A radiance photon (Christensen 1999): the irradiance precomputed at a subset of the photon
// positions, looked up by nearest neighbour at final-gather hits.
// `reach` is the radius of its density estimate: it serves gather hits no farther than that,
// and only inside `free` (the obstacles around it, probed where its neighbourhood showed
// another surface; see same_surface.h).
struct RadiancePhoton {
  Vec3 position;
  Vec3 normal;
  Rgb irradiance;
  float reach = 0;
  FreeDisc free = FreeDisc::open();
};

}  // namespace lighting
