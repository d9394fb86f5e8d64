// ala-bench error-time SCENE: error against run time for path, pm and ala (and bdpt, vcm), each
// at a ladder of budgets (error_time.h), against a two-half reference (rendered by
// --reference-integrator) whose floor is subtracted from every error. Writes a CSV, a JSON file
// and a log-log PNG plot into --out, and prints the JSON.
//
// Points below 5 x the reference floor are kept in the output, marked below_floor, and left
// out of the curves; the run exits with status 3 (refused) only if that leaves a ratio between
// two integrators that were run unreadable, naming the reference samples that would judge it.

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>

#include "bench/bench.h"
#include "bench/crops.h"
#include "bench/error_time.h"
#include "bench/plot.h"

namespace bench {

namespace {
struct ErrorTimeArgs {
  CommonArgs common;
  bool quick = false;
  std::vector<std::string> integrators = {"path", "pm", "ala"};
  int referenceSpp = 16384;
  std::string referenceIntegrator = "path";
  int seeds = 1;
  int judgeCrops = 0, cropSize = kDefaultCropSize;
  std::string out = "bench-out";
};

// The largest reference any excluded point asks for, or 0.
std::int64_t sppNeeded(const Curves& c) {
  std::int64_t spp = 0;
  for (const LadderPoint& p : c.points) spp = std::max(spp, p.score.judgement.referenceSppNeeded);
  return spp;
}
// The JSON `error-time` prints and writes: the run's settings, every point, the ratios.
nlohmann::json errorTimeJson(const ErrorTimeArgs& args, const CommonArgs& c, const Curves& curves,
                             const std::string& stem, std::vector<std::string>& refusals) {
  const std::string csvPath = stem + ".csv", jsonPath = stem + ".json", pngPath = stem + ".png";
  nlohmann::json points = nlohmann::json::array(), span;
  for (const LadderPoint& p : curves.points) points.push_back(pointJson(p));
  for (const std::string& name : curves.integrators) {
    span[name] = curves.timeSpan(name);
    if (curves.timeSpan(name) < 30)
      std::cerr << "ala-bench: warning: " << name << "'s ladder spans only " << curves.timeSpan(name)
                << "x in time (the curves want at least 30x)\n";
  }
  nlohmann::json out = {{"scene", c.scene},
                        {"width", c.width},
                        {"height", c.height},
                        {"threads", c.threads},
                        {"quick", args.quick},
                        {"seeds", args.seeds},
                        {"integrators", curves.integrators},
                        {"reference", referenceJson(curves.reference)},
                        {"points", points},
                        {"time_span", span},
                        {"equal_error_time_ratio", equalErrorTimeRatios(curves, refusals)},
                        {"equal_time_error_ratio", equalTimeErrorRatios(curves, refusals)},
                        {"equal_error_memory_ratio", equalErrorMemoryRatios(curves)},
                        {"plot", pngPath},
                        {"csv", csvPath},
                        {"json", jsonPath}};
  return out;
}

// Fails the run (after its JSON is out) on non-finite pixels, and refuses to judge the ratios
// that the reference cannot tell apart.
void judge(const Curves& curves, const std::vector<std::string>& refusals) {
  std::int64_t nonfinite = 0;
  for (const LadderPoint& p : curves.points) nonfinite += p.score.nonfinitePixels;
  if (nonfinite > 0)
    throw std::runtime_error(std::to_string(nonfinite) +
                             " non-finite pixels in the runs (see nonfinite_pixels)");
  if (!refusals.empty()) {
    std::string message = "ratios that cannot be judged against this reference:";
    for (const std::string& r : refusals) message.append("\n  ").append(r);
    if (std::int64_t spp = sppNeeded(curves); spp > 0)
      message += "\n  a reference of --reference-spp " + std::to_string(spp) + " would judge every point";
    throw RefusedJudgement(message);
  }
}

void runErrorTime(const ErrorTimeArgs& args, const CLI::App* cmd) {
  CommonArgs c = args.common;
  if (args.quick) {
    if (cmd->count("--width") == 0) c.width = 128;
    if (cmd->count("--height") == 0) c.height = 128;
  }
  std::set<std::string> seen;
  for (const std::string& name : args.integrators)
    if (!seen.insert(name).second)
      throw std::invalid_argument(std::string("--integrators: '").append(name).append("' given twice"));

  CurveSettings settings;
  settings.scenePath = c.scene;
  settings.integrators = args.integrators;
  settings.run = runSettings(c);
  settings.referenceSpp = args.referenceSpp;
  settings.referenceIntegrator = args.referenceIntegrator;
  settings.quick = args.quick;
  settings.seeds = args.seeds;
  settings.judgeCrops = args.judgeCrops;
  settings.cropSize = args.cropSize;
  Curves curves = measureCurves(settings);

  namespace fs = std::filesystem;
  fs::create_directories(args.out);
  const std::string stem = (fs::path(args.out) / ("error-time-" + fs::path(c.scene).stem().string() +
                                                  (args.quick ? "-quick" : "")))
                               .string();
  const std::string csvPath = stem + ".csv", jsonPath = stem + ".json", pngPath = stem + ".png";
  lighting::writeTextFile(csvPath, curvesCsv(curves));
  std::ostringstream title;
  title << fs::path(c.scene).filename().string() << ", " << c.width << "x" << c.height << ", " << c.threads
        << " threads";
  plotCurves(curves, title.str(), pngPath);

  std::vector<std::string> refusals;
  const nlohmann::json out = errorTimeJson(args, c, curves, stem, refusals);
  lighting::writeTextFile(jsonPath, out.dump(2) + "\n");
  std::cout << out.dump(2) << "\n";
  judge(curves, refusals);
}
}  // namespace

void registerErrorTime(CLI::App& app) {
  auto args = std::make_shared<ErrorTimeArgs>();
  CLI::App* cmd = app.add_subcommand("error-time",
                                     "Error against time for path, pm, ala (and ala-path, bdpt, vcm) at "
                                     "ladders of budgets; CSV, JSON and a log-log "
                                     "plot");
  addCommonOptions(cmd, args->common);
  cmd->add_flag("--quick", args->quick,
                "Smaller ladders and a 128x128 image (unless --width/--height say otherwise)");
  cmd->add_option("--integrators", args->integrators,
                  "Integrators to run, comma-separated, of path, pm, ala, ala-path, bdpt, vcm (path,pm,ala)")
      ->delimiter(',')
      ->check(CLI::IsMember({"path", "pm", "ala", "ala-path", "bdpt", "vcm"}));
  addReferenceSppOption(cmd, args->referenceSpp);
  addReferenceIntegratorOption(cmd, args->referenceIntegrator);
  addSeedsOption(cmd, args->seeds);
  addCropOptions(cmd, args->judgeCrops, args->cropSize);
  cmd->add_option("--out", args->out, "Folder for the CSV, JSON and PNG files (created if missing)");
  cmd->callback([args, cmd] { runErrorTime(*args, cmd); });
}

}  // namespace bench
