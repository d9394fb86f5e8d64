#pragma once
// The integrators the program knows, by name ("path", "pm", "ala"), and the scene loading that
// checks their settings. This is the top of the layering: it is the one place that knows every
// integrator, so that none of them, and no lower layer, includes another.

#include <memory>
#include <string>
#include <vector>

#include "framework/core/strict_json.h"
#include "lighting/render/integrator.h"
#include "lighting/scene/scene.h"

namespace lighting {

// Integrators by name. Throws std::invalid_argument listing the known names. With a scene,
// the integrator takes its settings from the scene's "render.<name>" object, if there is one.
std::unique_ptr<Integrator> makeIntegrator(const std::string& name);
std::unique_ptr<Integrator> makeIntegrator(const std::string& name, const Scene& scene);
std::string knownIntegrators();  // "path, pm, ala"
const std::vector<std::string>& integratorNames();
// Checks a scene's "render.<name>" settings object strictly; throws InputError at its path.
void validateIntegratorSettings(const std::string& name, const framework::json::Node& settings);

// The schema of the scene's "render" object: every integrator above and its settings check.
const RenderSettingsSchema& renderSettingsSchema();
// Scene::load with that schema: what the program, the benchmarks and the tests load scenes with.
std::unique_ptr<Scene> loadScene(const std::string& path);

}  // namespace lighting
