#include "lighting/ala/ala_integrator.h"
#include "lighting/core/stopwatch.h"

#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>

#include "lighting/ala/model_file.h"
#include "lighting/ala/run_checks.h"
#include "lighting/core/interrupt.h"
#include "lighting/core/memory_budget.h"
#include "lighting/photon/camera_path.h"
#include "lighting/photon/photon_tracer.h"
#include "lighting/photon/skip_reasons.h"
#include "lighting/render/direct_light.h"

namespace lighting {

namespace {

// The per-pixel counters (pixelCounters), by position: the cache's lookups, then the shadow
// oracle's and the irradiance oracle's answers.
enum PixelCounter : std::size_t {
  kCacheInterpolated,
  kCacheUncached,
  kShadowTraced = GatherPipeline::kCounters,
  kShadowVisible,
  kShadowOccluded,
  kIrradianceRecomputed,
  kIrradianceInterpolated,
  kPixelCounters
};
static_assert(kCacheUncached + 1 == GatherPipeline::kCounters, "the cache's lookups come first");
}  // namespace

void AlaIntegrator::preflight(const Scene& scene, const RenderOptions& options,
                              const SettingOrigin& origin) const {
  TileIntegrator::preflight(scene, options, origin);
  preflightAgents(scene, settings_.agents, settings_.photons, settings_.modelFile, origin);
}

std::vector<RunInput> AlaIntegrator::inputFiles() const { return alaModelInputs(settings_.modelFile); }

AlaSwarmOptions AlaIntegrator::swarmOptions(const RenderOptions& options) const {
  AlaSwarmOptions so;
  so.agents = settings_.agents;
  so.seed = options.seed;
  so.threads = options.threads;
  so.maxCrossings = settings_.maxCrossings;
  so.maxBounces = settings_.maxBounces;
  so.modelFile = settings_.modelFile;
  so.stop = options.stop;
  so.comm = options.comm;
  if (settings_.unreadSensors == UnreadSensors::Skip) {
    so.deployOnly = {"irradiance"};                                   // the irradiance oracle's
    if (settings_.shadowOracle) so.deployOnly.push_back("penumbra");  // the shadow oracle's
  }
  return so;
}

void AlaIntegrator::prepare(const Scene& scene, const RenderOptions& options) {
  maxDepth_ = options.maxDepth;
  skipped_.clear();
  skipped_.emplace_back("direct_map",
                        "ALA: direct light by light sampling, shadow rays decided by the agents");
  skipped_.emplace_back("global_map", "ALA: indirect light from the agents' irradiance sensors");
  skipped_.emplace_back("shadow_photons", "ALA: the agents' penumbra sensors replace them");
  if (settings_.irradianceMode == IrradianceMode::Sensors)
    skipped_.emplace_back("irradiance_cache", "ALA: the agents' irradiance oracle replaces it");
  indirect_ = maxDepth_ >= kIndirectMinDepth;
  if (!indirect_) skipped_.emplace_back("indirect", skip_reason::kShallowDepth);

  // What cannot fit was refused by preflight() (TileIntegrator::render calls it first).
  if (given_) {  // a swarm begun by the caller: its remaining phases
    swarm_ = std::move(given_);
    while (swarm_->stepPhase()) throwIfStopped(options.stop, "stepping the swarm");
  } else {
    swarm_ = std::make_unique<AlaSwarm>();
    swarm_->build(scene, swarmOptions(options));
  }
  throwIfStopped(options.stop, "deploying the sensors");
  for (const std::string& kind : swarm_->skippedKinds())
    skipped_.emplace_back(kind + "_sensors",
                          "ALA: no oracle reads them (unread_sensors: \"deploy\" deploys them)");
  shadow_.reset();
  if (settings_.shadowOracle)
    shadow_ = std::make_unique<AlaShadowOracle>(scene, *swarm_, settings_.oracle);
  else
    skipped_.emplace_back("shadow_oracle", skip_reason::kDisabled);
  // The caustic map first: the irradiance sensors pass its light on (irradiance_oracle.h).
  caustic_ = std::make_unique<PhotonMaps>();
  caustics_ = false;
  causticSeconds_ = 0;
  causticEmitted_ = 0;
  causticCulled_ = 0;
  if (!scene.hasSpecular()) {
    skipped_.emplace_back("caustic_map", skip_reason::kNoSpecularSurface);
  } else {
    auto t0 = std::chrono::steady_clock::now();
    TracedPhotons traced =
        traceCausticPhotons(scene, settings_.photons, options.seed, maxDepth_, options.stop, options.comm);
    causticEmitted_ = traced.emitted;
    causticCulled_ = traced.culled;
    caustics_ = !traced.caustic.empty();
    if (!caustics_) skipped_.emplace_back("caustic_map", skip_reason::kNoCausticPath);
    PhotonMapSettings ps;
    caustic_->build(std::move(traced), ps, scene, false);
    causticSeconds_ = secondsSince(t0);
  }
  auto tr = std::chrono::steady_clock::now();
  irradiance_ = std::make_unique<AlaIrradianceOracle>(scene, *swarm_, settings_.oracle, options.comm,
                                                      caustics_ ? caustic_.get() : nullptr);
  throwIfStopped(options.stop, "refining the irradiance sensors");
  irradiance_->useShadowOracle(shadow_ && settings_.sourceShadowOracle ? &shadow_->uncounted() : nullptr);
  refineSeconds_ = secondsSince(tr);
  summariseSwarm();  // with the oracles' tables as the transport left them: the preparation's peak
  // The pixel loop reads the sensors' values it blends, the voters and the agent kd-tree the
  // shadow oracle holds: the rest is freed (docs/ala.md, "What the pixel loop keeps").
  irradiance_->keepOnlyWhatIsRead(settings_.irradianceMode == IrradianceMode::Sensors);
  if (!settings_.keepSwarm) swarm_->release();
  pipeline_.clear();
  if (indirect_ && settings_.irradianceMode == IrradianceMode::Cache)
    pipeline_.build(scene, *irradiance_, settings_.gather, options, maxDepth_, true);
}

Rgb AlaIntegrator::Li(const Scene& scene, const Ray& ray, Sampler& sampler, RayCounts& counts) const {
  const CameraHitLights lights{shadow_.get(), settings_.directSamples, caustics_ ? caustic_.get() : nullptr};
  return photonRadiance(scene, ray, sampler, counts, maxDepth_, lights,
                        [&](const SurfaceHit& hit, const Vec3& n) -> std::optional<Rgb> {
                          if (!indirect_) return std::nullopt;
                          if (!pipeline_.built())
                            return irradiance_->cameraIndirect(hit.p, n, sampler, counts);
                          bool covered = false;
                          const Rgb E = pipeline_.indirect(hit, n, sampler, counts, &covered);
                          // The per-pixel AOV (render/aov.h): in this mode "recomputed, far" means
                          // that no cache record covers the point.
                          recordDecision(counts, covered ? IrradianceDecision::Interpolated
                                                         : IrradianceDecision::RecomputedSensorsFar);
                          return E;
                        });
}

std::vector<std::pair<std::string, double>> AlaIntegrator::rankPhaseTimes() const {
  return {{"cast_s", swarm_->castSeconds()},     {"network_s", swarm_->networkSeconds()},
          {"deploy_s", swarm_->deploySeconds()}, {"irradiance_refine_s", refineSeconds_},
          {"cache_s", pipeline_.cacheSeconds()}, {"caustic_s", causticSeconds_}};
}

std::vector<std::uint64_t> AlaIntegrator::pixelCounters() const {
  const OracleAnswers s = shadow_ ? shadow_->answers() : OracleAnswers{}, i = irradiance_->answers();
  std::vector<std::uint64_t> c;
  c.reserve(kPixelCounters);
  pipeline_.appendCounters(c);
  c.resize(kPixelCounters);
  c[kShadowTraced] = s.traced;
  c[kShadowVisible] = s.visible;
  c[kShadowOccluded] = s.occluded;
  c[kIrradianceRecomputed] = i.recomputed;
  c[kIrradianceInterpolated] = i.interpolated;
  return c;
}

void AlaIntegrator::setPixelCounters(const std::vector<std::uint64_t>& c) {
  if (c.size() != kPixelCounters)
    throw std::logic_error("ALA: expected " + std::to_string(kPixelCounters) + " pixel counters");
  pipeline_.setCounters(c.data() + kCacheInterpolated);
  if (shadow_) {
    OracleAnswers s;
    s.traced = c[kShadowTraced];
    s.visible = c[kShadowVisible];
    s.occluded = c[kShadowOccluded];
    shadow_->setAnswers(s);
  }
  OracleAnswers i;
  i.recomputed = c[kIrradianceRecomputed];
  i.interpolated = c[kIrradianceInterpolated];
  irradiance_->setAnswers(i);
}

// The swarm's figures for the stats, read while its simulation is there.
void AlaIntegrator::summariseSwarm() {
  const framework::AgentPopulation& pop = swarm_->agents();
  const framework::SensorStore& sensors = pop.sensors();
  nlohmann::json perKind = nlohmann::json::object();
  const auto& kinds = pop.description().sensorKinds();
  std::vector<std::uint64_t> counts(kinds.size(), 0);
  for (std::uint16_t k : sensors.kinds()) ++counts[k];
  for (std::size_t k = 0; k < kinds.size(); ++k) perKind[kinds[k].name] = counts[k];
  const framework::Simulation& sim = swarm_->simulation();
  const framework::MessageGraph& proximity = sim.graph("proximity");
  const framework::MessageGraph& paths = sim.graph("light_path");
  swarmFigures_ = {{"agents_cast", swarm_->cast().cast},   {"agents", pop.size()},
                   {"cast_rays", swarm_->cast().rays},     {"sensors", sensors.size()},
                   {"sensors_per_kind", perKind},          {"network_edges", proximity.edgeCount()},
                   {"light_path_edges", paths.edgeCount()}};
  swarmBuiltBytes_ = pop.variableBytes() + sensors.bytes() + proximity.bytes() + paths.bytes() +
                     sim.mailbox("proximity").bytes() + sim.mailbox("light_path").bytes();
  // What the preparation holds at once before the swarm is freed, by part.
  const std::uint64_t oracles =
      irradiance_->bytes() + (shadow_ ? shadow_->bytes() + shadow_->networkBytes() : 0);
  preparationMemory_ = {
      {"agents_bytes", pop.variableBytes()},
      {"sensors_bytes", sensors.bytes()},
      {"network_bytes", proximity.bytes() + paths.bytes()},
      {"mailboxes_bytes", sim.mailbox("proximity").bytes() + sim.mailbox("light_path").bytes()},
      {"cast_agents_bytes", swarm_->castAgentsBytes()},
      {"agent_index_bytes", swarm_->agentIndex()->bytes()},
      {"oracles_bytes", oracles},
      {"caustic_map_bytes", caustics_ ? caustic_->caustic().bytes() : 0}};
  std::uint64_t peak = 0;
  for (const auto& [part, bytes] : preparationMemory_.items()) peak += bytes.get<std::uint64_t>();
  preparationMemory_["peak_bytes"] = peak;
}

// What the pixel loop keeps, by part (summed by total_bytes through ala_agents_bytes,
// ala_sensors_bytes, ala_network_bytes and, with keep_swarm, ala_swarm_bytes).
void AlaIntegrator::reportMemory(nlohmann::json& stats) const {
  nlohmann::json& m = stats["memory"];
  const std::uint64_t index = shadow_ ? shadow_->indexBytes() : 0, voters = shadow_ ? shadow_->bytes() : 0;
  const std::uint64_t network = shadow_ ? shadow_->networkBytes() : 0;
  m["ala_agents_bytes"] = index + voters;
  m["ala_sensors_bytes"] = irradiance_->bytes();
  m["ala_network_bytes"] = network;
  m["ala_kept"] = {{"agent_index_bytes", index},
                   {"voters_bytes", voters},
                   {"network_bytes", network},
                   {"sensors_bytes", irradiance_->sensorBytes()},
                   {"sensor_index_bytes", irradiance_->sensorIndexBytes()},
                   {"guide_bytes", irradiance_->guideBytes()}};
  // Kept whole (keep_swarm): the simulation, the cast agents' list and, when no shadow oracle
  // shares it, the agent kd-tree.
  if (!swarm_->released())
    m["ala_swarm_bytes"] =
        swarmBuiltBytes_ + swarm_->castAgentsBytes() + (shadow_ ? 0 : swarm_->agentIndex()->bytes());
  m["ala_swarm_built"] = swarmBuiltBytes_;
  m["ala_preparation"] = preparationMemory_;
  if (caustics_) m["caustic_map_bytes"] = caustic_->caustic().bytes();
}

void AlaIntegrator::report(nlohmann::json& stats) const {
  for (const auto& [stage, reason] : skipped_) addSkipped(stats, stage, reason);
  stats["ala"] = swarmFigures_;
  stats["ala"]["irradiance_median_distance"] = irradiance_->medianDistance();
  stats["ala"]["guide_agents"] = irradiance_->guideAgents();
  stats["ala"]["caustic_photons_emitted"] = causticEmitted_;
  stats["ala"]["caustic_photons_culled"] = causticCulled_;  // emitted towards no specular shape: not traced
  stats["ala"]["swarm_kept"] = !swarm_->released();
  OracleAnswers s = shadow_ ? shadow_->answers() : OracleAnswers{};
  OracleAnswers i = irradiance_->answers();
  if (pipeline_.cache()) {
    const CacheLookups lc = pipeline_.lookups();
    i.interpolated = lc.interpolated;
    i.recomputed = lc.uncached;
    pipeline_.report(stats);
    stats["time"]["cache_s"] = pipeline_.cacheSeconds();
  }
  const std::uint64_t asked = s.traced + s.visible + s.occluded;
  stats["oracle"] = {
      {"shadow",
       {{"traced", s.traced},
        {"visible", s.visible},
        {"occluded", s.occluded},
        {"answered_share", asked > 0 ? static_cast<double>(s.visible + s.occluded) / asked : 0.0}}},
      {"irradiance",
       {{"mode", std::string(kIrradianceModes.name(settings_.irradianceMode))},
        {"recomputed", i.recomputed},
        {"interpolated", i.interpolated}}}};
  const TransportStats& t = irradiance_->transport();
  stats["oracle"]["irradiance"]["transport"] = {{"method", std::string(kSensorRefinements.name(t.method))},
                                                {"rays", t.rays},
                                                {"links", t.links},
                                                {"unserved", t.unserved},
                                                {"steps", t.steps},
                                                {"change", t.change},
                                                {"tail_share", t.tailShare}};
  // Counted by the containers themselves (capacities), never by hand.
  reportMemory(stats);
  stats["time"]["cast_s"] = swarm_->castSeconds();
  stats["time"]["network_s"] = swarm_->networkSeconds();
  stats["time"]["deploy_s"] = swarm_->deploySeconds();
  stats["time"]["caustic_s"] = causticSeconds_;
  stats["time"]["irradiance_refine_s"] = refineSeconds_;
  reportShadowRays(stats);
}

}  // namespace lighting
