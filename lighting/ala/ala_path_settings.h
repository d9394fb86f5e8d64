#pragma once
// Every parameter of `--integrator ala-path` (ala_path_integrator.h), with its default: the
// agents cast before the first pixel (`--agents`, or the scene's render.agents), the model file
// and the casting depth (as under render.ala), the guide field (guide_field.h), the guided
// share of directions, the roulette and the light selection. The scene's "render.ala-path"
// object sets any of them by its snake_case name, read strictly (fromJson); toJson writes them
// all (the stats' "settings").

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

#include "lighting/ala/ala_settings.h"
#include "lighting/ala/choices.h"
#include "lighting/ala/guide_field.h"

namespace framework::json {
class Node;
}

namespace lighting {

inline constexpr Choices<GuideSource, 2> kGuideSources{{"trace", "agents"}};

// How a path is ended or split (ala_path_integrator.h).
enum class GuidedRoulette {
  Adjoint,     // "adjoint": by the expected contribution the sensors give, against the pixel's
  Throughput,  // "throughput": as the path tracer, by the path's throughput from its fourth vertex
};
inline constexpr Choices<GuidedRoulette, 2> kGuidedRoulettes{{"adjoint", "throughput"}};

// How the light of a next-event estimate is chosen.
enum class GuidedLightSelection {
  Agents,  // "agents": by the direct agents' flux from each light near the point (guide_field.h)
  Power,   // "power": by the lights' power, as the path tracer
};
inline constexpr Choices<GuidedLightSelection, 2> kGuidedLightSelections{{"agents", "power"}};

// Where a site's irradiance (the roulette's expected contributions) comes from (guide_field.h).
enum class GuideIrradiance {
  Agents,   // "agents": the cast agents' flux density (the cast alone: no network, no sensors)
  Sensors,  // "sensors": the irradiance sensors the agents deploy, their transport solved
};
inline constexpr Choices<GuideIrradiance, 2> kGuideIrradiances{{"agents", "sensors"}};

struct AlaPathSettings {
  std::int64_t agents = kDefaultAlaAgents;  // agent rays cast from the lights
  // Photons emitted for the caustic guide (scenes with mirrors or glass; the scene's
  // render.photons or --photons set it, as for ala's caustic map).
  std::int64_t photons = 200000;
  std::string modelFile;  // empty: $ALA_MODEL_FILE if set, else the built-in model
  int maxCrossings = kMaxCrossings;
  int maxBounces = kMaxAgentBounces;
  // The share of directions drawn from the guide at a diffuse vertex that has one (the rest from
  // the BSDF): the one-sample mixture's selection probability.
  float guideShare = 0.5f;
  // The share of directions drawn from a site's caustic lobes where it has them (guide_field.h);
  // guide_share applies to the rest.
  float causticShare = 0.3f;
  GuideFieldSettings guide;
  // The camera's points that make sites where no agent landed: one path per stride x stride
  // pixels of the film, its first `cameraVertices` diffuse vertices (ala_path_integrator.cpp).
  int cameraStride = 4;
  int cameraVertices = 3;
  GuidedRoulette roulette = GuidedRoulette::Adjoint;
  // The weight window of the adjoint roulette: a path whose expected contribution is below
  // 1 / window of the pixel's estimate plays roulette, above `window` times it is split.
  float rouletteWindow = 6.0f;
  // The lowest survival probability of the adjoint roulette: a path far below the pixel's estimate
  // survives with its ratio to it, but never less than this, so that a survivor's weight grows at
  // most 1 / this (where a site's irradiance is underestimated, a larger weight is a firefly).
  float rouletteMinSurvival = 0.4f;
  int maxSplit = 2;  // at most this many paths from one vertex
  // The share of the agents cast a second time, with an emission guided towards where the
  // camera sees (0: one cast; "irradiance": "agents" only).
  float guidedCast = 0.0f;
  GuidedLightSelection lightSelection = GuidedLightSelection::Agents;
  GuideIrradiance irradiance = GuideIrradiance::Agents;
  // With "irradiance": "sensors", the sensors' transport (solve) and lookup settings, as under
  // render.ala.
  AlaOracleSettings oracle;

  static AlaPathSettings fromJson(const framework::json::Node& object);
  nlohmann::json toJson() const;
};

}  // namespace lighting
