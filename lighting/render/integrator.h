#pragma once
// The integrator contract (in the manner of pbrt-v4's ladder of base classes):
//   Integrator      created from its settings (every parameter, counts included; the settings
//                   types read and write JSON), renders a scene with the options every
//                   integrator shares, and says which settings it used.
//   TileIntegrator  an Integrator whose pixel loop is the shared TileDriver (tiles, TBB arena,
//                   film, progress, ray counts): it supplies an estimator Li() and, optionally, a
//                   preparation pass (photon tracing, agent casting) and its own statistics.
// A progressive integrator overrides render() and calls the TileDriver once per pass.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lighting/core/sampler.h"
#include "lighting/film/image.h"
#include "lighting/render/tile_driver.h"
#include "lighting/scene/scene.h"

namespace lighting {

struct RenderResult {
  Image image;
  nlohmann::json stats;
  RayCounts rays;
  bool partial = false;        // stopped by RenderOptions::stop before every tile was done
  std::vector<AovLayer> aovs;  // the layers RenderOptions::aovs asked for (aov.h)
};

// Where a setting of the run was given, for messages: "--photons 2000000000" or
// "scene.json: render.ala.photons = 2000000000" (app/registry.h: settingOrigins).
using SettingOrigin = std::function<std::string(const std::string& key)>;

// A file a run reads besides the scene, with what names it (for the output check of `ala render`).
struct RunInput {
  std::string what, file;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string name() const = 0;
  // Every parameter this integrator was created with (the stats record it as "settings").
  virtual nlohmann::json settings() const = 0;
  // Renders the image; the same seed gives the same image whatever `options.threads` is.
  virtual RenderResult render(const Scene& scene, const RenderOptions& options) = 0;
  // Refuses, before any work, what this run cannot do: a count whose memory cannot fit, a model
  // file that is invalid or beyond the integrator's limits. Throws std::runtime_error naming the
  // setting as origin(key) says, or framework::json::InputError (file and JSON path). `ala
  // render` calls it before it stages any output; TileIntegrator::render calls it first too.
  virtual void preflight(const Scene& scene, const RenderOptions& options,
                         const SettingOrigin& origin) const {}
  // The files the run will read besides the scene and its meshes (ALA: its model file).
  virtual std::vector<RunInput> inputFiles() const { return {}; }
  // The decisions this integrator records per pixel (RayCounts::recordDecision), named for the
  // oracle AOV layer (aov.h); none by default. Known before the render, so that `ala render`
  // checks the layer's PNGs with the other outputs.
  virtual DecisionGroup decisionGroup() const { return {}; }
};

class TileIntegrator : public Integrator, protected SampleEstimator {
 public:
  // The film (and the AOV layers) must fit; an override calls this too.
  void preflight(const Scene& scene, const RenderOptions& options,
                 const SettingOrigin& origin) const override;
  // Prepares (timed as prepare_s), renders every pixel with the TileDriver (render_s) and
  // collects statistics.
  RenderResult render(const Scene& scene, const RenderOptions& options) override;

 protected:
  // Work before the pixel loop; runs inside the render's thread arena.
  virtual void prepare(const Scene& scene, const RenderOptions& options) {}
  // Integrator-specific statistics: entries under stats["memory"] ending in _bytes (the
  // base adds them up into total_bytes), reasons under stats["skipped"], and anything else.
  virtual void report(nlohmann::json& stats) const {}
  // Over several ranks (docs/distributed.md). The times of the integrator's own preparation
  // phases on this rank (name, seconds), added to this rank's entry of the stats' "ranks" list.
  virtual std::vector<std::pair<std::string, double>> rankPhaseTimes() const { return {}; }
  // The integrator's own counters of the pixel loop (cache lookups, oracle answers) as one list,
  // and back: after the pixel loop, render() sums every rank's list on rank 0 and hands the sums
  // to setPixelCounters (there only) before report(), so the stats count the whole image.
  virtual std::vector<std::uint64_t> pixelCounters() const { return {}; }
  virtual void setPixelCounters(const std::vector<std::uint64_t>& sums) {}

  static void addSkipped(nlohmann::json& stats, const std::string& stage, const std::string& reason) {
    stats["skipped"].push_back({{"stage", stage}, {"reason", reason}});
  }
};

// The stats' "memory" object every integrator starts from (the film, Embree's BVH, the geometry),
// and, once the integrator has added its own entries, their sum as total_bytes: every top-level
// entry whose key ends in _bytes (stats.md).
nlohmann::json baseMemoryStats(const Scene& scene, const Image& image);
void addTotalBytes(nlohmann::json& stats);

}  // namespace lighting
