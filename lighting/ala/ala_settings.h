#pragma once
// Every parameter of `--integrator ala` that is not in the model file, with its default: the
// agent and caustic-photon counts (`--agents`, `--photons`, or the scene's render.agents and
// render.photons), the model file, the casting depth, direct lighting and the oracles. The
// scene's "render.ala" object sets any of them by its snake_case name, read strictly
// (fromJson); toJson writes them all (the stats' "settings"). The agents' own behaviour (the
// gold miner's parameters, the sensor kinds, the networks) is tuned in the model file.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

#include "lighting/ala/casting.h"
#include "lighting/ala/choices.h"
#include "lighting/ala/oracle_settings.h"
#include "lighting/photon/gather_settings.h"

namespace framework::json {
class Node;
}

namespace lighting {

// Agent rays cast from the lights by default: the paper's 50,000.
inline constexpr std::int64_t kDefaultAlaAgents = 50000;

// How the irradiance question is answered (irradiance_oracle.h).
enum class IrradianceMode {
  Cache,    // "cache": the sensors feed a final gather and an irradiance cache
  Sensors,  // "sensors": the paper's rule, the sensors blended or a gather
};
inline constexpr Choices<IrradianceMode, 2> kIrradianceModes{{"cache", "sensors"}};

// What becomes of the sensor kinds no oracle reads.
enum class UnreadSensors {
  Skip,    // "skip": not deployed when they come after every kind the oracles read
  Deploy,  // "deploy": the model's whole deployment
};
inline constexpr Choices<UnreadSensors, 2> kUnreadSensors{{"skip", "deploy"}};

struct AlaSettings {
  std::int64_t agents = kDefaultAlaAgents;  // agent rays cast from the lights
  std::int64_t photons = 200000;            // photons of the caustic map (scenes with mirrors or glass)
  std::string modelFile;                    // empty: $ALA_MODEL_FILE if set, else the built-in model
  int maxCrossings = kMaxCrossings;         // surfaces one agent ray is followed through (casting.h)
  int maxBounces = kMaxAgentBounces;        // reflections of an agent, as a photon (casting.h; 0: none)
  int directSamples = 2;                    // light samples per camera hit and per sample
  bool shadowOracle = true;                 // off: trace every shadow ray (tests)
  // Keep the framework's simulation (agents, sensor store, graphs, mailboxes) after the
  // oracles are built. Off (default): it is freed before the pixel loop, since the oracles
  // hold everything rendering reads; tools that read the agents afterwards turn it on.
  bool keepSwarm = false;
  // The oracles' settings, with the sensors' refinement (JSON "refinement": "solve", their light
  // exchange solved over the links of one gather each, or "passes", refinement passes and a
  // geometric tail) and the direct light where a render-time gather ray lands ("source_direct":
  // "sample", one light sample, its shadow ray traced or asked as sourceShadowOracle says, or
  // "sensors", the sensors' direct values blended).
  AlaOracleSettings oracle;
  // How the irradiance question is answered (irradiance_oracle.h; JSON "irradiance"): "cache" (the
  // sensors feed a final gather and an irradiance cache) or "sensors" (the paper's rule).
  IrradianceMode irradianceMode = IrradianceMode::Cache;
  // Does the shadow ray of the light sample where a render-time gather ray lands
  // (SourceDirect::Sample) ask the agents' shadow oracle (true) or is it traced (false, the
  // default)? A gather ray's landing point is a new point each time, and there the
  // oracle's vote (the nearest agent's kd-tree search and its ~16 voters) cost more than the
  // shadow ray it saves: the Cornell box's cache records took 0.159 s traced against 0.225 s
  // asked (medians of 5, 128x128, 25,000 casts; docs/ala.md). The camera hits still ask it.
  bool sourceShadowOracle = false;
  // Sensor kinds that no oracle reads (the built-in model's geometry and proximity sensors,
  // which only steer their own deployment): "skip" (not deployed when they come after every
  // kind the oracles read, AlaSwarmOptions::deployOnly; the image is the same) or "deploy" (the
  // model's whole deployment, as `ala simulate` runs it).
  UnreadSensors unreadSensors = UnreadSensors::Skip;
  // The final gather and the cache of the "cache" mode (keys as under render.pm): 8 x 24 strata
  // of one ray each, and 84 extra rays that the reflected agents' flux steers, as pm's global
  // photons steer its own (AlaOracleSettings::guideAgents). pm's 6 x 18 strata lost to 8 x 24
  // in the room lit through a doorway, guide or not (docs/ala.md, "The gather's guide").
  // Below 8 samples per pixel a record gathers 6 x 18 strata (fullGatherSpp): at 512x512 at the
  // ladders' 1- to 4-spp rungs that cut the cache's time by about a quarter for 0-11% more error
  // where it was judged (docs/ala.md, "The gather's guide").
  GatherCacheSettings gather = [] {
    GatherCacheSettings g;
    g.gatherTheta = 8;
    g.gatherPhi = 24;
    g.fullGatherSpp = 8;
    return g;
  }();

  static AlaSettings fromJson(const framework::json::Node& object);
  nlohmann::json toJson() const;
};

}  // namespace lighting
