#pragma once
// The integrators the program knows, by name ("path", "pm", "ala", "bdpt", "vcm"), and the scene loading that
// checks their settings. This is the top of the layering: it is the one place that knows every
// integrator, so that none of them, and no lower layer, includes another.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/core/strict_json.h"
#include "lighting/render/integrator.h"
#include "lighting/scene/scene.h"

namespace lighting {

// Integrators by name, each created from its settings (every parameter, counts included), read
// strictly: an unknown key or a bad value throws InputError at its path. Throws
// std::invalid_argument for an unknown name, listing the known ones.
//   settings alone: e.g. makeIntegrator("pm", {{"photons", 50000}}); errors name "settings: pm".
std::unique_ptr<Integrator> makeIntegrator(const std::string& name,
                                           const nlohmann::json& settings = nlohmann::json::object());
//   from a scene: its "render.<name>" object, the scene-wide counts (render.photons and
//   render.agents, for the integrators that take them) where that object has none, then
//   `overrides` (the command line's --photons, --agents), which must name count settings the
//   integrator takes (else std::invalid_argument), then `extra`: settings a program sets for its
//   own use (not the user's), any the integrator reads.
std::unique_ptr<Integrator> makeIntegrator(const std::string& name, const Scene& scene,
                                           const nlohmann::json& overrides = nlohmann::json::object(),
                                           const nlohmann::json& extra = nlohmann::json::object());
// Where each setting of `integrator` (created as above, from `scene` and `overrides`) was
// given, for Integrator::preflight's messages: "--photons 2000000000" (an override),
// "scene.json: render.ala.photons = 2000000000", "scene.json: render.photons = ...", or "the
// default ala setting agents = 50000".
SettingOrigin settingOrigins(const Integrator& integrator, const Scene& scene,
                             const nlohmann::json& overrides = nlohmann::json::object());
// The count settings an integrator takes: {"photons"} for pm, {"agents", "photons"} for ala.
std::vector<std::string> integratorCounts(const std::string& name);
std::string knownIntegrators();  // "path, pm, ala, bdpt, vcm"
const std::vector<std::string>& integratorNames();
// Checks a scene's "render.<name>" settings object strictly; throws InputError at its path.
void validateIntegratorSettings(const std::string& name, const framework::json::Node& settings);

// The schema of the scene's "render" object: every integrator above and its settings check.
const RenderSettingsSchema& renderSettingsSchema();
// Scene::load with that schema: what the program, the benchmarks and the tests load scenes with.
std::unique_ptr<Scene> loadScene(const std::string& path);
// Scene::fromText with that schema (a scene given as JSON text, named `name` in errors).
std::unique_ptr<Scene> loadSceneFromText(const std::string& text, const std::string& name,
                                         const std::string& baseDir);

// The overrides of an integrator's count settings (--photons, --agents: absent when not given)
// as the settings object makeIntegrator takes; throws std::runtime_error "--photons: the path
// integrator traces no photons" (or "--agents: ... casts no agents") for a count it does not take.
nlohmann::json countOverrides(const std::string& name, std::optional<std::int64_t> photons,
                              std::optional<std::int64_t> agents);

}  // namespace lighting
