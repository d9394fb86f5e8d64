#pragma once
// Final gathering (Jensen 1996): the indirect irradiance at a diffuse point, integrated over
// the hemisphere with rays that end at the first diffuse surface they reach, where the
// precomputed irradiance (radiance photons) gives the outgoing radiance.
//
// The hemisphere is cut into M x N strata, uniform in (sin^2 theta, phi), i.e. in
// cosine-weighted solid angle, as in Ward and Heckbert's "Irradiance Gradients" (1992).
// Every stratum gets one ray; `gatherExtra` more rays go to strata in proportion to the flux
// of the nearest global photons arriving through them (photon-map importance, Jensen 1995).
// Each stratum's radiance is the mean of its own rays, so the estimate stays unbiased
// whatever the allocation, and the per-stratum values feed the gradient formulas.

#include "lighting/core/sampler.h"
#include "lighting/integrators/pm/pm_settings.h"
#include "lighting/photon/photon_maps.h"
#include "lighting/render/integrator.h"

namespace lighting {

struct GatherResult {
  Rgb irradiance;
  Vec3 rotationGradient[3];            // per colour channel: dE/d(rotation), Ward and Heckbert 1992
  Vec3 translationGradient[3];         // per colour channel: dE/dx
  float harmonicDistance = kInfinity;  // Ward's R_i: harmonic mean distance of the gather hits
  int rays = 0;
};

class FinalGather {
 public:
  FinalGather(const Scene& scene, const PhotonMaps& maps, const PmSettings& settings)
      : scene_(scene), maps_(maps), settings_(settings) {}

  // Indirect irradiance at `hit`, on the side of the unit normal `n`.
  GatherResult gather(const SurfaceHit& hit, const Vec3& n, Sampler& sampler, RayCounts& counts) const;

 private:
  // Radiance arriving along `ray` from the first diffuse surface (through specular ones);
  // `distance` is the first hit's distance (infinite if none).
  Rgb traceGatherRay(Ray ray, Sampler& sampler, RayCounts& counts, float& distance) const;

  const Scene& scene_;
  const PhotonMaps& maps_;
  PmSettings settings_;
};

}  // namespace lighting
