// ala-bench paper SCENE: the paper's comparison (Herubel et al. 2009, section 5) on this machine:
// the photon mapper against ALA at equal error, read off their error-against-time curves
// (error_time.h), beside the paper's own figures.
//
// The level is the best error both curves reach (loglog.h); each method's figures there come
// from figuresAtError (error_time.h).

#include <cmath>
#include <iostream>

#include "bench/bench.h"
#include "bench/crops.h"
#include "bench/error_time.h"

namespace bench {

namespace {
struct PaperArgs {
  CommonArgs common;
  bool quick = false;
  int referenceSpp = 16384;
  std::string referenceIntegrator = "path";
  int seeds = 1;
  int judgeCrops = 0, cropSize = kDefaultCropSize;
};

nlohmann::json ratio(const nlohmann::json& ala, const nlohmann::json& pm, const char* key) {
  double p = pm[key].get<double>();
  return p > 0 ? nlohmann::json(ala[key].get<double>() / p) : nlohmann::json(nullptr);
}
}  // namespace

void registerPaper(CLI::App& app) {
  auto args = std::make_shared<PaperArgs>();
  CLI::App* cmd = app.add_subcommand(
      "paper", "The paper's table (memory, casting, rendering) for pm against ala at equal error");
  addCommonOptions(cmd, args->common);
  cmd->add_flag("--quick", args->quick, "The error-time --quick ladders and 128x128 (unless given)");
  addReferenceSppOption(cmd, args->referenceSpp);
  addReferenceIntegratorOption(cmd, args->referenceIntegrator);
  addSeedsOption(cmd, args->seeds);
  addCropOptions(cmd, args->judgeCrops, args->cropSize);
  cmd->callback([args, cmd] {
    CommonArgs c = args->common;
    if (args->quick) {
      if (cmd->count("--width") == 0) c.width = 128;
      if (cmd->count("--height") == 0) c.height = 128;
    }
    CurveSettings settings;
    settings.scenePath = c.scene;
    settings.integrators = {"pm", "ala"};
    settings.run = runSettings(c);
    settings.referenceSpp = args->referenceSpp;
    settings.referenceIntegrator = args->referenceIntegrator;
    settings.quick = args->quick;
    settings.seeds = args->seeds;
    settings.judgeCrops = args->judgeCrops;
    settings.cropSize = args->cropSize;
    Curves curves = measureCurves(settings);

    RatioReading equal = equalErrorTimeRatio(curves.curve("ala"), curves.curve("pm"));
    nlohmann::json points = nlohmann::json::array();
    for (const LadderPoint& p : curves.points) points.push_back(pointJson(p));
    nlohmann::json out = {
        {"scene", c.scene},
        {"width", c.width},
        {"height", c.height},
        {"threads", c.threads},
        {"quick", args->quick},
        {"seeds", args->seeds},
        {"reference", referenceJson(curves.reference)},
        {"paper",
         {{"setting", "1600x1200, 4 cores, 2009; 1M photons against 50,000 agents; MB as printed"},
          {"pm", {{"total_mb", 32.3}, {"cast_s", 46.0}, {"render_s", 21570.0}}},
          {"ala", {{"total_mb", 5.2}, {"cast_s", 27.0}, {"render_s", 16557.0}}},
          {"ratios", {{"memory", 5.2 / 32.3}, {"cast", 27.0 / 46.0}, {"render", 16557.0 / 21570.0}}}}},
        {"points", points}};
    if (!equal.ratio) {
      out["pm"] = out["ala"] = out["ratios"] = nullptr;
      out["reason"] = equal.reason;
      std::cout << out.dump(2) << "\n";
      const std::string why = "pm and ala cannot be compared at equal error: " + equal.reason;
      if (curves.hasExcluded("pm") || curves.hasExcluded("ala"))
        throw RefusedJudgement(why +
                               " (some points are below 5 x the reference floor: raise --reference-spp)");
      throw std::runtime_error(why);
    }
    out["relmse_level"] = equal.level;
    out["pm"] = figuresAtError(curves, "pm", equal.level);
    out["ala"] = figuresAtError(curves, "ala", equal.level);
    out["ratios"] = {{"memory", ratio(out["ala"], out["pm"], "total_bytes")},
                     {"cast", ratio(out["ala"], out["pm"], "cast_s")},
                     {"render", ratio(out["ala"], out["pm"], "render_s")},
                     {"time_at_equal_error", *equal.ratio}};
    std::cout << out.dump(2) << "\n";
  });
}

}  // namespace bench
