#pragma once
// The final-gather pipeline of the photon-style integrators (pm and ala). Each gives it only its
// radiance source (a GatherSource: pm's radiance photons, ALA's irradiance sensors), its shadow
// oracle and its caustic map; the pipeline builds the two final gathers over the source (the
// cache's, and the per-sample one where no cache record covers a camera hit) and the irradiance
// cache, and answers a camera ray (photonRadiance): the first diffuse hit through mirrors and
// glass, its direct light and caustics, and albedo / pi x its indirect irradiance.

#include <tbb/enumerable_thread_specific.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "lighting/photon/camera_path.h"
#include "lighting/photon/final_gather.h"
#include "lighting/photon/irradiance_cache.h"
#include "lighting/render/integrator.h"

namespace lighting {

// Indirect light needs three segments: the camera's, one to the gathering surface and one onwards.
inline constexpr int kIndirectMinDepth = 3;

class GatherPipeline {
 public:
  // The gathers over `source` (which must outlive them) and, when `cached`, the irradiance cache
  // of the image (its build timed: cacheSeconds()). Throws Interrupted once options.stop is set.
  void build(const Scene& scene, const GatherSource& source, const GatherCacheSettings& settings,
             const RenderOptions& options, int maxDepth, bool cached);
  // No gathers, no cache, no lookups counted.
  void clear();
  bool built() const { return gather_ != nullptr; }

  // The indirect irradiance at a camera hit (n: the shading normal on the camera's side): the
  // cache's interpolation where a record covers the point (`covered`), else a gather with this
  // sample's own random numbers (the per-sample gather, or the cache's gather when there is no
  // cache). Counted in the lookups.
  Rgb indirect(const SurfaceHit& hit, const Vec3& n, Sampler& sampler, RayCounts& counts,
               bool* covered = nullptr) const;

  const IrradianceCache* cache() const { return cache_.get(); }
  double cacheSeconds() const { return cacheSeconds_; }
  CacheLookups lookups() const { return CacheLookups::total(lookups_); }
  // The lookups as per-pixel counters (TileIntegrator::pixelCounters): interpolated, uncached.
  static constexpr std::size_t kCounters = 2;
  void appendCounters(std::vector<std::uint64_t>& out) const;
  void setCounters(const std::uint64_t* sums);  // kCounters sums, in that order
  // The stats' "irradiance_cache" object (cacheStatistics) and the cache's memory.
  void report(nlohmann::json& stats) const;

 private:
  GatherCacheSettings record_;  // the settings of the records' gather (recordGather)
  std::unique_ptr<FinalGather> gather_;
  std::unique_ptr<FinalGather> uncached_;  // the per-sample gather where no record serves (uncachedGather)
  std::unique_ptr<IrradianceCache> cache_;
  double cacheSeconds_ = 0;
  mutable tbb::enumerable_thread_specific<CacheLookups> lookups_;
};

// What a photon-style integrator lights a camera hit with besides the indirect light.
struct CameraHitLights {
  const ShadowOracle* oracle = nullptr;  // asked before each shadow ray (null: every one traced)
  int directSamples = 1;
  const PhotonMaps* caustics = nullptr;  // null: no caustics
};

// The radiance along a camera ray: emission met through mirrors and glass, and at the first
// diffuse hit the direct light and caustics (`lights`) plus albedo / pi x the irradiance
// `indirect(hit, n)` returns (std::nullopt: no indirect light).
template <typename Indirect>
Rgb photonRadiance(const Scene& scene, const Ray& ray, Sampler& sampler, RayCounts& counts, int maxDepth,
                   const CameraHitLights& lights, Indirect&& indirect) {
  SurfaceHit hit;
  Vec3 wo;
  Rgb throughput, L(0.0f);
  float distance = 0;
  if (!firstDiffuseHit(scene, ray, sampler, maxDepth, hit, wo, throughput, distance, counts, &L)) return L;
  const Material& m = scene.materials[static_cast<std::size_t>(hit.material)];
  const Vec3 n = dot(hit.ng, wo) >= 0 ? hit.ns : -hit.ns;
  L += throughput * directAndCaustics(scene, hit, wo, n, sampler, counts, lights.oracle, lights.directSamples,
                                      lights.caustics);
  const std::optional<Rgb> E = indirect(hit, n);
  if (!E) return L;
  L += throughput * m.albedo * kInvPi * *E;
  return L;
}

// The stats' "shadow_rays" object: the shadow rays traced and those an oracle answered.
void reportShadowRays(nlohmann::json& stats);

}  // namespace lighting
