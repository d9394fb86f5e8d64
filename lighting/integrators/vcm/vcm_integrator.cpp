#include "lighting/integrators/vcm/vcm_integrator.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "lighting/core/interrupt.h"
#include "lighting/core/memory_budget.h"
#include "lighting/core/stopwatch.h"
#include "lighting/integrators/vcm/camera_paths.h"
#include "lighting/integrators/vcm/light_paths.h"
#include "lighting/integrators/vcm/vertex_grid.h"
#include "lighting/render/progress_bar.h"
#include "lighting/render/rank_times.h"

namespace lighting {

namespace {

// One render's iterations: the light side, the grid (vcm) and the camera side of each, and
// what they add up to.
class Iterations {
 public:
  // The camera side runs through each of `drivers` (one per window of the film it renders), the
  // light side once for all of them: `lightPaths` sub-paths per iteration.
  Iterations(const Scene& scene, const RenderOptions& options, std::vector<TileDriver*> drivers,
             const Strategy& strategy, bool merging, float baseRadius, float alpha, std::uint32_t lightPaths)
      : scene_(scene),
        options_(options),
        drivers_(std::move(drivers)),
        strategy_(strategy),
        merging_(merging),
        baseRadius_(baseRadius),
        alpha_(alpha),
        plane_(scene.camera, options.width, options.height),
        paths_(lightPaths),
        lightFilm_(3 * static_cast<std::size_t>(options.width) * static_cast<std::size_t>(options.height),
                   0.0) {}

  // Runs iteration `it`; false when a stop ended it (its camera side may then be partial).
  bool run(int it) {
    // Knaus and Zwicker 2011, as SmallVCM: r_i = r_0 / (i + 1)^((1 - alpha) / 2).
    radius_ = merging_ ? baseRadius_ / std::pow(static_cast<float>(it + 1), 0.5f * (1.0f - alpha_)) : 0.0f;
    const bool connect = strategy_.kind != Strategy::Kind::Merge;
    const MisFactors factors = MisFactors::of(static_cast<float>(paths_), radius_, connect, merging_);
    LightPathSettings light{options_.seed, it, options_.maxDepth, factors, strategy_};
    light.stop = options_.stop;
    light.comm = options_.comm;
    bool traced = false;
    auto t0 = std::chrono::steady_clock::now();
    drivers_.front()->execute([&] { traced = lights_.trace(scene_, plane_, light, paths_, lightFilm_); });
    lightSeconds_ += secondsSince(t0);
    if (!traced) return false;
    rays_.add(lights_.counts());
    if (merging_) {
      t0 = std::chrono::steady_clock::now();
      drivers_.front()->execute([&] { grid_.build(lights_.vertices(), radius_); });
      gridSeconds_ += secondsSince(t0);
    }
    t0 = std::chrono::steady_clock::now();
    const CameraPaths camera(
        {&lights_, merging_ ? &grid_ : nullptr, &plane_, factors, strategy_, options_.maxDepth});
    int skipped = 0;
    for (TileDriver* driver : drivers_) {
      rays_.add(driver->addSamples(scene_, camera, it, 1));
      skipped += driver->tilesSkipped();
    }
    cameraSeconds_ += secondsSince(t0);
    ++done_;
    return everyRank(skipped == 0);
  }

  // Window `k`'s image: the camera side's sums and the light tracer's, over the iterations run.
  // The light tracer splats over the full film; a window keeps its own pixels.
  Image image(std::size_t k, const PixelRect& r) const {
    const int n = std::max(done_, 1);
    Image img = drivers_[k]->image(n);
    for (int y = 0; y < r.height(); ++y)
      for (int x = 0; x < r.width(); ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(r.width()) + x;
        const std::size_t film =
            static_cast<std::size_t>(r.y0 + y) * static_cast<std::size_t>(options_.width) + (r.x0 + x);
        for (int c = 0; c < 3; ++c) img.pixels[i][c] += static_cast<float>(lightFilm_[3 * film + c] / n);
      }
    return img;
  }

