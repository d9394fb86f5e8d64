#include "tests/bench/run.h"

#include <chrono>
#include <stdexcept>

#include "lighting/app/registry.h"
#include "lighting/core/stopwatch.h"

namespace bench {

RunResult runIntegrator(const lighting::Scene& scene, const std::string& name, const Budget& budget,
                        const RunSettings& settings) {
  lighting::RenderOptions o;
  o.width = settings.width;
  o.height = settings.height;
  o.spp = budget.spp;
  o.threads = settings.threads;
  o.seed = settings.seed;
  o.maxDepth = settings.maxDepth > 0 ? settings.maxDepth : scene.defaults.maxDepth;
  o.photons = budget.photons > 0 ? budget.photons : scene.defaults.photons;
  o.agents = budget.agents > 0 ? budget.agents : scene.defaults.agents;
  o.progress = settings.progress;

  RunResult run;
  auto t0 = std::chrono::steady_clock::now();
  std::shared_ptr<lighting::Integrator> integrator = lighting::makeIntegrator(name, scene);
  lighting::RenderResult r = integrator->render(scene, o);
  run.seconds = lighting::secondsSince(t0);
  run.image = std::move(r.image);
  run.stats = std::move(r.stats);
  run.prepareSeconds = run.stats["time"]["prepare_s"].get<double>();
  run.renderSeconds = run.stats["time"]["render_s"].get<double>();
  run.memoryBytes = run.stats["memory"]["total_bytes"].get<std::uint64_t>();
  run.budget = {{"spp", o.spp}};
  if (name == "pm" || name == "ala") run.budget["photons"] = o.photons;
  if (name == "ala") run.budget["agents"] = o.agents;
  if (settings.keepIntegrator) run.integrator = std::move(integrator);
  return run;
}

std::int64_t sceneCount(const lighting::Scene& scene, const std::string& integrator,
                        const std::string& count) {
  if (count == "photons") return scene.defaults.photons;
  if (count == "agents") return scene.defaults.agents;
  throw std::invalid_argument("no count '" + count + "' for " + integrator);
}

std::string describeBudget(const std::string& integrator, const nlohmann::json& budget) {
  std::string s = integrator;
  if (budget.contains("agents")) s += " " + std::to_string(budget["agents"].get<std::int64_t>()) + " agents";
  if (integrator == "pm" && budget.contains("photons"))
    s += " " + std::to_string(budget["photons"].get<std::int64_t>()) + " photons";
  return s + " " + std::to_string(budget["spp"].get<int>()) + " spp";
}

}  // namespace bench
