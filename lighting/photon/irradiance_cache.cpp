#include "lighting/photon/irradiance_cache.h"

#include <tbb/parallel_for.h>

#include "lighting/core/interrupt.h"
#include "lighting/render/bsdf.h"

namespace lighting {

namespace {
// Ward's "in front" test refuses a record lying more than this fraction of its radius in front of
// the query (it sees a different neighbourhood).
constexpr float kInFrontTolerance = 0.05f;
// Relative slack of interpolate()'s squared-distance test: far above float rounding.
constexpr float kRefuseMargin = 1.001f;
thread_local std::vector<Neighbour> tlsRecords;

// Ward's weight: 1 / (d / R_i + sqrt(1 - n . n_i)); the record serves when that sum < a.
float wardError(const CacheRecord& r, const Vec3& p, const Vec3& n) {
  float d = length(p - r.position);
  return d / r.radius + std::sqrt(std::max(0.0f, 1.0f - dot(n, r.normal)));
}

struct Candidate {
  SurfaceHit hit;
  Vec3 normal;
  float footprint = 0;
  std::uint64_t pixel = 0;
  bool needed = false;
};
}  // namespace

CacheRecord IrradianceCache::makeRecord(const SurfaceHit& hit, const Vec3& n, float footprint,
                                        const GatherResult& g) const {
  CacheRecord r;
  r.position = hit.p;
  r.normal = n;
  r.irradiance = g.irradiance;
  float R = g.harmonicDistance;
  // Gradient limit (Krivanek et al. 2006): where irradiance changes fast, a record may not
  // serve further than E / |grad E|.
  for (int c = 0; c < 3; ++c) {
    float gl = length(g.translationGradient[c]);
    if (gl > 0 && g.irradiance[c] > 0) R = std::min(R, g.irradiance[c] / gl);
  }
  // Screen-space clamp (Tabellion and Lamourlette 2004): at least a few pixels, so corners do
  // not swallow the budget; at most some tens, so large flat walls still get records.
  R = std::clamp(R, settings_.cacheMinPixels * footprint, settings_.cacheMaxPixels * footprint);
  r.radius = R;
  // Bounded gradients: the limit above no longer holds once the clamp raised R, and near a
  // corner the Ward-Heckbert translation gradient (differences over the *minimum* hit
  // distance) is huge where E is small, so the first-order extrapolation overshoots by orders
  // of magnitude (pixels of 3,498 where the lamp's radiance is 110). Krivanek et al. 2006's
  // limit is therefore applied to the gradients themselves, after the clamp: within the
  // region the record serves (d < a R, normals within acos(1 - a^2)), neither gradient term
  // may move E by more than a E, so the extrapolated value stays within E (1 +- 2a) of what
  // the record's own rays saw (the spirit of Jarosz et al. 2008 and Schwarzhaupt et al.
  // 2012, who model occlusion in the gradient; we bound it instead, at no cost).
  const float a = settings_.cacheError;
  const float sinMax = std::sqrt(std::max(0.0f, 1.0f - (1.0f - a * a) * (1.0f - a * a)));
  for (int c = 0; c < 3; ++c) {
    Vec3 rot = settings_.gradients ? g.rotationGradient[c] : Vec3(0.0f);
    Vec3 trans = settings_.gradients ? g.translationGradient[c] : Vec3(0.0f);
    const float E = std::max(0.0f, g.irradiance[c]);
    const float tl = length(trans) * R, rl = length(rot) * sinMax;
    if (settings_.boundGradients && tl > E) trans = tl > 0 ? trans * (E / tl) : Vec3(0.0f);
    if (settings_.boundGradients && rl > a * E) rot = rl > 0 ? rot * (a * E / rl) : Vec3(0.0f);
    r.rotationGradient[c] = rot;
    r.translationGradient[c] = trans;
  }
  // The free disc from the gather's lowest stratum: a record never serves a point beyond the
  // nearest wall its horizon rays met (the floor on the other side of a partition, the other
  // side of a corner), which Ward's "in front" test alone lets through when the two are coplanar.
  r.free = FreeDisc::open();
  for (int k = 0; k < kProbeDirections; ++k)
    if (g.reach[k] < R)
      r.free.reach[k] =
          static_cast<std::uint8_t>(std::clamp(std::floor(g.reach[k] / R * 255.0f), 0.0f, 254.0f));
  return r;
}

void IrradianceCache::build(const Scene& scene, const FinalGather& gather, int width, int height,
                            std::uint64_t seed, int maxDepth, const std::atomic<bool>* stop) {
  stats_ = CacheBuildStats();
  std::vector<CacheRecord> records;
  const float tanHalf = std::tan(0.5f * scene.camera.verticalFovDeg() * kPi / 180.0f);
  const float pixelAngle = 2.0f * tanHalf / static_cast<float>(height);
  for (int spacing = settings_.cacheCoarseSpacing; spacing >= settings_.cacheFineSpacing; spacing /= 2) {
    const bool first = spacing == settings_.cacheCoarseSpacing;
    std::vector<Candidate> candidates;
    for (int y = spacing / 2; y < height; y += spacing)
      for (int x = spacing / 2; x < width; x += spacing) {
        // Skip the pixels of the previous, coarser grid: they were candidates already.
        bool coarser = !first && (x - spacing) % (2 * spacing) == 0 && (y - spacing) % (2 * spacing) == 0;
        if (coarser) continue;
        Candidate c;
        c.pixel = static_cast<std::uint64_t>(y) * width + x;
        candidates.push_back(c);
      }
    stats_.candidates += candidates.size();
    tbb::parallel_for(std::size_t{0}, candidates.size(), [&](std::size_t i) {
      Candidate& c = candidates[i];
      int x = static_cast<int>(c.pixel % width), y = static_cast<int>(c.pixel / width);
      Sampler sampler(seed, RandomDomain::Irradiance, c.pixel, 0);
      Ray ray = scene.camera.generateRay(x + 0.5f, y + 0.5f, width, height);
      Rgb throughput;
      Vec3 wo;
      float distance = 0;
      RayCounts ignored;
      if (!firstDiffuseHit(scene, ray, sampler, maxDepth, c.hit, wo, throughput, distance, ignored)) return;
      c.normal = dot(c.hit.ng, wo) >= 0 ? c.hit.ns : -c.hit.ns;
      c.footprint = distance * pixelAngle;
      Rgb E;
      c.needed = !interpolate(c.hit.p, c.normal, E);
    });
    std::vector<std::size_t> needed;
    for (std::size_t i = 0; i < candidates.size(); ++i)
      if (candidates[i].needed) needed.push_back(i);
    std::vector<CacheRecord> fresh(needed.size());
    std::vector<int> rays(needed.size(), 0);
    tbb::parallel_for(std::size_t{0}, needed.size(), [&](std::size_t i) {
      throwIfStopped(stop, "computing the irradiance cache");
      const Candidate& c = candidates[needed[i]];
      Sampler sampler(seed, RandomDomain::Irradiance, c.pixel, 1);
      RayCounts counts;
      GatherResult g = gather.gather(c.hit, c.normal, sampler, counts);
      rays[i] = g.rays;
      fresh[i] = makeRecord(c.hit, c.normal, c.footprint, g);
    });
    for (std::size_t i = 0; i < fresh.size(); ++i) {
      if (!isFinite(fresh[i].irradiance)) continue;
      stats_.gatherRays += static_cast<std::uint64_t>(rays[i]);
      records.push_back(fresh[i]);
    }
    maxRadius_ = 0;
    for (const CacheRecord& r : records) maxRadius_ = std::max(maxRadius_, r.radius);
    tree_.build(records);
    ++stats_.levels;
  }
  stats_.records = records.size();
}

bool IrradianceCache::interpolate(const Vec3& p, const Vec3& n, Rgb& irradiance) const {
  if (tree_.empty()) return false;
  const float a = settings_.cacheError;
  std::vector<Neighbour>& nb = tlsRecords;
  float searchRadius = a * maxRadius_;
  // Most records found within a x the largest radius lie beyond a x their own, where Ward's error
  // is at least d / R_i >= a: they are dropped before the sort and the square roots. The margin
  // keeps every record whose error, as computed below, could still be below a.
  const std::vector<CacheRecord>& records = tree_.records();
  tree_.withinRadiusIf(p, searchRadius * searchRadius, nb, [&](std::uint32_t i, float d2) {
    const float reach = a * records[i].radius;
    return d2 <= kRefuseMargin * reach * reach;
  });
  double weightSum = 0;
  double sum[3] = {0, 0, 0};
  for (const Neighbour& q : nb) {
    const CacheRecord& r = records[q.index];
    float error = wardError(r, p, n);
    if (!(error < a)) continue;
    // Ward's test against records "in front" of p: they see a different neighbourhood.
    Vec3 d = p - r.position;
    if (dot(d, normalize(n + r.normal)) < -kInFrontTolerance * r.radius) continue;
    // Nor beyond an obstacle its gather rays met along the surface (a wall, a corner).
    if (!r.free.allows(r.normal, d, r.radius)) continue;
    double w = 1.0 / std::max(error, 1e-4f);
    Vec3 axis = cross(r.normal, n);
    for (int c = 0; c < 3; ++c) {
      float e = r.irradiance[c] + dot(axis, r.rotationGradient[c]) + dot(d, r.translationGradient[c]);
      sum[c] += w * std::max(0.0f, e);
    }
    weightSum += w;
  }
  if (!(weightSum > 0)) return false;
  for (int c = 0; c < 3; ++c) irradiance[c] = static_cast<float>(sum[c] / weightSum);
  return true;
}

nlohmann::json cacheStatistics(const IrradianceCache* cache, const CacheLookups& lookups) {
  const CacheBuildStats built = cache ? cache->buildStats() : CacheBuildStats();
  return {{"records_computed", built.records},
          {"candidates", built.candidates},
          {"levels", built.levels},
          {"gather_rays", built.gatherRays},
          {"lookups_interpolated", lookups.interpolated},
          {"lookups_uncached", lookups.uncached},
          {"record_bytes", sizeof(CacheRecord)}};
}

}  // namespace lighting
