#include "bench/run.h"

#include <chrono>
#include <stdexcept>

#include "lighting/ala/ala_integrator.h"
#include "lighting/app/registry.h"
#include "lighting/app/render_setup.h"
#include "lighting/core/stopwatch.h"
#include "lighting/integrators/vcm/vcm_integrator.h"

namespace bench {

namespace {
lighting::RenderOptions runOptions(const lighting::Scene& scene, const Budget& budget,
                                   const RunSettings& settings) {
  lighting::RenderOverrides overrides;
  overrides.width = settings.width;
  overrides.height = settings.height;
  overrides.spp = budget.spp;
  if (settings.maxDepth > 0) overrides.maxDepth = settings.maxDepth;
  overrides.seed = settings.seed;
  overrides.threads = settings.threads;
  overrides.progress = settings.progress;
  overrides.crop = settings.crop;
  overrides.sceneCrop = false;
  return lighting::renderOptions(scene, overrides);
}

// Counts are integrator settings: the budget's override the scene's where it sets them.
nlohmann::json budgetCounts(const std::string& name, const Budget& budget) {
  nlohmann::json counts = nlohmann::json::object();
  for (const std::string& count : lighting::integratorCounts(name)) {
    std::int64_t n = count == "photons" ? budget.photons : count == "agents" ? budget.agents : 0;
    if (n > 0) counts[count] = n;
  }
  return counts;
}
}  // namespace

RunResult runIntegrator(const lighting::Scene& scene, const std::string& name, const Budget& budget,
                        const RunSettings& settings) {
  const lighting::RenderOptions o = runOptions(scene, budget, settings);
  RunResult run;
  auto t0 = std::chrono::steady_clock::now();
  std::shared_ptr<lighting::Integrator> integrator =
      lighting::makeIntegrator(name, scene, budgetCounts(name, budget), settings.extra);
  // A kept ALA integrator keeps its swarm too (the LUDD figures read the agents).
  if (auto* ala = dynamic_cast<lighting::AlaIntegrator*>(integrator.get()); ala && settings.keepIntegrator)
    ala->keepSwarm(true);
  lighting::RenderResult r = integrator->render(scene, o);
  run.seconds = lighting::secondsSince(t0);
  run.image = std::move(r.image);
  run.stats = std::move(r.stats);
  run.prepareSeconds = run.stats["time"]["prepare_s"].get<double>();
  run.renderSeconds = run.stats["time"]["render_s"].get<double>();
  run.memoryBytes = run.stats["memory"]["total_bytes"].get<std::uint64_t>();
  run.budget = {{"spp", o.spp}};
  for (const std::string& count : lighting::integratorCounts(name))
    run.budget[count] = run.stats["settings"][count];
  if (settings.keepIntegrator) run.integrator = std::move(integrator);
  return run;
}

WindowsResult runWindows(const lighting::Scene& scene, const std::string& name, const Budget& budget,
                         const RunSettings& settings, const std::vector<lighting::PixelRect>& windows) {
  const lighting::RenderOptions o = runOptions(scene, budget, settings);
  auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<lighting::Integrator> integrator =
      lighting::makeIntegrator(name, scene, budgetCounts(name, budget), settings.extra);
  auto* bidir = dynamic_cast<lighting::BidirIntegrator*>(integrator.get());
  if (!bidir) throw std::invalid_argument("windows rendered at once: " + name + " is not bdpt or vcm");
  std::vector<lighting::RenderResult> results = bidir->renderWindows(scene, o, windows);
  WindowsResult out;
  out.seconds = lighting::secondsSince(t0);
  for (lighting::RenderResult& r : results) out.images.push_back(std::move(r.image));
  out.stats = std::move(results.front().stats);
  return out;
}

std::int64_t sceneCount(const lighting::Scene& scene, const std::string& integrator,
                        const std::string& count) {
  const nlohmann::json settings = lighting::makeIntegrator(integrator, scene)->settings();
  if (!settings.contains(count)) throw std::invalid_argument("no count '" + count + "' for " + integrator);
  return settings[count].get<std::int64_t>();
}

std::string describeBudget(const std::string& integrator, const nlohmann::json& budget) {
  std::string s = integrator;
  if (budget.contains("agents")) s += " " + std::to_string(budget["agents"].get<std::int64_t>()) + " agents";
  if (budget.contains("photons"))
    s += " " + std::to_string(budget["photons"].get<std::int64_t>()) + " photons";
  return s + " " + std::to_string(budget["spp"].get<int>()) + " spp";
}

}  // namespace bench
