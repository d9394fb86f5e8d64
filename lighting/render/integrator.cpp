#include "lighting/render/integrator.h"
#include "lighting/core/stopwatch.h"

#include "lighting/core/memory_budget.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>

namespace lighting {

namespace {
constexpr int kTileSize = 16;

class ProgressBar {
 public:
  ProgressBar(bool enabled, int total) : enabled_(enabled && ::isatty(2)), total_(total) {}
  void tick() {
    if (!enabled_) return;
    int done = ++done_;
    int percent = static_cast<int>(100LL * done / total_);
    std::lock_guard<std::mutex> lock(mutex_);
    if (percent == shown_) return;
    shown_ = percent;
    int bars = percent / 2;
    std::fprintf(stderr, "\rrendering [%.*s%*s] %3d%%", bars,
                 "##################################################", 50 - bars, "", percent);
    if (done == total_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  bool enabled_;
  int total_;
  std::atomic<int> done_{0};
  std::mutex mutex_;
  int shown_ = -1;
};
}  // namespace

RenderResult Integrator::render(const Scene& scene, const RenderOptions& options) {
  requireMemory(static_cast<double>(options.width) * options.height * sizeof(Rgb),
                "--width " + std::to_string(options.width) + " --height " + std::to_string(options.height) +
                    ": the film");
  RenderResult result;
  result.image = Image(options.width, options.height);
  nlohmann::json& stats = result.stats;
  stats["integrator"] = name();
  stats["width"] = options.width;
  stats["height"] = options.height;
  stats["spp"] = options.spp;
  stats["seed"] = options.seed;
  stats["max_depth"] = options.maxDepth;
  stats["skipped"] = nlohmann::json::array();

  int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  stats["threads"] = threads;
  tbb::task_arena arena(threads);

  auto t0 = std::chrono::steady_clock::now();
  arena.execute([&] { prepare(scene, options); });
  double prepareSeconds = secondsSince(t0);

  const int tilesX = (options.width + kTileSize - 1) / kTileSize;
  const int tilesY = (options.height + kTileSize - 1) / kTileSize;
  const int tileCount = tilesX * tilesY;
  tbb::enumerable_thread_specific<RayCounts> counts;
  ProgressBar progress(options.progress, tileCount);
  auto t1 = std::chrono::steady_clock::now();
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<int>(0, tileCount, 1),
        [&](const tbb::blocked_range<int>& range) {
          RayCounts& local = counts.local();
          for (int tile = range.begin(); tile != range.end(); ++tile) {
            int x0 = (tile % tilesX) * kTileSize, y0 = (tile / tilesX) * kTileSize;
            int x1 = std::min(x0 + kTileSize, options.width), y1 = std::min(y0 + kTileSize, options.height);
            for (int y = y0; y < y1; ++y)
              for (int x = x0; x < x1; ++x) {
                std::uint64_t pixel = static_cast<std::uint64_t>(y) * options.width + x;
                double sum[3] = {0, 0, 0};
                for (int s = 0; s < options.spp; ++s) {
                  Sampler sampler(options.seed, RandomDomain::Camera, pixel, static_cast<std::uint64_t>(s));
                  Vec2 jitter = sampler.next2D();
                  Ray ray =
                      scene.camera.generateRay(x + jitter.x, y + jitter.y, options.width, options.height);
                  ++local.camera;
                  Rgb L = Li(scene, ray, sampler, local);
                  if (!isFinite(L)) {  // counted and reported, never averaged into the image
                    ++local.nonfiniteSamples;
                    continue;
                  }
                  for (int c = 0; c < 3; ++c) sum[c] += L[c];
                }
                for (int c = 0; c < 3; ++c)
                  result.image.at(x, y)[c] = static_cast<float>(sum[c] / options.spp);
              }
            progress.tick();
          }
        },
        tbb::simple_partitioner());
  });
  double renderSeconds = secondsSince(t1);

  counts.combine_each([&](const RayCounts& c) { result.rays.add(c); });
  stats["time"] = {{"total_s", prepareSeconds + renderSeconds},
                   {"prepare_s", prepareSeconds},
                   {"render_s", renderSeconds}};
  stats["rays"] = {{"camera", result.rays.camera},
                   {"shadow", result.rays.shadow},
                   {"indirect", result.rays.indirect},
                   {"shadow_skipped", result.rays.shadowSkipped},
                   {"total", result.rays.total()},
                   {"per_second", renderSeconds > 0 ? result.rays.total() / renderSeconds : 0.0}};
  stats["nonfinite_samples"] = result.rays.nonfiniteSamples;
  stats["memory"] = {{"film_bytes", result.image.bytes()},
                     {"bvh_bytes", scene.bvhBytes()},
                     {"geometry_bytes", scene.geometryBytes()}};
  report(stats);
  std::uint64_t total = 0;
  for (auto& [key, value] : stats["memory"].items())
    if (key.size() > 6 && key.compare(key.size() - 6, 6, "_bytes") == 0) total += value.get<std::uint64_t>();
  stats["memory"]["total_bytes"] = total;
  return result;
}

}  // namespace lighting
