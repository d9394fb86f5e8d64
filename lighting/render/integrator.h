#pragma once
// The base every integrator stands on: it owns the tiles, the TBB loop, the film, timing,
// progress and statistics; an integrator supplies an estimator Li() and, optionally, a
// preparation pass (photon tracing, agent casting) and its own statistics.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lighting/core/sampler.h"
#include "lighting/film/image.h"
#include "lighting/scene/scene.h"

namespace lighting {

struct RenderOptions {
  int width = 256, height = 256;
  int spp = 16;
  std::uint64_t seed = 0;
  int threads = 0;  // 0: all cores
  int maxDepth = 32;
  std::int64_t photons = 200000;
  std::int64_t agents = 50000;  // ALA: rays cast from the lights (the paper's 50,000)
  bool progress = false;        // progress bar on stderr
};

// Per-thread counters, summed after the pixel loop.
struct RayCounts {
  std::uint64_t camera = 0, shadow = 0, indirect = 0;
  std::uint64_t shadowSkipped = 0;  // shadow rays an oracle answered without tracing
  std::uint64_t nonfiniteSamples = 0;
  void add(const RayCounts& o) {
    camera += o.camera;
    shadow += o.shadow;
    indirect += o.indirect;
    shadowSkipped += o.shadowSkipped;
    nonfiniteSamples += o.nonfiniteSamples;
  }
  std::uint64_t total() const { return camera + shadow + indirect; }
};

struct RenderResult {
  Image image;
  nlohmann::json stats;
  RayCounts rays;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string name() const = 0;

  // Prepares (timed as prepare_s), renders every pixel (render_s) and collects statistics.
  // The same seed gives the same image whatever `options.threads` is.
  RenderResult render(const Scene& scene, const RenderOptions& options);

 protected:
  // Work before the pixel loop; runs inside the render's thread arena.
  virtual void prepare(const Scene& scene, const RenderOptions& options) {}
  // Radiance arriving at the camera along `ray`.
  virtual Rgb Li(const Scene& scene, const Ray& ray, Sampler& sampler, RayCounts& counts) const = 0;
  // Integrator-specific statistics: entries under stats["memory"] ending in _bytes (the
  // base adds them up into total_bytes), reasons under stats["skipped"], and anything else.
  virtual void report(nlohmann::json& stats) const {}

  static void addSkipped(nlohmann::json& stats, const std::string& stage, const std::string& reason) {
    stats["skipped"].push_back({{"stage", stage}, {"reason", reason}});
  }
};

}  // namespace lighting
