#pragma once
// The gold miner (paper 4.3, Algorithm 1) as the framework behaviour "ala.gold_miner", and
// the world it senses (the scene and the cast agents, which the framework never sees).
//
// Algorithm 1 as printed starts with gamma = 0 and loops while gamma > 0, so it never deploys
// a sensor. Our reading, for each sensor kind in `kinds` order:
//
//   gamma = gamma0 (> 0); distance = start_distance; sum = 0; attempts = 0
//   while gamma > 0 and attempts < max_sensors_per_kind and sensors < max_sensors:
//     attempts += 1; distance += epsilon; direction = random tangent
//     if the sensor cannot be placed there (placeSensor):  gamma -= cost; continue
//     sigma = min(sigma_max, |value - median| / median)     (coefficient of interest)
//     sum += sigma
//     gamma += sigma - sum / 10 - cost                      (Alg. 1, plus a cost per sensor:
//                                                            the "great number of sensors"
//                                                            discouragement of 4.3)
//
// Termination is certain: every iteration raises `attempts`, bounded by max_sensors_per_kind;
// the total is bounded by max_sensors. An uninteresting kind (sigma ~ 0) stops after about
// gamma0 / cost sensors; an interesting one deploys up to the bound. The median of the
// irradiance sensor is, in Table 1, a distance (the oracle uses it); for its coefficient of
// interest we use the mean of the agent's earlier irradiance readings (so an irradiance
// gradient stimulates, as 4.3 lists). Guard: a median <= 1e-12 gives sigma = sigma_max when the
// value is not also ~0, else 0. Distances are in scene radii. Every parameter is required and
// read strictly from the model file (lighting/ala/ala_model.json).

#include <memory>
#include <vector>

#include "framework/graph/spatial_index.h"
#include "framework/model/behaviour_registry.h"
#include "lighting/scene/scene.h"

namespace lighting {

// What the deployment senses and where it leaves what a float sensor value cannot hold.
struct AlaWorld {
  const Scene* scene = nullptr;
  std::shared_ptr<framework::SpatialIndex> agents;  // positions of all cast agents
  std::vector<std::uint64_t> castPerLight;
  float proximityRadius = 0;  // world units (see AlaSwarm: uniform density reads the median)

  // Set by the gold miner's factory from its parameters.
  int maxPerKind = 0;
  int penumbraSamples = 0;
  double proximityPerCast = 0.01;

  // Side tables, slot = agent index * maxPerKind + ordinal of the sensor within its kind
  // (sensors of one agent and kind are stored in the order they were added).
  std::vector<Rgb> irradianceIndirect;        // one-bounce indirect irradiance of each irradiance sensor
  std::vector<Vec3> irradianceNormal;         // its surface normal
  std::vector<std::uint8_t> penumbraBlocked;  // light samples of a penumbra sensor that met a surface
  void resize(std::size_t agentCount);
  std::size_t slot(std::size_t agent, int ordinal) const {
    return agent * static_cast<std::size_t>(maxPerKind) + static_cast<std::size_t>(ordinal);
  }
};

// Registers "ala.gold_miner" bound to `world` (which must outlive the simulation).
void registerAlaBehaviours(framework::BehaviourRegistry& registry, std::shared_ptr<AlaWorld> world);

// The coefficient of interest sigma = |value - median| / median, guarded, at most sigmaMax.
float coefficientOfInterest(float value, float median, float sigmaMax);

}  // namespace lighting
