#pragma once
// Ward's irradiance cache (Ward, Rubinstein and Clear 1988) with rotation and translation
// gradients (Ward and Heckbert 1992), filled before the pixel loop so that it is parallel and
// deterministic: records are placed level by level on ever finer pixel grids; at each level
// every candidate point that no existing record covers becomes a record (computed in
// parallel, appended in pixel order). The pixel loop then only reads the cache. Which records
// exist depends on the seed and the scene, never on the threads.

#include <tbb/enumerable_thread_specific.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdint>
#include <vector>

#include "lighting/photon/camera_path.h"
#include "lighting/photon/final_gather.h"

namespace lighting {

struct CacheRecord {
  Vec3 position;
  Vec3 normal;
  Rgb irradiance;
  float radius = 0;  // Ward's R_i after the clamps
  Vec3 rotationGradient[3], translationGradient[3];
  FreeDisc free;  // how far along its surface the gather saw no obstacle (radius R_i)
};

struct CacheBuildStats {
  std::uint64_t records = 0, candidates = 0, gatherRays = 0;
  int levels = 0;
};

// The pixel loop's use of a cache, per thread: points it interpolated, points no record covered
// (gathered there instead). Summed with total().
struct CacheLookups {
  std::uint64_t interpolated = 0, uncached = 0;
  static CacheLookups total(tbb::enumerable_thread_specific<CacheLookups>& perThread) {
    CacheLookups sum;
    perThread.combine_each([&](const CacheLookups& c) {
      sum.interpolated += c.interpolated;
      sum.uncached += c.uncached;
    });
    return sum;
  }
  // The per-thread counters replaced by one total (the sums over the ranks of a run:
  // TileIntegrator::setPixelCounters).
  static void assign(tbb::enumerable_thread_specific<CacheLookups>& perThread, const CacheLookups& total) {
    perThread.clear();
    perThread.local() = total;
  }
};

class IrradianceCache {
 public:
  explicit IrradianceCache(const GatherCacheSettings& settings) : settings_(settings) {}

  // Places and computes the records for an image of width x height (runs in the caller's
  // arena). Candidates are the first diffuse camera hits through pixel centres.
  // Throws Interrupted (core/interrupt.h) once `stop` is set.
  void build(const Scene& scene, const FinalGather& gather, int width, int height, std::uint64_t seed,
             int maxDepth, const std::atomic<bool>* stop = nullptr);

  // Ward's interpolation with gradients; false if no record serves (p, n).
  bool interpolate(const Vec3& p, const Vec3& n, Rgb& irradiance) const;

  const CacheBuildStats& buildStats() const { return stats_; }
  std::size_t size() const { return tree_.size(); }
  std::size_t bytes() const { return tree_.bytes(); }
  const std::vector<CacheRecord>& records() const { return tree_.records(); }

 private:
  CacheRecord makeRecord(const SurfaceHit& hit, const Vec3& n, float footprint, const GatherResult& g) const;

  GatherCacheSettings settings_;
  PointKdTree<CacheRecord> tree_;
  float maxRadius_ = 0;
  CacheBuildStats stats_;
};

// The statistics' "irradiance_cache" object (the same keys for every integrator that has a
// cache; zeros for the build when `cache` is null).
nlohmann::json cacheStatistics(const IrradianceCache* cache, const CacheLookups& lookups);

}  // namespace lighting
