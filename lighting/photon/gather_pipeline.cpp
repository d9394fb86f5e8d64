#include "lighting/photon/gather_pipeline.h"

#include <chrono>

#include "lighting/core/stopwatch.h"

namespace lighting {

void GatherPipeline::build(const Scene& scene, const GatherSource& source,
                           const GatherCacheSettings& settings, const RenderOptions& options, int maxDepth,
                           bool cached) {
  clear();
  // A record's gather follows the samples per pixel (fullGatherSpp), and the per-sample gather
  // follows the record's.
  record_ = settings.recordGather(options.spp);
  gather_ = std::make_unique<FinalGather>(scene, source, record_);
  uncached_ = std::make_unique<FinalGather>(scene, source, record_.uncachedGather(options.spp));
  if (!cached) return;
  auto t0 = std::chrono::steady_clock::now();
  cache_ = std::make_unique<IrradianceCache>(record_);
  cache_->build(scene, *gather_, options.width, options.height, options.seed, maxDepth, options.stop);
  cacheSeconds_ = secondsSince(t0);
}

void GatherPipeline::clear() {
  gather_.reset();
  uncached_.reset();
  cache_.reset();
  cacheSeconds_ = 0;
  lookups_.clear();
}

Rgb GatherPipeline::indirect(const SurfaceHit& hit, const Vec3& n, Sampler& sampler, RayCounts& counts,
                             bool* covered) const {
  Rgb E(0.0f);
  CacheLookups& lc = lookups_.local();
  const bool inCache = cache_ && cache_->interpolate(hit.p, n, E);
  if (covered) *covered = inCache;
  if (inCache) {
    ++lc.interpolated;
    return E;
  }
  // Not covered by the cache (a point only a jittered or reflected ray reaches): gather here,
  // with this sample's own random numbers.
  E = (cache_ ? uncached_ : gather_)->gather(hit, n, sampler, counts).irradiance;
  ++lc.uncached;
  return E;
}

void GatherPipeline::appendCounters(std::vector<std::uint64_t>& out) const {
  const CacheLookups lc = lookups();
  out.push_back(lc.interpolated);
  out.push_back(lc.uncached);
}

void GatherPipeline::setCounters(const std::uint64_t* sums) {
  CacheLookups::assign(lookups_, {sums[0], sums[1]});
}

void GatherPipeline::report(nlohmann::json& stats) const {
  stats["irradiance_cache"] = cacheStatistics(cache_.get(), lookups());
  if (gather_)
    stats["irradiance_cache"]["record_gather"] = {
        {"theta", record_.gatherTheta},
        {"phi", record_.gatherPhi},
        {"extra", record_.gatherExtra},
        {"rays", record_.gatherTheta * record_.gatherPhi + record_.gatherExtra}};
  if (cache_) stats["memory"]["irradiance_cache_bytes"] = cache_->bytes();
}

void reportShadowRays(nlohmann::json& stats) {
  const std::uint64_t traced = stats["rays"]["shadow"].get<std::uint64_t>();
  const std::uint64_t skipped = stats["rays"]["shadow_skipped"].get<std::uint64_t>();
  stats["shadow_rays"] = {
      {"traced", traced},
      {"skipped", skipped},
      {"skipped_share", traced + skipped > 0 ? static_cast<double>(skipped) / (traced + skipped) : 0.0}};
}

}  // namespace lighting
