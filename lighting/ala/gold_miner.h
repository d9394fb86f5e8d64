#pragma once
// The gold miner (paper 4.3, Algorithm 1) as the framework behaviour "ala.gold_miner"; what it
// senses (the scene, the cast agents) comes through the model's environment.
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

#include <cstdint>
#include <vector>

#include "framework/model/behaviour_registry.h"

namespace lighting {

// Registers "ala.gold_miner". It reads the model's environment (lighting/ala/ala_model.json):
// objects `scene` (lighting::Scene), `agent_index` (framework::SpatialIndex over every cast
// agent), `casts_per_light` (std::vector<std::uint64_t>), properties `proximity_radius`
// (float, world units) and `proximity_median_per_cast` (double); and it writes the sensor
// fields: every kind's `value`, irradiance `indirect` (RGB) and `normal`, penumbra `blocked`
// and `samples` (light samples that met a surface, of how many).
void registerAlaBehaviours(framework::BehaviourRegistry& registry);

// The coefficient of interest sigma = |value - median| / median, guarded, at most sigmaMax.
float coefficientOfInterest(float value, float median, float sigmaMax);

}  // namespace lighting
