#include "lighting/ala/swarm.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "framework/io/model_json.h"
#include "lighting/ala/model_file.h"
#include "lighting/ala/sensors.h"
#include "lighting/core/interrupt.h"

namespace lighting {

namespace {
// The proximity sensors' radius never exceeds this fraction of the scene radius (few agents on
// a large scene would otherwise make it span the scene).
constexpr float kMaxProximityRadius = 0.25f;
}  // namespace

framework::Simulation& AlaSwarm::simulation() {
  if (!sim_) throw std::logic_error("the ALA swarm's simulation was released after the oracles were built");
  return *sim_;
}

const framework::Simulation& AlaSwarm::simulation() const {
  if (!sim_) throw std::logic_error("the ALA swarm's simulation was released after the oracles were built");
  return *sim_;
}

void AlaSwarm::release() {
  sim_.reset();
  std::vector<CastAgent>().swap(cast_.agents);
  agentIndex_.reset();
}

std::vector<Vec3> AlaSwarm::agentPositions() const {
  const framework::AgentPopulation& pop = agents();
  auto position = pop.column<Vec3>("position");
  return {position.begin(), position.end()};
}

AlaSwarm::SensorReadings AlaSwarm::irradianceReadings() const {
  const framework::SensorStore& sensors = agents().sensors();
  const auto value = sensors.field<float>("irradiance", "value");
  SensorReadings out;
  for (std::size_t s = 0; s < sensors.size(); ++s)
    if (sensors.kinds()[s] == value.kind) {
      out.positions.push_back(sensors.positions()[s]);
      out.values.push_back(sensors.get(value, static_cast<std::uint32_t>(s)));
    }
  return out;
}

std::vector<std::string> trimUnreadKinds(framework::ModelDescription& model,
                                         const std::vector<std::string>& read) {
  std::vector<std::string> dropped;
  if (read.empty()) return dropped;
  const auto isRead = [&](const std::string& kind) {
    return std::find(read.begin(), read.end(), kind) != read.end();
  };
  for (const auto& b : model.behaviours()) {
    if (b.function() != "ala.gold_miner" || b.agentType() != "Agent") continue;
    nlohmann::json parameters = b.parameters();
    auto kinds = parameters.find("kinds");
    // A malformed list, or a kind that is not a name, is left to the gold miner's own checks,
    // which name its JSON path: the trim stops there.
    if (kinds == parameters.end() || !kinds->is_array()) continue;
    // At least one kind stays, so that a model that deploys only unread kinds still fails or
    // deploys as the model says.
    while (kinds->size() > 1 && kinds->back().is_string() && !isRead(kinds->back().get<std::string>())) {
      const std::string name = kinds->back().get<std::string>();
      if (std::find(dropped.begin(), dropped.end(), name) == dropped.end())
        dropped.insert(dropped.begin(), name);
      // The per-kind bound of a dropped kind goes with it (the parameters are read strictly).
      auto perKind = parameters.find("max_sensors_per_kind");
      if (perKind != parameters.end() && perKind->is_object()) perKind->erase(name);
      kinds->erase(kinds->size() - 1);
    }
    const framework::ParameterOrigin origin = b.parameterOrigin();
    model.behaviour(b.name()).setParameters(std::move(parameters), origin);
  }
  return dropped;
}

void AlaSwarm::build(const Scene& scene, const AlaSwarmOptions& o) {
  begin(scene, o);
  phases_.runAll();
}

void AlaSwarm::begin(const Scene& scene, const AlaSwarmOptions& o) {
  modelName_ = alaModelName(o.modelFile);
  framework::ModelDescription model = loadAlaModel(o.modelFile);  // model_file.h: ALA's limits too
  skippedKinds_ = trimUnreadKinds(model, o.deployOnly);
  // The stop is polled inside the deployment's step too (every block of 256 agents).
  sim_ =
      std::make_unique<framework::Simulation>(model, framework::SimulationConfig{o.seed, o.threads, o.stop});
  phases_ = framework::PhaseSequence();
  // The options are copied: the phases run later.
  phases_.add(kAlaPhases[0], [this, &scene, o] { castPhase(scene, o); });
  phases_.add(kAlaPhases[1], [this, o] {
    throwIfStopped(o.stop, "building the agents' networks");
    sim_->initialise();
  });
  phases_.add(kAlaPhases[2], [this, o] {
    throwIfStopped(o.stop, "deploying the sensors");
    try {
      if (o.comm)
        stepAgentsOver(*o.comm, *sim_, "Agent");  // split over the ranks (distributed_cast.h)
      else
        sim_->step();
    } catch (const framework::StepInterrupted&) {
      throw Interrupted("deploying the sensors");
    }
  });
}

void AlaSwarm::castPhase(const Scene& scene, const AlaSwarmOptions& o) {
  CastOptions co;
  co.agents = o.agents;
  co.seed = o.seed;
  co.maxCrossings = o.maxCrossings;
  co.maxBounces = o.maxBounces;
  co.stop = o.stop;
  cast_ = o.comm ? castAgentsOver(*o.comm, scene, co) : castAgents(scene, co);
  const std::size_t n = cast_.agents.size();
  castAgentsBytes_ = cast_.agents.capacity() * sizeof(CastAgent);

  sim_->addAgents("Agent", n);
  framework::AgentPopulation& pop = sim_->population("Agent");
  auto position = pop.column<framework::Vec3>("position");
  auto normal = pop.column<framework::Vec3>("normal");
  auto light = pop.column<std::int32_t>("light");
  auto path = pop.column<std::int64_t>("path");
  auto crossings = pop.column<std::int32_t>("crossings");
  auto distance = pop.column<float>("light_distance");
  auto bounces = pop.column<std::int32_t>("bounces");
  for (std::size_t i = 0; i < n; ++i) {
    const CastAgent& a = cast_.agents[i];
    position[i] = a.position;
    normal[i] = a.normal;
    light[i] = a.light;
    path[i] = a.path;
    crossings[i] = a.crossings;
    distance[i] = a.lightDistance;
    bounces[i] = a.bounces;
  }
  // What the gold miner senses, through the model's environment. The scene outlives the
  // swarm (the caller owns it), so the environment holds it without owning it.
  framework::Environment& env = sim_->environment();
  env.setObject<Scene>("scene", std::shared_ptr<const Scene>(&scene, [](const Scene*) {}));
  env.setObject<std::vector<std::uint64_t>>(
      "casts_per_light", std::make_shared<const std::vector<std::uint64_t>>(cast_.castPerLight));
  // Our own index over the agents (the simulation's cached one is rebuilt when it initialises).
  auto agents = std::make_shared<framework::SpatialIndex>();
  agents->build(std::span<const framework::Vec3>(position.data(), n), pop.ids());
  agentIndex_ = agents;
  env.setObject<framework::SpatialIndex>("agent_index", agentIndex_);
  // Proximity sensors count the agents within a radius chosen so that agents spread uniformly
  // over the scene's surfaces read the median of Table 1 (agents cast per light / 100):
  // pi r^2 (stored agents / area) = median.
  const double perCast = env.get<double>("proximity_median_per_cast");
  if (!(perCast > 0))
    throw framework::ModelError(modelName_ +
                                ": environment property 'proximity_median_per_cast' must be > 0");
  double area = surfaceArea(scene);
  double perLight = scene.lights.empty() ? 0.0 : static_cast<double>(cast_.cast) / scene.lights.size();
  double median = perCast * perLight;
  float proximityRadius = n > 0 && area > 0
                              ? static_cast<float>(std::sqrt(median * area / (kPi * static_cast<double>(n))))
                              : 0.0f;
  env.set<float>("proximity_radius", std::min(proximityRadius, kMaxProximityRadius * scene.radius()));
}

}  // namespace lighting
