// The integrators `ala render --integrator NAME` knows, their settings, and scene loading.
#include "lighting/app/registry.h"

#include <algorithm>
#include <functional>
#include <stdexcept>

#include "lighting/ala/ala_integrator.h"
#include "lighting/ala/ala_path_integrator.h"
#include "lighting/integrators/bdpt/bdpt_integrator.h"
#include "lighting/integrators/path/path_tracer.h"
#include "lighting/integrators/pm/photon_mapper.h"
#include "lighting/integrators/vcm/vcm_integrator.h"

namespace lighting {

namespace {
using framework::json::Node;

struct Entry {
  std::string name;
  // The count settings it takes, which the scene's render.photons / render.agents default.
  std::vector<std::string> counts;
  // Creates the integrator from its settings object, reading every key it knows (strictly).
  std::function<std::unique_ptr<Integrator>(const Node& settings)> create;
};

const std::vector<Entry>& registry() {
  static const std::vector<Entry> entries = {
      {"path",
       {},
       [](const Node& settings) -> std::unique_ptr<Integrator> {
         // The path tracer's only parameters (spp, max_depth, seed) live in "render" itself.
         if (!settings.keys().empty())
           settings.at(settings.keys().front())
               .fail("unknown key (the path tracer has no settings of its own)");
         return std::make_unique<PathTracer>();
       }},
      {"pm",
       {"photons"},
       [](const Node& settings) -> std::unique_ptr<Integrator> {
         return std::make_unique<PhotonMapper>(PmSettings::fromJson(settings));
       }},
      {"ala",
       {"agents", "photons"},
       [](const Node& settings) -> std::unique_ptr<Integrator> {
         return std::make_unique<AlaIntegrator>(AlaSettings::fromJson(settings));
       }},
      {"ala-path",
       {"agents", "photons"},
       [](const Node& settings) -> std::unique_ptr<Integrator> {
         return std::make_unique<AlaPathIntegrator>(AlaPathSettings::fromJson(settings));
       }},
      {"bdpt",
       {},
       [](const Node& settings) -> std::unique_ptr<Integrator> {
         return std::make_unique<BdptIntegrator>(BidirSettings::fromJson(settings, false));
       }},
      {"vcm",
       {},
       [](const Node& settings) -> std::unique_ptr<Integrator> {
         return std::make_unique<VcmIntegrator>(BidirSettings::fromJson(settings, true));
       }},
  };
  return entries;
}

const Entry& find(const std::string& name) {
  for (const Entry& e : registry())
    if (e.name == name) return e;
  throw std::invalid_argument("unknown integrator '" + name + "' (known: " + knownIntegrators() + ")");
}

std::unique_ptr<Integrator> create(const Entry& entry, const nlohmann::json& settings,
                                   const std::string& file, const std::string& path) {
  auto doc = framework::json::Document::fromValue(settings, file, path);
  Node root = doc.root();
  if (!root.isObject()) root.fail("expected an object of " + entry.name + " settings");
  auto integrator = entry.create(root);
  doc.requireAllRead();
  return integrator;
}
}  // namespace

const std::vector<std::string>& integratorNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Entry& e : registry()) n.push_back(e.name);
    return n;
  }();
  return names;
}

std::string knownIntegrators() {
  std::string s;
  for (const std::string& n : integratorNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::unique_ptr<Integrator> makeIntegrator(const std::string& name, const nlohmann::json& settings) {
  return create(find(name), settings.is_null() ? nlohmann::json::object() : settings, "settings", name);
}

std::unique_ptr<Integrator> makeIntegrator(const std::string& name, const Scene& scene,
                                           const nlohmann::json& overrides, const nlohmann::json& extra) {
  const Entry& entry = find(name);
  nlohmann::json settings = nlohmann::json::object();
  auto it = scene.defaults.integratorSettings.find(name);
  if (it != scene.defaults.integratorSettings.end()) settings = it->second;
  // The scene-wide counts (render.photons, render.agents) default the integrator's own.
  auto takes = [&](const std::string& key) {
    return std::find(entry.counts.begin(), entry.counts.end(), key) != entry.counts.end();
  };
  if (takes("photons") && scene.defaults.photons && !settings.contains("photons"))
    settings["photons"] = *scene.defaults.photons;
  if (takes("agents") && scene.defaults.agents && !settings.contains("agents"))
    settings["agents"] = *scene.defaults.agents;
  if (!overrides.is_null())
    for (const auto& [key, value] : overrides.items()) {
      if (!takes(key))
        throw std::invalid_argument("the " + name + " integrator has no '" + key + "' setting" +
                                    (entry.counts.empty() ? "" : " (it takes: " + [&] {
                                      std::string s;
                                      for (const auto& c : entry.counts) s += (s.empty() ? "" : ", ") + c;
                                      return s;
                                    }() + ")"));
      settings[key] = value;
    }
  if (extra.is_object())
    for (const auto& [key, value] : extra.items()) settings[key] = value;
  return create(entry, settings, scene.sourceFile, "render." + name);
}

SettingOrigin settingOrigins(const Integrator& integrator, const Scene& scene,
                             const nlohmann::json& overrides) {
  const std::string name = integrator.name();
  const nlohmann::json values = integrator.settings();
  nlohmann::json own = nlohmann::json::object();
  auto it = scene.defaults.integratorSettings.find(name);
  if (it != scene.defaults.integratorSettings.end()) own = it->second;
  const bool photons = scene.defaults.photons.has_value(), agents = scene.defaults.agents.has_value();
  const std::string file = scene.sourceFile;
  return [=](const std::string& key) {
    const std::string value = values.contains(key) ? values[key].dump() : "?";
    if (overrides.is_object() && overrides.contains(key)) return "--" + key + " " + value;
    if (own.is_object() && own.contains(key)) return file + ": render." + name + "." + key + " = " + value;
    if ((key == "photons" && photons) || (key == "agents" && agents))
      return file + ": render." + key + " = " + value;
    return "the default " + name + " setting " + key + " = " + value;
  };
}

std::vector<std::string> integratorCounts(const std::string& name) { return find(name).counts; }

void validateIntegratorSettings(const std::string& name, const Node& settings) {
  if (!settings.isObject()) settings.fail("expected an object of " + name + " settings");
  find(name).create(settings);
}

const RenderSettingsSchema& renderSettingsSchema() {
  static const RenderSettingsSchema schema{integratorNames(), validateIntegratorSettings};
  return schema;
}

std::unique_ptr<Scene> loadScene(const std::string& path) {
  return Scene::load(path, renderSettingsSchema());
}

std::unique_ptr<Scene> loadSceneFromText(const std::string& text, const std::string& name,
                                         const std::string& baseDir) {
  return Scene::fromText(text, name, baseDir, renderSettingsSchema());
}

nlohmann::json countOverrides(const std::string& name, std::optional<std::int64_t> photons,
                              std::optional<std::int64_t> agents) {
  const std::vector<std::string> counts = integratorCounts(name);
  auto takes = [&](const char* key) { return std::find(counts.begin(), counts.end(), key) != counts.end(); };
  nlohmann::json overrides = nlohmann::json::object();
  if (photons) {
    if (!takes("photons"))
      throw std::runtime_error("--photons: the " + name + " integrator traces no photons");
    overrides["photons"] = *photons;
  }
  if (agents) {
    if (!takes("agents")) throw std::runtime_error("--agents: the " + name + " integrator casts no agents");
    overrides["agents"] = *agents;
  }
  return overrides;
}

}  // namespace lighting
