#pragma once
// What the two integrators that cast agents (ala, ala-path) check before any work and the files
// they read: the agents' memory, the caustic photons' in a scene with mirrors or glass, and the
// model file.

#include <cstdint>
#include <string>
#include <vector>

#include "lighting/render/integrator.h"

namespace lighting {

// Throws (as Integrator::preflight says) when `agents` casts or `photons` caustic photons cannot
// fit, or when the model file is invalid or beyond ALA's limits (model_file.h).
void preflightAgents(const Scene& scene, std::int64_t agents, std::int64_t photons,
                     const std::string& modelFile, const SettingOrigin& origin);
// The model file as a run input, unless the built-in model is used.
std::vector<RunInput> alaModelInputs(const std::string& modelFile);

}  // namespace lighting
