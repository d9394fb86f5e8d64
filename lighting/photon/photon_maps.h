#pragma once
// The photon maps, each in its own kd-tree, and the density estimates read from them:
// caustic radiance (cone filter), precomputed irradiance (radiance photons, Christensen 1999)
// and the photon-flux histogram that guides the final gather (Jensen 1995).

#include <cstdint>
#include <vector>

#include "lighting/photon/photon_map_settings.h"
#include "lighting/photon/photon_tracer.h"
#include "lighting/photon/point_kd_tree.h"

namespace lighting {

// Flux arriving at p from each cell of the (sin^2 theta, phi) grid around `frame`, from the `nearest`
// records of `guide` within `radius` that lie on p's surface and arrived from its side
// (thetaCells * phiCells entries, row-major by theta; Jensen 1995). Returns how many records
// counted (0: none is near). The photon mapper's guide is its global photons; ALA's, its
// reflected agents (oracle.h).
int guideHistogram(const PointKdTree<Photon>& guide, int nearest, float radius, const Vec3& p,
                   const Frame& frame, int thetaCells, int phiCells, std::vector<float>& cells);

class PhotonMaps {
 public:
  // Builds the trees from the traced photons, then the radiance photons (parallel, in the
  // caller's arena; each radiance photon depends only on the maps, so any thread count
  // gives the same values). `sceneRadius` scales the search radii of `settings`.
  // The scene (kept by pointer: it must outlive the maps) probes the free discs of
  // same_surface.h near edges, so that no estimate reads photons across a wall.
  void build(TracedPhotons traced, const PhotonMapSettings& settings, const Scene& scene,
             bool radiancePhotons);

  // Outgoing radiance of caustic photons at a diffuse point (albedo / pi times the
  // cone-filtered irradiance of the k nearest caustic photons on this side).
  Rgb causticRadiance(const Vec3& p, const Vec3& n, const Rgb& albedo) const;
  // The cone-filtered irradiance itself (0 where no caustic photon on this side is near).
  Rgb causticIrradiance(const Vec3& p, const Vec3& n) const;
  // Irradiance at a diffuse point from the nearest radiance photon that serves it (its surface,
  // its disc, its free polygon); false (out untouched) where none does.
  bool lookupIrradiance(const Vec3& p, const Vec3& n, Rgb& out) const;
  // The same, 0 where no radiance photon serves.
  Rgb irradiance(const Vec3& p, const Vec3& n) const;
  // Photon flux arriving at p from each cell of the (sin^2 theta, phi) grid around `frame`
  // (thetaCells * phiCells entries, row-major by theta). False if no global photon is near.
  bool fluxHistogram(const Vec3& p, const Frame& frame, int thetaCells, int phiCells,
                     std::vector<float>& cells) const;

  const PointKdTree<Photon>& direct() const { return direct_; }
  const PointKdTree<Photon>& caustic() const { return caustic_; }
  const PointKdTree<Photon>& global() const { return global_; }
  const PointKdTree<ShadowPhoton>& shadow() const { return shadow_; }
  const PointKdTree<RadiancePhoton>& radiance() const { return radiance_; }
  float shadowRadius() const { return shadowRadius_; }
  // Probe rays traced while building the radiance photons (their free discs near edges).
  std::uint64_t probeRays() const { return probeRays_; }

 private:
  PhotonMapSettings settings_;
  const Scene* scene_ = nullptr;
  std::uint64_t probeRays_ = 0;
  PointKdTree<Photon> direct_, caustic_, global_;
  PointKdTree<ShadowPhoton> shadow_;
  PointKdTree<RadiancePhoton> radiance_;
  float causticRadius_ = 0, irradianceRadius_ = 0, guideRadius_ = 0, shadowRadius_ = 0;
};

}  // namespace lighting
