#pragma once
// Leaving a light: shared by the photon tracer and the ALA casting, so that photons and
// agents start from the same place.

#include "lighting/scene/scene.h"

namespace lighting {

// The emission ray of light `light` for the random numbers (uPosition, uDirection), moved just
// off the light's own surface when the light is also geometry (an area light), or the ray would
// hit the light it starts on and be lost. Flux is the light's total (divide by the count).
inline LightEmission leaveLight(const Scene& scene, int light, Vec2 uPosition, Vec2 uDirection) {
  const Light& l = scene.lights[static_cast<std::size_t>(light)];
  LightEmission e = l.sampleEmission(uPosition, uDirection);
  if (!l.isDelta()) e.ray.origin += e.normal * scene.offsetFor(e.ray.origin);
  return e;
}

}  // namespace lighting
