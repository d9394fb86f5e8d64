#include "lighting/photon/photon_maps.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include "lighting/photon/same_surface.h"

namespace lighting {

namespace {
constexpr int kRadianceLookup = 8;

thread_local std::vector<Neighbour> tlsNeighbours;
}  // namespace

void PhotonMaps::build(TracedPhotons traced, const PhotonMapSettings& s, const Scene& scene,
                       bool radiancePhotons) {
  settings_ = s;
  scene_ = &scene;
  const float sceneRadius = scene.radius();
  causticRadius_ = s.causticRadius * sceneRadius;
  irradianceRadius_ = s.irradianceRadius * sceneRadius;
  guideRadius_ = s.guideRadius * sceneRadius;
  shadowRadius_ = s.shadowRadius * sceneRadius;
  probeRays_ = 0;

  std::vector<RadiancePhoton> radiance;
  if (radiancePhotons) {
    // Precomputed irradiance (Christensen 1999): the density estimate of *all* diffuse
    // photons (direct, caustic, indirect) at every n-th photon position, so that a final-gather
    // ray pays one nearest-neighbour lookup instead of a k-nearest density estimate.
    std::vector<Photon> all;
    all.reserve(traced.direct.size() + traced.caustic.size() + traced.global.size());
    all.insert(all.end(), traced.direct.begin(), traced.direct.end());
    all.insert(all.end(), traced.caustic.begin(), traced.caustic.end());
    all.insert(all.end(), traced.global.begin(), traced.global.end());
    PointKdTree<Photon> union_;
    union_.build(std::move(all));
    const auto& photons = union_.records();
    const std::size_t stride = static_cast<std::size_t>(s.radianceStride);
    radiance.resize((photons.size() + stride - 1) / stride);
    std::vector<std::uint64_t> probes(radiance.size(), 0);
    const float maxR2 = irradianceRadius_ * irradianceRadius_;
    tbb::parallel_for(std::size_t{0}, radiance.size(), [&](std::size_t i) {
      const Photon& at = photons[i * stride];
      std::vector<Neighbour>& nb = tlsNeighbours;
      union_.knn(at.position, s.irradiancePhotons, maxR2, nb);
      float r2 = static_cast<int>(nb.size()) == s.irradiancePhotons ? nb.back().distance2 : maxR2;
      const float r = std::sqrt(r2);
      // Only photons of this surface (disc, same side, arrived from this side) count; where
      // another surface shows within r, the free disc is probed and the photons beyond an
      // obstacle (the far side of a wall standing on this floor) are left out too.
      const SurfaceQuery q = surfaceQuery(at.position, at.normal, r, kPhotonSurfaceCos);
      FreeDisc free = FreeDisc::open();
      for (const Neighbour& n : nb) {
        const Photon& p = photons[n.index];
        if (isObstacleEvidence(q, p.position, p.normal)) {
          free = probeFreeDisc(scene, at.position, at.normal, r, &probes[i]);
          break;
        }
      }
      // The estimate is read at a photon, and r is set by the k-th neighbour when k were found:
      // counting the photon itself and the one on the boundary overestimates a uniform density
      // by k / (k - 2) (+4% for k = 50; with m other photons of a Poisson process inside r, the
      // disc holds m - 1 strictly inside on average, and r^2 pi lambda ~ Gamma(m)). Both are
      // left out, so a uniform density is estimated without bias.
      const bool boundary = static_cast<int>(nb.size()) == s.irradiancePhotons;
      const std::size_t self = i * stride;
      Rgb sum(0.0f);
      for (std::size_t j = 0; j < nb.size(); ++j) {
        const Neighbour& n = nb[j];
        if (n.index == self || (boundary && j + 1 == nb.size())) continue;
        const Photon& p = photons[n.index];
        if (onSameSurface(q, p.position, p.normal) && dot(p.wi, at.normal) > 0 &&
            free.allows(at.normal, p.position - at.position, r))
          sum += p.power;
      }
      radiance[i] = {at.position, at.normal, r2 > 0 ? sum / (kPi * r2) : Rgb(0.0f), r, free};
    });
    for (std::uint64_t n : probes) probeRays_ += n;
  }
  // FLANN builds a tree on one thread; the five trees are independent.
  tbb::parallel_invoke(
      [&] { direct_.build(std::move(traced.direct)); }, [&] { caustic_.build(std::move(traced.caustic)); },
      [&] { global_.build(std::move(traced.global)); }, [&] { shadow_.build(std::move(traced.shadow)); },
      [&] { radiance_.build(std::move(radiance)); });
}

Rgb PhotonMaps::causticRadiance(const Vec3& p, const Vec3& n, const Rgb& albedo) const {
  return albedo * causticIrradiance(p, n) * kInvPi;
}

Rgb PhotonMaps::causticIrradiance(const Vec3& p, const Vec3& n) const {
  if (caustic_.empty()) return Rgb(0.0f);
  std::vector<Neighbour>& nb = tlsNeighbours;
  const float maxR2 = causticRadius_ * causticRadius_;
  caustic_.knn(p, settings_.causticPhotons, maxR2, nb);
  if (nb.empty()) return Rgb(0.0f);
  float r2 = static_cast<int>(nb.size()) == settings_.causticPhotons ? nb.back().distance2 : maxR2;
  float r = std::sqrt(r2);
  if (!(r > 0)) return Rgb(0.0f);
  // Cone filter (Jensen 2001, 7.1.1): w = 1 - d / (k r), normalised by 1 - 2 / (3k).
  const float k = settings_.coneFilterK;
  // Same surface, arrived from this side, and (where another surface shows within r) inside
  // the free disc probed here: a caustic on the other side of a thin wall stays there.
  const SurfaceQuery sq = surfaceQuery(p, n, r, kPhotonSurfaceCos);
  bool evidence = false, any = false;
  for (const Neighbour& q : nb) {
    const Photon& ph = caustic_.records()[q.index];
    evidence = evidence || isObstacleEvidence(sq, ph.position, ph.normal);
    any = any || (onSameSurface(sq, ph.position, ph.normal) && dot(ph.wi, n) > 0);
  }
  if (!any) return Rgb(0.0f);
  const FreeDisc free = evidence && scene_ ? probeFreeDisc(*scene_, p, n, r) : FreeDisc::open();
  Rgb sum(0.0f);
  for (const Neighbour& q : nb) {
    const Photon& ph = caustic_.records()[q.index];
    if (!onSameSurface(sq, ph.position, ph.normal) || !(dot(ph.wi, n) > 0)) continue;
    if (!free.allows(n, ph.position - p, r)) continue;
    sum += ph.power * (1.0f - std::sqrt(q.distance2) / (k * r));
  }
  return sum / ((1.0f - 2.0f / (3.0f * k)) * kPi * r2);
}

bool PhotonMaps::lookupIrradiance(const Vec3& p, const Vec3& n, Rgb& out) const {
  if (radiance_.empty()) return false;
  std::vector<Neighbour>& nb = tlsNeighbours;
  radiance_.knn(p, kRadianceLookup, irradianceRadius_ * irradianceRadius_, nb);
  for (const Neighbour& q : nb) {
    const RadiancePhoton& rp = radiance_.records()[q.index];
    // A radiance photon knows the disc of its own estimate: it serves a point of its surface
    // (normal, disc) within that radius and inside its free polygon, never across a wall.
    if (dot(rp.normal, n) < settings_.radianceNormalCos || q.distance2 > rp.reach * rp.reach) continue;
    const Vec3 offset = p - rp.position;
    if (std::fabs(dot(offset, rp.normal)) > kDiscThickness * rp.reach) continue;
    if (!rp.free.allows(rp.normal, offset, rp.reach)) continue;
    out = rp.irradiance;
    return true;
  }
  return false;
}

Rgb PhotonMaps::irradiance(const Vec3& p, const Vec3& n) const {
  Rgb E(0.0f);
  lookupIrradiance(p, n, E);
  return E;
}

bool PhotonMaps::fluxHistogram(const Vec3& p, const Frame& frame, int thetaCells, int phiCells,
                               std::vector<float>& cells) const {
  return guideHistogram(global_, settings_.guidePhotons, guideRadius_, p, frame, thetaCells, phiCells,
                        cells) > 0;
}

int guideHistogram(const PointKdTree<Photon>& guide, int nearest, float radius, const Vec3& p,
                   const Frame& frame, int thetaCells, int phiCells, std::vector<float>& cells) {
  cells.assign(static_cast<std::size_t>(thetaCells * phiCells), 0.0f);
  if (guide.empty()) return 0;
  std::vector<Neighbour>& nb = tlsNeighbours;
  guide.knn(p, nearest, radius * radius, nb);
  int counted = 0;
  // The guide only allocates rays (the estimate stays unbiased whatever it says), so the cheap
  // tests suffice: records of this surface's disc that arrived from this side.
  const SurfaceQuery sq = surfaceQuery(p, frame.n, radius, kPhotonSurfaceCos);
  for (const Neighbour& q : nb) {
    const Photon& ph = guide.records()[q.index];
    if (!onSameSurface(sq, ph.position, ph.normal)) continue;
    Vec3 local = frame.toLocal(ph.wi);
    if (local.z <= 0) continue;
    float sin2 = std::clamp(1.0f - local.z * local.z, 0.0f, 1.0f);
    float phi = std::atan2(local.y, local.x);
    if (phi < 0) phi += 2.0f * kPi;
    int j = std::min(thetaCells - 1, static_cast<int>(sin2 * thetaCells));
    int k = std::min(phiCells - 1, static_cast<int>(phi * (0.5f * kInvPi) * phiCells));
    cells[static_cast<std::size_t>(j * phiCells + k)] += average(ph.power);
    ++counted;
  }
  return counted;
}

}  // namespace lighting