  void report(nlohmann::json& stats) const {
    stats["iterations"] = done_;
    stats["light_paths_per_iteration"] = paths_;
    if (merging_) stats["radius"] = {{"first", baseRadius_}, {"last", radius_}};
    stats["time"]["light_s"] = lightSeconds_;
    stats["time"]["grid_s"] = gridSeconds_;
    stats["time"]["camera_s"] = cameraSeconds_;
    stats["memory"]["light_vertices_bytes"] = lights_.bytes();
    stats["memory"]["light_film_bytes"] = lightFilm_.size() * sizeof(double);
    if (merging_) stats["memory"]["grid_bytes"] = grid_.bytes();
  }

  // Whether `mine` holds on every rank (a collective over the ranks; mine alone without them),
  // so that every rank ends its iterations together.
  bool everyRank(bool mine) const {
    if (!options_.comm || !options_.comm->distributed()) return mine;
    const std::byte flag{static_cast<unsigned char>(mine ? 1 : 0)};
    for (const framework::Bytes& theirs : options_.comm->allgather(std::span<const std::byte>(&flag, 1)))
      if (theirs.empty() || theirs[0] == std::byte{0}) return false;
    return true;
  }

  // The times of this rank's phases, for its entry of the stats' "ranks" list.
  std::vector<std::pair<std::string, double>> phaseTimes() const {
    return {{"light_s", lightSeconds_}, {"grid_s", gridSeconds_}, {"camera_s", cameraSeconds_}};
  }

  int done() const { return done_; }
  const RayCounts& rays() const { return rays_; }
  double prepareSeconds() const { return lightSeconds_ + gridSeconds_; }
  double renderSeconds() const { return cameraSeconds_; }

