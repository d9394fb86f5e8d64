// ala-bench pm SCENE: the photon mapper and the path tracer at equal wall time, each against
// a converged path-traced reference, measured in one run.
//
// The photon mapper runs first; its total time (photon casting + cache + pixels) is the budget.
// The path tracer then renders progressive passes (distinct seeds, averaged by sample count):
// one 1-spp pass measures the time per sample, each further pass takes the samples that fit in
// half the remaining budget (re-measuring the time per sample), until not one sample fits;
// the overshoot is therefore at most one sample's time.

#include <algorithm>
#include <chrono>
#include <iostream>

#include "lighting/app/registry.h"
#include "lighting/film/image.h"
#include "lighting/render/integrator.h"
#include "lighting/scene/scene.h"
#include "tests/bench/bench.h"
#include "tests/bench/equal_time.h"
#include "tests/bench/reference.h"

namespace bench {

namespace {
struct PmArgs {
  std::string scene;
  int threads = 2, width = 256, height = 256, spp = 4, referenceSpp = 2048;
  std::int64_t photons = 0;  // 0: the scene's render.photons
  double seconds = 0;        // 0: the photon mapper's measured time
};

}  // namespace

void registerPm(CLI::App& app) {
  auto args = std::make_shared<PmArgs>();
  CLI::App* cmd = app.add_subcommand(
      "pm", "Photon mapper against the path tracer at equal time, both against a reference");
  cmd->add_option("scene", args->scene, "Scene file")->required();
  cmd->add_option("--threads", args->threads, "Threads for every render")->check(CLI::Range(1, 4096));
  cmd->add_option("--width", args->width, "Image width")->check(CLI::Range(1, 16384));
  cmd->add_option("--height", args->height, "Image height")->check(CLI::Range(1, 16384));
  cmd->add_option("--photons", args->photons, "Photons (default: the scene's render.photons)")
      ->check(CLI::Range(int64_t{1}, int64_t{2000000000}));
  cmd->add_option("--spp", args->spp, "Photon mapper samples per pixel")->check(CLI::Range(1, 1 << 16));
  cmd->add_option("--seconds", args->seconds,
                  "Path tracer budget in seconds (default: the photon mapper's time)")
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--reference-spp", args->referenceSpp, "Samples per pixel of the cached reference")
      ->check(CLI::Range(1, 1 << 20));
  cmd->callback([args] {
    ReferenceInfo refInfo;
    lighting::Image reference =
        referenceImage(args->scene, args->width, args->height, args->referenceSpp, args->threads, &refInfo);
    auto scene = lighting::loadScene(args->scene);
    lighting::RenderOptions o =
        benchOptions(*scene, args->width, args->height, args->spp, args->threads);

    auto t0 = std::chrono::steady_clock::now();
    auto pmIntegrator = lighting::makeIntegrator("pm", *scene, countOverrides("pm", args->photons));
    lighting::RenderResult pm = pmIntegrator->render(*scene, o);
    double pmSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double budget = args->seconds > 0 ? args->seconds : pmSeconds;
    PathRun path = pathAtEqualTime(*scene, o, budget);

    lighting::ImageError pmError = lighting::compareImages(pm.image, reference);
    lighting::ImageError pathError = lighting::compareImages(path.image, reference);
    nlohmann::json maps;
    for (const auto& [name, map] : pm.stats["photon_maps"].items()) maps[name] = map["bytes"];
    maps["irradiance_cache"] = pm.stats["memory"].value("irradiance_cache_bytes", 0);
    nlohmann::json out = {
        {"scene", args->scene},
        {"width", args->width},
        {"height", args->height},
        {"threads", args->threads},
        {"photons", pm.stats["settings"]["photons"]},
        {"seconds", budget},
        {"pm_relmse", pmError.relmse},
        {"path_relmse", pathError.relmse},
        {"relmse_ratio_path_over_pm", pmError.relmse > 0 ? pathError.relmse / pmError.relmse : 0.0},
        {"cast_s", pm.stats["time"]["cast_s"]},
        {"maps", maps},
        {"pm",
         {{"seconds", pmSeconds},
          {"spp", args->spp},
          {"prepare_s", pm.stats["time"]["prepare_s"]},
          {"cache_s", pm.stats["time"]["cache_s"]},
          {"render_s", pm.stats["time"]["render_s"]},
          {"rmse", pmError.rmse},
          {"nonfinite_pixels", pmError.nonfinitePixels},
          {"shadow_rays", pm.stats["shadow_rays"]},
          {"irradiance_cache", pm.stats["irradiance_cache"]},
          {"memory_total_bytes", pm.stats["memory"]["total_bytes"]},
          {"skipped", pm.stats["skipped"]}}},
        {"path",
         {{"seconds", path.seconds},
          {"spp", path.spp},
          {"passes", path.passes},
          {"rmse", pathError.rmse},
          {"nonfinite_pixels", pathError.nonfinitePixels}}},
        {"reference", {{"path", refInfo.path}, {"spp", args->referenceSpp}, {"cached", refInfo.cached}}}};
    std::cout << out.dump(2) << "\n";
  });
}

}  // namespace bench
