#include "lighting/ala/ala_integrator.h"
#include "lighting/core/stopwatch.h"

#include <chrono>

#include "lighting/core/memory_budget.h"
#include "lighting/photon/camera_path.h"
#include "lighting/photon/photon_tracer.h"
#include "lighting/render/direct_light.h"

namespace lighting {

namespace {
// What one cast costs once deployed, for the memory guard: measured 1,016 B per cast on the
// Cornell box at 50,000 casts (agents 8.2 MB, ~15 sensors each 29.0 MB, both networks 13.5 MB;
// docs/ala.md). A scene whose rays escape stores less per cast, so the guard may refuse a count
// that would just have fitted; it refuses only beyond 90% of the machine's memory.
constexpr double kBytesPerCast = 1000.0;
}  // namespace

void AlaIntegrator::prepare(const Scene& scene, const RenderOptions& options) {
  maxDepth_ = options.maxDepth;
  skipped_.clear();
  skipped_.emplace_back("direct_map",
                        "ALA: direct light by light sampling, shadow rays decided by the agents");
  skipped_.emplace_back("global_map", "ALA: indirect light from the agents' irradiance sensors");
  skipped_.emplace_back("shadow_photons", "ALA: the agents' penumbra sensors replace them");
  if (settings_.irradianceMode == "sensors")
    skipped_.emplace_back("irradiance_cache", "ALA: the agents' irradiance oracle replaces it");
  indirect_ = maxDepth_ >= 3;
  if (!indirect_) skipped_.emplace_back("indirect", "max_depth < 3 leaves no segment for indirect light");

  // Refuse what cannot fit before casting (kBytesPerCast, above).
  requireMemory(static_cast<double>(settings_.agents) * kBytesPerCast,
                "--agents " + std::to_string(settings_.agents) + ": the agents and their sensors");
  swarm_ = std::make_unique<AlaSwarm>();
  AlaSwarmOptions so;
  so.agents = settings_.agents;
  so.seed = options.seed;
  so.threads = options.threads;
  so.maxCrossings = settings_.maxCrossings;
  so.maxBounces = settings_.maxBounces;
  so.modelFile = settings_.modelFile;
  so.comm = options.comm;
  swarm_->build(scene, so);
  shadow_.reset();
  if (settings_.shadowOracle)
    shadow_ = std::make_unique<AlaShadowOracle>(scene, *swarm_, settings_.oracle);
  else
    skipped_.emplace_back("shadow_oracle", "disabled by the settings");
  auto tr = std::chrono::steady_clock::now();
  irradiance_ = std::make_unique<AlaIrradianceOracle>(scene, *swarm_, settings_.oracle);
  refineSeconds_ = secondsSince(tr);
  gather_.reset();
  cache_.reset();
  cacheSeconds_ = 0;
  lookups_.clear();
  if (indirect_ && settings_.irradianceMode == "cache") {
    auto tc = std::chrono::steady_clock::now();
    gather_ = std::make_unique<FinalGather>(scene, *irradiance_, settings_.gather);
    cache_ = std::make_unique<IrradianceCache>(settings_.gather);
    cache_->build(scene, *gather_, options.width, options.height, options.seed, maxDepth_);
    cacheSeconds_ = secondsSince(tc);
  }

  caustic_ = std::make_unique<PhotonMaps>();
  caustics_ = false;
  causticSeconds_ = 0;
  causticEmitted_ = 0;
  if (!scene.hasSpecular()) {
    skipped_.emplace_back("caustic_map", "no mirror or glass surface in the scene");
  } else {
    auto t0 = std::chrono::steady_clock::now();
    PhotonTraceOptions po;
    po.photons = settings_.photons;
    po.seed = options.seed;
    po.maxDepth = maxDepth_;
    po.storeDirect = po.storeGlobal = po.storeShadow = false;
    po.comm = options.comm;
    TracedPhotons traced = tracePhotons(scene, po);
    causticEmitted_ = traced.emitted;
    caustics_ = !traced.caustic.empty();
    if (!caustics_)
      skipped_.emplace_back("caustic_map", "no photon reached a diffuse surface through mirrors or glass");
    PhotonMapSettings ps;
    caustic_->build(std::move(traced), ps, scene, false);
    causticSeconds_ = secondsSince(t0);
  }
}

Rgb AlaIntegrator::Li(const Scene& scene, const Ray& ray, Sampler& sampler, RayCounts& counts) const {
  SurfaceHit hit;
  Vec3 wo;
  Rgb throughput, L(0.0f);
  float distance = 0;
  if (!firstDiffuseHit(scene, ray, sampler, maxDepth_, hit, wo, throughput, distance, counts, &L)) return L;
  const Material& m = scene.materials[static_cast<std::size_t>(hit.material)];
  const Vec3 n = dot(hit.ng, wo) >= 0 ? hit.ns : -hit.ns;

  L += throughput * directAndCaustics(scene, hit, wo, n, sampler, counts, shadow_.get(),
                                      settings_.directSamples, caustics_ ? caustic_.get() : nullptr);
  if (!indirect_) return L;
  Rgb E(0.0f);
  if (cache_) {
    CacheLookups& lc = lookups_.local();
    // The per-pixel AOV (render/aov.h): in this mode "recomputed, far" means that no cache
    // record covers the point.
    if (cache_->interpolate(hit.p, n, E)) {
      ++lc.interpolated;
      counts.record(IndirectDecision::Interpolated);
    } else {
      E = gather_->gather(hit, n, sampler, counts).irradiance;
      ++lc.uncached;
      counts.record(IndirectDecision::RecomputedSensorsFar);
    }
  } else {
    E = irradiance_->indirect(hit.p, n, sampler, counts);
  }
  L += throughput * m.albedo * kInvPi * E;
  return L;
}

void AlaIntegrator::report(nlohmann::json& stats) const {
  for (const auto& [stage, reason] : skipped_) addSkipped(stats, stage, reason);
  const framework::AgentPopulation& pop = swarm_->agents();
  const framework::SensorStore& sensors = pop.sensors();
  nlohmann::json perKind = nlohmann::json::object();
  const auto& kinds = pop.description().sensorKinds();
  std::vector<std::uint64_t> counts(kinds.size(), 0);
  for (std::uint16_t k : sensors.kinds()) ++counts[k];
  for (std::size_t k = 0; k < kinds.size(); ++k) perKind[kinds[k].name] = counts[k];
  const framework::MessageGraph& proximity = swarm_->simulation().graph("proximity");
  const framework::MessageGraph& paths = swarm_->simulation().graph("light_path");
  stats["ala"] = {{"agents_cast", swarm_->cast().cast},
                  {"agents", pop.size()},
                  {"cast_rays", swarm_->cast().rays},
                  {"sensors", sensors.size()},
                  {"sensors_per_kind", perKind},
                  {"network_edges", proximity.edgeCount()},
                  {"light_path_edges", paths.edgeCount()},
                  {"irradiance_median_distance", irradiance_->medianDistance()},
                  {"caustic_photons_emitted", causticEmitted_}};
  OracleAnswers s = shadow_ ? shadow_->answers() : OracleAnswers{};
  OracleAnswers i = irradiance_->answers();
  if (cache_) {
    const CacheLookups lc = CacheLookups::total(lookups_);
    i.interpolated = lc.interpolated;
    i.recomputed = lc.uncached;
    stats["irradiance_cache"] = cacheStatistics(cache_.get(), lc);
    stats["memory"]["irradiance_cache_bytes"] = cache_->bytes();
    stats["time"]["cache_s"] = cacheSeconds_;
  }
  const std::uint64_t asked = s.traced + s.visible + s.occluded;
  stats["oracle"] = {
      {"shadow",
       {{"traced", s.traced},
        {"visible", s.visible},
        {"occluded", s.occluded},
        {"answered_share", asked > 0 ? static_cast<double>(s.visible + s.occluded) / asked : 0.0}}},
      {"irradiance",
       {{"mode", settings_.irradianceMode}, {"recomputed", i.recomputed}, {"interpolated", i.interpolated}}}};
  // Counted by the containers themselves (capacities): the framework's stores and graphs, the
  // agents' kd-tree and the oracles' own tables.
  const framework::Simulation& sim = swarm_->simulation();
  stats["memory"]["ala_agents_bytes"] =
      pop.variableBytes() + swarm_->agentIndex()->bytes() + (shadow_ ? shadow_->bytes() : 0);
  stats["memory"]["ala_sensors_bytes"] = sensors.bytes() + irradiance_->bytes();
  stats["memory"]["ala_network_bytes"] = proximity.bytes() + paths.bytes() +
                                         sim.mailbox("proximity").bytes() + sim.mailbox("light_path").bytes();
  if (caustics_) stats["memory"]["caustic_map_bytes"] = caustic_->caustic().bytes();
  stats["time"]["cast_s"] = swarm_->castSeconds();
  stats["time"]["network_s"] = swarm_->networkSeconds();
  stats["time"]["deploy_s"] = swarm_->deploySeconds();
  stats["time"]["caustic_s"] = causticSeconds_;
  stats["time"]["irradiance_refine_s"] = refineSeconds_;
  std::uint64_t traced = stats["rays"]["shadow"].get<std::uint64_t>();
  std::uint64_t skipped = stats["rays"]["shadow_skipped"].get<std::uint64_t>();
  stats["shadow_rays"] = {
      {"traced", traced},
      {"skipped", skipped},
      {"skipped_share", traced + skipped > 0 ? static_cast<double>(skipped) / (traced + skipped) : 0.0}};
}

}  // namespace lighting
