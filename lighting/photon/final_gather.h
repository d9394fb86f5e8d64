#pragma once
// Final gathering (Jensen 1996): the indirect irradiance at a diffuse point, integrated over
// the hemisphere with rays that end at the first diffuse surface they reach, where a
// GatherSource gives the irradiance arriving there (the photon mapper: its radiance photons,
// Christensen 1999; ALA: its agents' irradiance sensors), times albedo / pi.
//
// The hemisphere is cut into M x N strata, uniform in (sin^2 theta, phi), i.e. in
// cosine-weighted solid angle, as in Ward and Heckbert's "Irradiance Gradients" (1992).
// Every stratum gets one ray; `gatherExtra` more rays go to strata in proportion to the flux
// of the nearest global photons arriving through them (photon-map importance, Jensen 1995).
// Each stratum's radiance is the mean of its own rays, so the estimate stays unbiased
// whatever the allocation, and the per-stratum values feed the gradient formulas.

#include <vector>

#include "lighting/core/sampler.h"
#include "lighting/photon/gather_settings.h"
#include "lighting/photon/photon_maps.h"
#include "lighting/render/direct_light.h"
#include "lighting/render/integrator.h"

namespace lighting {

// What a gather ray reads where it ends on a diffuse surface.
class GatherSource {
 public:
  virtual ~GatherSource() = default;
  // Irradiance arriving at the diffuse point p on the side of the unit normal n (a source that
  // must compute part of it may draw from `sampler` and count its rays in `counts`).
  virtual Rgb irradiance(const Vec3& p, const Vec3& n, Sampler& sampler, RayCounts& counts) const = 0;
  // Importance of each (sin^2 theta, phi) cell around `frame` (thetaCells * phiCells
  // entries, row-major by theta); false (cells all zero) when the source has none.
  virtual bool fluxHistogram(const Vec3& p, const Frame& frame, int thetaCells, int phiCells,
                             std::vector<float>& cells) const;
};

// Where a source has no estimate of its own at a gather ray's landing point (no radiance photon
// or sensor serves it: a region few photons or agents reach, such as a room lit only through a
// doorway), the ray goes on instead of returning nothing: one light sample there (the direct
// part) plus one cosine ray onwards (the indirect part), at most kUnservedBounces times, until
// the source serves. Written once for pm and ALA (unservedIrradiance, continueCosine).
constexpr int kUnservedBounces = 4;
// Mirror and glass bounces a continuing ray (and ALA's sensor gathers) follow, as the gather's.
constexpr int kGatherSpecularDepth = 6;

// Direct irradiance at (p, n) by `lightSamples` light samples, each with a shadow ray (counted
// in `rays`) unless `oracle` answers for it.
Rgb sampleDirectIrradiance(const Scene& scene, const Vec3& p, const Vec3& n, int lightSamples,
                           Sampler& sampler, std::uint64_t* rays = nullptr,
                           const ShadowOracle* oracle = nullptr);
// One cosine ray from (p, n), through mirrors and glass, to the next diffuse surface: p and n
// move there and `f` takes the ray's weight x that surface's albedo (cosine and pi cancel).
// False when the ray leaves the scene or meets an emitter.
bool continueCosine(const Scene& scene, Vec3& p, Vec3& n, Sampler& sampler, std::uint64_t* rays, Rgb& f);
// The irradiance at (p, n): `lookup(p, n, E)` where it serves; elsewhere as said above.
template <typename Lookup>
Rgb unservedIrradiance(const Scene& scene, Vec3 p, Vec3 n, Sampler& sampler, std::uint64_t* rays,
                       Lookup&& lookup) {
  Rgb sum(0.0f), f(1.0f);
  for (int bounce = 0;; ++bounce) {
    Rgb E(0.0f);
    if (lookup(p, n, E)) return sum + f * E;
    sum += f * sampleDirectIrradiance(scene, p, n, 1, sampler, rays);
    if (bounce == kUnservedBounces || !continueCosine(scene, p, n, sampler, rays, f)) return sum;
  }
}

// The photon mapper's source: radiance photons, and the global photons' flux as importance.
class PhotonMapSource final : public GatherSource {
 public:
  PhotonMapSource(const Scene& scene, const PhotonMaps& maps) : scene_(scene), maps_(maps) {}
  Rgb irradiance(const Vec3& p, const Vec3& n, Sampler& sampler, RayCounts& counts) const override {
    return unservedIrradiance(
        scene_, p, n, sampler, &counts.indirect,
        [&](const Vec3& q, const Vec3& m, Rgb& E) { return maps_.lookupIrradiance(q, m, E); });
  }
  bool fluxHistogram(const Vec3& p, const Frame& frame, int thetaCells, int phiCells,
                     std::vector<float>& cells) const override {
    return maps_.fluxHistogram(p, frame, thetaCells, phiCells, cells);
  }

 private:
  const Scene& scene_;
  const PhotonMaps& maps_;
};

struct GatherResult {
  Rgb irradiance;
  Vec3 rotationGradient[3];            // per colour channel: dE/d(rotation), Ward and Heckbert 1992
  Vec3 translationGradient[3];         // per colour channel: dE/dx
  float harmonicDistance = kInfinity;  // Ward's R_i: harmonic mean distance of the gather hits
  // The nearest obstacle seen by the rays of the lowest stratum (within 24 degrees of the
  // tangent plane), as a distance along the plane, per azimuth sector of Frame(n) (the
  // sectors of same_surface.h's FreeDisc): how far the record may see along its surface.
  float reach[kProbeDirections];
  int rays = 0;
};

class FinalGather {
 public:
  // The source must outlive the gather.
  FinalGather(const Scene& scene, const GatherSource& source, const GatherCacheSettings& settings)
      : scene_(scene), source_(source), settings_(settings) {}

  // Indirect irradiance at `hit`, on the side of the unit normal `n`.
  GatherResult gather(const SurfaceHit& hit, const Vec3& n, Sampler& sampler, RayCounts& counts) const;

 private:
  // Radiance arriving along `ray` from the first diffuse surface (through specular ones);
  // `distance` is the first hit's distance (infinite if none).
  Rgb traceGatherRay(Ray ray, Sampler& sampler, RayCounts& counts, float& distance) const;

  const Scene& scene_;
  const GatherSource& source_;
  GatherCacheSettings settings_;
};

}  // namespace lighting
