#include "lighting/integrators/pm/shadow_photon_oracle.h"

#include <algorithm>

namespace lighting {

namespace {
// Photons on surfaces turned away from the query (a corner, the far side of a thin wall)
// say nothing about its visibility.
constexpr float kSameSurfaceCos = 0.7f;
thread_local std::vector<Neighbour> tlsLit, tlsShadowed;
}  // namespace

Visibility ShadowPhotonOracle::visibility(const SurfaceHit& hit, int light) const {
  const float r2 = maps_.shadowRadius() * maps_.shadowRadius();
  // The side of the surface that faces the light: direct photons arrived on it and shadow
  // photons were stored facing it. (estimateDirect asks only when the light sample lies on
  // the side being shaded.)
  const Vec3& towards = scene_.lights[static_cast<std::size_t>(light)].center();
  const Vec3 side = dot(hit.ng, towards - hit.p) >= 0 ? hit.ng : -hit.ng;
  std::vector<Neighbour>& lit = tlsLit;
  std::vector<Neighbour>& shadowed = tlsShadowed;
  maps_.direct().knn(hit.p, settings_.shadowLookup, r2, lit);
  maps_.shadow().knn(hit.p, settings_.shadowLookup, r2, shadowed);
  // Merge the two nearest-first lists and examine the k nearest of both kinds together.
  std::size_t a = 0, b = 0;
  int litCount = 0, shadowCount = 0, examined = 0;
  while (examined < settings_.shadowLookup && (a < lit.size() || b < shadowed.size())) {
    bool takeLit = b >= shadowed.size() || (a < lit.size() && lit[a].distance2 <= shadowed[b].distance2);
    ++examined;
    if (takeLit) {
      const Photon& p = maps_.direct().records()[lit[a++].index];
      if (p.light == light && dot(p.normal, side) > kSameSurfaceCos) ++litCount;
    } else {
      const ShadowPhoton& p = maps_.shadow().records()[shadowed[b++].index];
      if (p.light == light && dot(p.normal, side) > kSameSurfaceCos) ++shadowCount;
    }
  }
  if (litCount + shadowCount < settings_.shadowMinPhotons) return Visibility::Unknown;
  if (shadowCount == 0) return Visibility::Visible;
  if (litCount == 0) return Visibility::Occluded;
  return Visibility::Unknown;
}

}  // namespace lighting
