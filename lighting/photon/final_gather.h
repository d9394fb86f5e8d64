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

// The photon mapper's source: radiance photons, and the global photons' flux as importance.
class PhotonMapSource final : public GatherSource {
 public:
  explicit PhotonMapSource(const PhotonMaps& maps) : maps_(maps) {}
  Rgb irradiance(const Vec3& p, const Vec3& n, Sampler&, RayCounts&) const override {
    return maps_.irradiance(p, n);
  }
  bool fluxHistogram(const Vec3& p, const Frame& frame, int thetaCells, int phiCells,
                     std::vector<float>& cells) const override {
    return maps_.fluxHistogram(p, frame, thetaCells, phiCells, cells);
  }

 private:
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
