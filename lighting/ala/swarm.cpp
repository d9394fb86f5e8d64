#include "lighting/ala/swarm.h"
#include "lighting/core/stopwatch.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "framework/io/model_json.h"
#include "lighting/ala/sensors.h"
#include "lighting/ala/vec_bridge.h"

namespace lighting {

std::string defaultAlaModelFile() {
  if (const char* env = std::getenv("ALA_MODEL_FILE")) return env;
  return ALA_DEFAULT_MODEL_FILE;  // lighting/CMakeLists.txt
}

void AlaSwarm::build(const Scene& scene, const AlaSwarmOptions& o) {
  auto t0 = std::chrono::steady_clock::now();
  CastOptions co;
  co.agents = o.agents;
  co.seed = o.seed;
  co.maxCrossings = o.maxCrossings;
  cast_ = castAgents(scene, co);
  const std::size_t n = cast_.agents.size();

  world_ = std::make_shared<AlaWorld>();
  world_->scene = &scene;
  world_->castPerLight = cast_.castPerLight;
  framework::BehaviourRegistry registry;
  registerAlaBehaviours(registry, world_);
  framework::ModelDescription model =
      framework::loadModelFile(o.modelFile.empty() ? defaultAlaModelFile() : o.modelFile, registry);
  sim_ = std::make_unique<framework::Simulation>(model, framework::SimulationConfig{o.seed, o.threads});
  sim_->addAgents("Agent", n);
  framework::AgentPopulation& pop = sim_->population("Agent");
  auto position = pop.column<framework::Vec3>("position");
  auto normal = pop.column<framework::Vec3>("normal");
  auto light = pop.column<std::int32_t>("light");
  auto path = pop.column<std::int64_t>("path");
  auto crossings = pop.column<std::int32_t>("crossings");
  auto distance = pop.column<float>("light_distance");
  for (std::size_t i = 0; i < n; ++i) {
    const CastAgent& a = cast_.agents[i];
    position[i] = toFramework(a.position);
    normal[i] = toFramework(a.normal);
    light[i] = a.light;
    path[i] = a.path;
    crossings[i] = a.crossings;
    distance[i] = a.lightDistance;
  }
  // Our own index over the agents (the simulation's cached one is rebuilt when it initialises).
  world_->agents = std::make_shared<framework::SpatialIndex>();
  world_->agents->build(std::span<const framework::Vec3>(position.data(), n), pop.ids());
  // Proximity sensors count the agents within a radius chosen so that agents spread uniformly
  // over the scene's surfaces read the median of Table 1 (agents cast per light / 100):
  // pi r^2 (stored agents / area) = median.
  double area = surfaceArea(scene);
  double perLight = scene.lights.empty() ? 0.0 : static_cast<double>(cast_.cast) / scene.lights.size();
  double median = world_->proximityPerCast * perLight;
  world_->proximityRadius =
      n > 0 && area > 0 ? static_cast<float>(std::sqrt(median * area / (kPi * static_cast<double>(n))))
                        : 0.0f;
  world_->proximityRadius = std::min(world_->proximityRadius, 0.25f * scene.radius());
  world_->resize(n);
  castSeconds_ = secondsSince(t0);

  auto t1 = std::chrono::steady_clock::now();
  sim_->initialise();
  networkSeconds_ = secondsSince(t1);

  auto t2 = std::chrono::steady_clock::now();
  sim_->step();
  deploySeconds_ = secondsSince(t2);
}

void AlaSwarm::releaseSideTables() {
  world_->irradianceIndirect = {};
  world_->irradianceNormal = {};
  world_->penumbraBlocked = {};
}

}  // namespace lighting
