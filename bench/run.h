#pragma once
// The one place where the benchmarks run an integrator. Every render of every benchmark (the
// references, the ladders, the equal-time path tracer, the scaling series) goes through
// runIntegrator, so that a change of the integrator API (settings objects, counts as settings)
// is adapted here and nowhere else.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lighting/film/image.h"
#include "lighting/render/integrator.h"
#include "lighting/scene/scene.h"

namespace bench {

// What one run may spend: samples per pixel, photons (pm; ALA's caustic map), agents (ALA).
// A count <= 0 means the scene's render.photons / render.agents.
struct Budget {
  int spp = 4;
  std::int64_t photons = 0;
  std::int64_t agents = 0;
};

// How a run renders, apart from its budget.
struct RunSettings {
  int width = 256, height = 256;
  int threads = 2;
  std::uint64_t seed = 1;
  int maxDepth = 0;             // <= 0: the scene's render.max_depth
  bool progress = false;        // progress bar on stderr (only when it is a terminal)
  bool keepIntegrator = false;  // keep the integrator (and what it built) in the result
  // The pixels rendered (the reference's crops, crops.h); none: the whole film. A scene's own
  // render.crop is never used: every benchmark image is of the film or of a crop it chose.
  std::optional<lighting::PixelRect> crop;
  // Settings the benchmark sets for its own use beside the scene's (makeIntegrator's `extra`):
  // the light sub-paths of a bidirectional reference rendered on crops.
  nlohmann::json extra = nlohmann::json::object();
};

struct RunResult {
  lighting::Image image;
  double seconds = 0;             // wall time: the integrator made, prepared and rendered
  double prepareSeconds = 0;      // stats time.prepare_s (photon tracing, agent casting, ...)
  double renderSeconds = 0;       // stats time.render_s (the pixel loop)
  std::uint64_t memoryBytes = 0;  // stats memory.total_bytes
  nlohmann::json stats;           // the integrator's whole statistics (docs/architecture.md)
  nlohmann::json budget;          // the budget as used: spp, and photons / agents where they apply
  std::shared_ptr<lighting::Integrator> integrator;  // set only with keepIntegrator
};

RunResult runIntegrator(const lighting::Scene& scene, const std::string& name, const Budget& budget,
                        const RunSettings& settings);

// Several windows of the film rendered at once by a bidirectional integrator (bdpt, vcm: their
// light side traced once for all, BidirIntegrator::renderWindows); settings.crop is not read.
// One image per window; seconds and the stats are the whole render's. Throws
// std::invalid_argument for another integrator.
struct WindowsResult {
  std::vector<lighting::Image> images;
  double seconds = 0;
  nlohmann::json stats;
};
WindowsResult runWindows(const lighting::Scene& scene, const std::string& name, const Budget& budget,
                         const RunSettings& settings, const std::vector<lighting::PixelRect>& windows);

// The count `count` ("photons", "agents") that `integrator` takes from `scene` when a budget
// leaves it at 0: the centre of error-time's ladders.
std::int64_t sceneCount(const lighting::Scene& scene, const std::string& integrator,
                        const std::string& count);

// A short description of a run's budget for messages and plots: "pm 500000 photons 4 spp".
std::string describeBudget(const std::string& integrator, const nlohmann::json& budget);

}  // namespace bench
