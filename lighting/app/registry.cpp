// The integrators `ala render --integrator NAME` knows, and their scene settings.
#include <functional>
#include <stdexcept>

#include "lighting/ala/ala_integrator.h"
#include "lighting/integrators/path/path_tracer.h"
#include "lighting/integrators/pm/photon_mapper.h"
#include "lighting/app/registry.h"

namespace lighting {

namespace {
using framework::json::Node;

struct Entry {
  std::string name;
  // Builds the integrator from its settings object, or from defaults when `settings` is null.
  std::function<std::unique_ptr<Integrator>(const Node* settings)> make;
};

const std::vector<Entry>& registry() {
  static const std::vector<Entry> entries = {
      {"path",
       [](const Node* settings) -> std::unique_ptr<Integrator> {
         // The path tracer's only parameters (spp, max_depth, seed) live in "render" itself.
         if (settings && !settings->keys().empty())
           settings->at(settings->keys().front())
               .fail("unknown key (the path tracer has no settings of its own)");
         return std::make_unique<PathTracer>();
       }},
      {"pm",
       [](const Node* settings) -> std::unique_ptr<Integrator> {
         return std::make_unique<PhotonMapper>(settings ? PmSettings::fromJson(*settings) : PmSettings{});
       }},
      {"ala",
       [](const Node* settings) -> std::unique_ptr<Integrator> {
         if (settings && !settings->keys().empty())
           settings->at(settings->keys().front())
               .fail("unknown key (the ALA model is tuned in lighting/ala/ala_model.json)");
         return std::make_unique<AlaIntegrator>();
       }},
  };
  return entries;
}

const Entry& find(const std::string& name) {
  for (const Entry& e : registry())
    if (e.name == name) return e;
  throw std::invalid_argument("unknown integrator '" + name + "' (known: " + knownIntegrators() + ")");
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

std::unique_ptr<Integrator> makeIntegrator(const std::string& name) { return find(name).make(nullptr); }

std::unique_ptr<Integrator> makeIntegrator(const std::string& name, const Scene& scene) {
  const Entry& entry = find(name);
  auto it = scene.defaults.integratorSettings.find(name);
  if (it == scene.defaults.integratorSettings.end()) return entry.make(nullptr);
  auto doc = framework::json::Document::fromValue(it->second, scene.sourceFile, "render." + name);
  Node root = doc.root();
  auto integrator = entry.make(&root);
  doc.requireAllRead();
  return integrator;
}

void validateIntegratorSettings(const std::string& name, const Node& settings) {
  if (!settings.isObject()) settings.fail("expected an object of " + name + " settings");
  find(name).make(&settings);
}

const RenderSettingsSchema& renderSettingsSchema() {
  static const RenderSettingsSchema schema{integratorNames(), validateIntegratorSettings};
  return schema;
}

std::unique_ptr<Scene> loadScene(const std::string& path) { return Scene::load(path, renderSettingsSchema()); }

}  // namespace lighting