 private:
  const Scene& scene_;
  const RenderOptions& options_;
  const std::vector<TileDriver*> drivers_;
  const Strategy& strategy_;
  const bool merging_;
  const float baseRadius_, alpha_;
  const ImagePlane plane_;
  const std::uint32_t paths_;
  std::vector<double> lightFilm_;  // the light tracer's sums, 3 per pixel
  LightPaths lights_;
  VertexGrid grid_;
  RayCounts rays_;
  float radius_ = 0;
  int done_ = 0;
  double lightSeconds_ = 0, gridSeconds_ = 0, cameraSeconds_ = 0;
};

void writeRays(nlohmann::json& stats, const RayCounts& rays, double seconds) {
  stats["rays"] = {{"camera", rays.camera},     {"shadow", rays.shadow},
                   {"indirect", rays.indirect}, {"shadow_skipped", rays.shadowSkipped},
                   {"total", rays.total()},     {"per_second", seconds > 0 ? rays.total() / seconds : 0.0}};
  stats["nonfinite_samples"] = rays.nonfiniteSamples;
}

}  // namespace

BidirIntegrator::BidirIntegrator(BidirSettings settings, bool merging)
    : settings_(std::move(settings)),
      strategy_(Strategy::parse(settings_.strategy, merging)),
      merging_(merging) {}

void BidirIntegrator::preflight(const Scene&, const RenderOptions& options, const SettingOrigin&) const {
  TileDriver::requireFilmFits(options);
  // The light film, and at least one light vertex per light sub-path.
  requireMemory(static_cast<double>(options.width) * options.height * 3 * sizeof(double) +
                    static_cast<double>(lightPaths(options)) * sizeof(LightVertex),
                "--width " + std::to_string(options.width) + " --height " + std::to_string(options.height) +
                    ": the " + name() + " light sub-paths");
}

std::uint32_t BidirIntegrator::lightPaths(const RenderOptions& options) const {
  if (settings_.lightPaths > 0) return static_cast<std::uint32_t>(settings_.lightPaths);
  return static_cast<std::uint32_t>(options.width) * static_cast<std::uint32_t>(options.height);
}

RenderResult BidirIntegrator::render(const Scene& scene, const RenderOptions& options) {
  std::vector<RenderResult> windows = renderWindows(scene, options, {options.pixels()});
  return std::move(windows.front());
}

std::vector<RenderResult> BidirIntegrator::renderWindows(const Scene& scene, const RenderOptions& options,
                                                         const std::vector<PixelRect>& windows) {
  if (windows.empty()) throw std::invalid_argument("the " + name() + " render: no window to render");
  const nlohmann::json values = settings();
  preflight(scene, options, [&](const std::string& key) {
    return "the " + name() + " setting " + key + (values.contains(key) ? " = " + values[key].dump() : "");
  });
  // One driver per window, each the crop it renders; the bar would restart at every iteration:
  // one bar over the iterations instead, drawn by rank 0.
  std::vector<std::unique_ptr<TileDriver>> drivers;
  std::vector<TileDriver*> pointers;
  for (const PixelRect& window : windows) {
    RenderOptions driverOptions = options;
    driverOptions.progress = false;
    if (window != options.pixels()) driverOptions.crop = window;
    if (windows.size() > 1) driverOptions.aovs = {};  // AOV layers only for a render of one window
    drivers.push_back(std::make_unique<TileDriver>(driverOptions));
    pointers.push_back(drivers.back().get());
  }
  const TileDriver& first = *drivers.front();
  nlohmann::json stats = {
      {"integrator", name()},       {"width", options.width}, {"height", options.height},
      {"spp", options.spp},         {"seed", options.seed},   {"max_depth", options.maxDepth},
      {"threads", first.threads()}, {"settings", values},     {"skipped", nlohmann::json::array()}};
  if (scene.lights.empty())
    stats["skipped"].push_back({{"stage", "light sub-paths"}, {"reason", "the scene has no light"}});

  const double commBefore = options.comm ? options.comm->seconds() : 0.0;
  Iterations iterations(scene, options, pointers, strategy_, merging_,
                        settings_.radiusFactor * scene.radius(), settings_.alpha, lightPaths(options));
  bool complete = true;
  ProgressBar progress(options.progress && (!options.comm || options.comm->isRoot()), options.spp);
  for (int it = 0; it < options.spp && complete; ++it) {
    complete = iterations.run(it);
    if (complete) progress.tick();
  }
  // Stopped (on any rank) before an iteration was done: no image, as an integrator stopped in
  // its preparation.
  if (iterations.done() == 0 && !complete) throw Interrupted("tracing light sub-paths");
  RayCounts rays = iterations.rays();
  const double prepare = iterations.prepareSeconds(), render = iterations.renderSeconds();
  stats["time"] = {{"total_s", prepare + render}, {"prepare_s", prepare}, {"render_s", render}};
  writeRays(stats, rays, prepare + render);
  if (options.comm && options.comm->distributed())
    stats["ranks"] = rankTimes(*options.comm, first.threads(), prepare, render,
                               options.comm->seconds() - commBefore, iterations.phaseTimes());
  if (!complete) {
    // Interrupted: the iterations done are kept and said. The tiles a stop skipped in the last
    // iteration lack its camera samples (their camera side is scaled by (done - 1) / done).
    stats["partial"] = true;
    stats["iterations_total"] = options.spp;
  }
  if (windows.size() > 1) {
    nlohmann::json rects = nlohmann::json::array();
    for (const PixelRect& w : windows) rects.push_back({w.x0, w.y0, w.x1, w.y1});
    stats["windows"] = rects;
  }

  // Every window's result carries the render's statistics and rays (they are one render's).
  std::vector<RenderResult> results(windows.size());
  for (std::size_t k = 0; k < windows.size(); ++k) {
    RenderResult& result = results[k];
    result.image = iterations.image(k, windows[k]);
    result.aovs = drivers[k]->aovLayers(std::max(iterations.done(), 1), decisionGroup());
    result.rays = rays;
    result.partial = !complete;
    result.stats = stats;
    result.stats["memory"] = baseMemoryStats(scene, result.image);
    iterations.report(result.stats);
    addTotalBytes(result.stats);
  }
  return results;
}

}  // namespace lighting
