#include "lighting/app/registry.h"
#include "tests/bench/equal_time.h"

#include <algorithm>
#include <chrono>

namespace bench {

lighting::RenderOptions benchOptions(const lighting::Scene& scene, int width, int height, int spp,
                                     int threads) {
  lighting::RenderOptions o;
  o.width = width;
  o.height = height;
  o.spp = spp;
  o.threads = threads;
  o.seed = 1;
  o.maxDepth = scene.defaults.maxDepth;
  return o;
}

nlohmann::json countOverrides(const std::string& integrator, std::int64_t photons, std::int64_t agents) {
  nlohmann::json o = nlohmann::json::object();
  const std::vector<std::string> counts = lighting::integratorCounts(integrator);
  auto takes = [&](const char* key) { return std::find(counts.begin(), counts.end(), key) != counts.end(); };
  if (photons > 0 && takes("photons")) o["photons"] = photons;
  if (agents > 0 && takes("agents")) o["agents"] = agents;
  return o;
}

PathRun pathAtEqualTime(const lighting::Scene& scene, lighting::RenderOptions o, double budget) {
  PathRun run;
  run.image = lighting::Image(o.width, o.height);
  std::vector<double> sum(run.image.pixels.size() * 3, 0.0);
  auto integrator = lighting::makeIntegrator("path");
  auto t0 = std::chrono::steady_clock::now();
  double perSample = 0;
  for (int pass = 0;; ++pass) {
    double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double remaining = budget - elapsed;
    if (pass > 0 && remaining < perSample) break;
    int spp = pass == 0 ? 1 : std::max(1, static_cast<int>(0.5 * remaining / perSample));
    o.spp = spp;
    o.seed = 1000003ULL * (pass + 1);
    auto tp = std::chrono::steady_clock::now();
    lighting::RenderResult r = integrator->render(scene, o);
    double passSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tp).count();
    perSample = passSeconds / spp;
    for (std::size_t i = 0; i < r.image.pixels.size(); ++i)
      for (int c = 0; c < 3; ++c) sum[3 * i + c] += static_cast<double>(r.image.pixels[i][c]) * spp;
    run.spp += spp;
    ++run.passes;
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (std::size_t i = 0; i < run.image.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) run.image.pixels[i][c] = static_cast<float>(sum[3 * i + c] / run.spp);
  return run;
}

}  // namespace bench
