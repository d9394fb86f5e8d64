#include "lighting/integrators/pm/photon_mapper.h"
#include "lighting/core/stopwatch.h"

#include <chrono>

#include "lighting/core/interrupt.h"
#include "lighting/core/memory_budget.h"
#include "lighting/render/direct_light.h"

namespace lighting {

namespace {
// A lower bound of what one emitted photon costs, for the memory guard: every photon that
// reaches a surface leaves at least a direct-map record and its tree entry (about 70 B); on the
// Cornell box 500,000 photons measured 170 B each over all maps.
constexpr double kBytesPerPhoton = 70.0;

bool anyReflectingDiffuse(const Scene& scene) {
  for (const Shape& s : scene.shapes) {
    if (s.light >= 0 || s.material < 0) continue;
    const Material& m = scene.materials[static_cast<std::size_t>(s.material)];
    if (m.isDiffuse() && maxComponent(m.albedo) > 0) return true;
  }
  return false;
}

template <typename Record>
void describeMap(nlohmann::json& stats, const std::string& name, const PointKdTree<Record>& map) {
  stats["photon_maps"][name] = {{"photons", map.size()},
                                {"record_bytes", sizeof(Record)},
                                {"records_bytes", map.recordBytes()},
                                {"tree_bytes", map.treeBytes()},
                                {"bytes", map.bytes()}};
  stats["memory"][name + "_map_bytes"] = map.bytes();
}
}  // namespace

PhotonMapper::PhotonMapper(PmSettings settings) : settings_(settings) { settings_.validate(); }

void PhotonMapper::preflight(const Scene& scene, const RenderOptions& options,
                             const SettingOrigin& origin) const {
  TileIntegrator::preflight(scene, options, origin);
  requireMemory(static_cast<double>(settings_.photons) * kBytesPerPhoton,
                origin("photons") + ": the photon maps");
}

void PhotonMapper::prepare(const Scene& scene, const RenderOptions& options) {
  maxDepth_ = options.maxDepth;
  // What cannot fit was refused by preflight() (TileIntegrator::render calls it first).
  lookups_.clear();
  plan_ = Plan();
  plan_.caustics = settings_.caustics;
  plan_.indirect = settings_.indirect;
  plan_.shadowPhotons = settings_.shadowPhotons;
  if (!settings_.caustics) plan_.skipped.emplace_back("caustic_map", "disabled by the settings");
  if (!settings_.indirect) plan_.skipped.emplace_back("indirect", "disabled by the settings");
  if (!settings_.shadowPhotons) plan_.skipped.emplace_back("shadow_photons", "disabled by the settings");
  // Skip rules (docs/photon-mapping.md): decide from the scene before tracing what can be.
  const bool reflects = anyReflectingDiffuse(scene);
  if (plan_.caustics && !scene.hasSpecular()) {
    plan_.caustics = false;
    plan_.skipped.emplace_back("caustic_map", "no mirror or glass surface in the scene");
  }
  if (plan_.indirect && !reflects) {
    plan_.indirect = false;
    plan_.skipped.emplace_back("indirect",
                               "no diffuse surface with a non-zero albedo: nothing reflects light");
  } else if (plan_.indirect && maxDepth_ < 3) {
    plan_.indirect = false;
    plan_.skipped.emplace_back("indirect", "max_depth < 3 leaves no segment for indirect light");
  }

  auto t0 = std::chrono::steady_clock::now();
  PhotonTraceOptions po;
  po.photons = settings_.photons;
  po.seed = options.seed;
  po.maxDepth = maxDepth_;
  po.storeCaustic = plan_.caustics;
  po.storeGlobal = plan_.indirect;
  po.storeShadow = plan_.shadowPhotons;
  po.shadowPhotonDepth = settings_.shadowPhotonDepth;
  po.stop = options.stop;
  po.comm = options.comm;
  TracedPhotons traced = tracePhotons(scene, po);
  castSeconds_ = secondsSince(t0);
  emitted_ = traced.emitted;
  photonRays_ = traced.rays;
  // ... and from what the photons found, for what cannot.
  if (plan_.caustics && traced.caustic.empty()) {
    plan_.caustics = false;
    plan_.skipped.emplace_back("caustic_map", "no photon reached a diffuse surface through mirrors or glass");
  }
  if (plan_.shadowPhotons && traced.shadow.empty()) {
    plan_.shadowPhotons = false;
    plan_.skipped.emplace_back("shadow_photons",
                               "no occluder: no photon ray continued through its first surface met another");
  }

  auto t1 = std::chrono::steady_clock::now();
  maps_.build(std::move(traced), settings_, scene, plan_.indirect);
  mapSeconds_ = secondsSince(t1);

  oracle_.reset();
  if (plan_.shadowPhotons) oracle_ = std::make_unique<ShadowPhotonOracle>(scene, maps_, settings_);
  gather_.reset();
  uncached_.reset();
  cache_.reset();
  cacheSeconds_ = 0;
  if (plan_.indirect) {
    source_ = std::make_unique<PhotonMapSource>(scene, maps_);
    gather_ = std::make_unique<FinalGather>(scene, *source_, settings_);
    uncached_ = std::make_unique<FinalGather>(scene, *source_, settings_.uncachedGather(options.spp));
    if (settings_.irradianceCache) {
      auto t2 = std::chrono::steady_clock::now();
      cache_ = std::make_unique<IrradianceCache>(settings_);
      cache_->build(scene, *gather_, options.width, options.height, options.seed, maxDepth_, options.stop);
      cacheSeconds_ = secondsSince(t2);
    }
  }
}

Rgb PhotonMapper::Li(const Scene& scene, const Ray& ray, Sampler& sampler, RayCounts& counts) const {
  SurfaceHit hit;
  Vec3 wo;
  Rgb throughput, L(0.0f);
  float distance = 0;
  if (!firstDiffuseHit(scene, ray, sampler, maxDepth_, hit, wo, throughput, distance, counts, &L)) return L;
  const Material& m = scene.materials[static_cast<std::size_t>(hit.material)];
  const Vec3 n = dot(hit.ng, wo) >= 0 ? hit.ns : -hit.ns;

  L += throughput * directAndCaustics(scene, hit, wo, n, sampler, counts, oracle_.get(),
                                      settings_.directSamples, plan_.caustics ? &maps_ : nullptr);

  if (plan_.indirect) {
    Rgb E(0.0f);
    CacheLookups& lc = lookups_.local();
    if (cache_ && cache_->interpolate(hit.p, n, E)) {
      ++lc.interpolated;
    } else {
      // Not covered by the cache (a point only a jittered or reflected ray reaches): gather
      // here, with this sample's own random numbers.
      E = (cache_ ? uncached_ : gather_)->gather(hit, n, sampler, counts).irradiance;
      ++lc.uncached;
    }
    L += throughput * m.albedo * kInvPi * E;
  }
  return L;
}

void PhotonMapper::report(nlohmann::json& stats) const {
  for (const auto& [stage, reason] : plan_.skipped) addSkipped(stats, stage, reason);
  stats["photons_emitted"] = emitted_;
  stats["photon_rays"] = photonRays_;
  describeMap(stats, "direct", maps_.direct());
  describeMap(stats, "global", maps_.global());
  describeMap(stats, "caustic", maps_.caustic());
  describeMap(stats, "shadow", maps_.shadow());
  describeMap(stats, "radiance", maps_.radiance());
  stats["time"]["cast_s"] = castSeconds_;
  stats["time"]["maps_s"] = mapSeconds_;
  stats["time"]["cache_s"] = cacheSeconds_;
  stats["irradiance_cache"] = cacheStatistics(cache_.get(), CacheLookups::total(lookups_));
  if (cache_) stats["memory"]["irradiance_cache_bytes"] = cache_->bytes();
  if (plan_.indirect && !cache_) addSkipped(stats, "irradiance_cache", "disabled by the settings");
  std::uint64_t traced = stats["rays"]["shadow"].get<std::uint64_t>();
  std::uint64_t skipped = stats["rays"]["shadow_skipped"].get<std::uint64_t>();
  stats["shadow_rays"] = {
      {"traced", traced},
      {"skipped", skipped},
      {"skipped_share", traced + skipped > 0 ? static_cast<double>(skipped) / (traced + skipped) : 0.0}};
}

}  // namespace lighting
