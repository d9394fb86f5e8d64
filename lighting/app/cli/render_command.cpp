// `ala render`: a JSON scene to a linear EXR, an sRGB PNG beside it, the statistics and the AOV
// layers' PNGs, all checked before any work and committed together at the end.
#include <algorithm>
#include <atomic>
#include <charconv>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "lighting/app/cli/run_commands.h"
#include "lighting/app/output_rules.h"
#include "lighting/app/registry.h"
#include "lighting/app/render_setup.h"
#include "lighting/core/interrupt.h"
#include "lighting/film/image.h"
#include "lighting/film/staged_outputs.h"
#include "lighting/render/aov.h"
#include "lighting/render/integrator.h"
#include "lighting/scene/scene.h"

namespace lighting::cli {

namespace {

// The outputs of a render, in the order they are staged: the EXR, the PNG, the stats (when
// asked) and one PNG per AOV layer.
struct RenderFiles {
  OutputRules rules;
  std::string png;
  std::size_t stats = 0, firstAov = 0;  // indices into rules.outputs(); stats 0: none
  AovSelection aovs;
};

// Every input and output known before the scene loads, checked (lighting/app/output_rules.h).
RenderFiles checkRenderFiles(const RenderArgs& a) {
  RenderFiles f;
  f.png = replaceExtension(a.output, ".png");
  f.rules.input("scene", a.scene);
  f.rules.output("--output", a.output);
  f.rules.output("the PNG", f.png);
  std::size_t next = 2;
  if (!a.statsPath.empty()) {
    f.rules.output("--stats", a.statsPath);
    f.stats = next++;
  }
  if (!a.aov.empty()) f.aovs = AovSelection::parse(a.aov);
  f.firstAov = next;
  f.rules.check();
  return f;
}

// Every output into its staged temporary: the EXR (with the AOV layers, --aov), the PNG, the
// stats and one PNG per AOV layer. Returns the AOV PNGs written.
std::vector<std::string> writeRenderOutputs(const RenderArgs& a, const RenderFiles& f, RenderResult& r,
                                            const StagedOutputs& staged) {
  const std::vector<std::string> targets = f.rules.outputs();
  std::vector<std::string> aovPngs;
  if (r.aovs.empty()) {
    writeImageTo(staged.temporary(0), r.image);
  } else {
    const auto stagedFile = [&](const std::string& path) -> std::string {
      if (path == a.output) return staged.temporary(0);
      for (std::size_t i = f.firstAov; i < targets.size(); ++i)
        if (targets[i] == path) return staged.temporary(i);
      throw std::logic_error("the AOV output '" + path + "' was not staged");
    };
    aovPngs = writeImageWithAovs(a.output, r.image, r.aovs, stagedFile);
    nlohmann::json layers = nlohmann::json::array();
    for (const auto& l : r.aovs) layers.push_back(l.name);
    r.stats["aovs"] = {{"layers", layers}, {"png", aovPngs}};
  }
  writePngSrgbTo(staged.temporary(1), r.image);
  if (f.stats) writeTextFileTo(staged.temporary(f.stats), r.stats.dump(2) + "\n");
  return aovPngs;
}

// What the render did, on stderr; the exit status.
int reportRender(const RenderArgs& a, const RenderFiles& f, const RenderOptions& o, const RenderResult& r,
                 const std::vector<std::string>& aovPngs, bool interrupted) {
  if (interrupted) {
    if (r.partial)
      std::cerr << "ala: interrupted: wrote the " << r.stats["tiles_done"] << " of " << r.stats["tiles_total"]
                << " tiles done to " << a.output << " (\"partial\": true in the stats)\n";
    else
      std::cerr << "ala: interrupted after the render was complete: wrote " << a.output << "\n";
    return 128 + interruptSignal();
  }
  if (!a.quiet)
    std::cerr << "ala: " << r.stats["integrator"].get<std::string>() << ", " << o.width << "x" << o.height
              << (o.crop ? " cropped to " + o.crop->text() : "") << ", " << o.spp << " spp, "
              << r.stats["threads"] << " threads: " << r.stats["time"]["total_s"].get<double>()
              << " s\nala: wrote " << a.output << " (linear EXR) and " << f.png << " (sRGB PNG)"
              << (a.statsPath.empty() ? "" : " and " + a.statsPath) << "\n";
  if (!a.quiet && !aovPngs.empty())
    std::cerr << "ala: wrote " << aovPngs.size() << " AOV layers into " << a.output << " and their PNGs ("
              << aovPngs.front() << ", ...)\n";
  return 0;
}

}  // namespace

std::uint64_t parseSeed(const std::string& text) {
  std::int64_t value = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || text[0] == '-' || text[0] == '+' || ec != std::errc() ||
      end != text.data() + text.size())
    throw std::runtime_error("--seed '" + text + "': expected an integer in [0, 2^63 - 1]");
  return static_cast<std::uint64_t>(value);
}

int runRender(const RenderArgs& a, const framework::Comm& world) {
  if (std::filesystem::path(a.output).extension() != ".exr")
    throw std::runtime_error("--output '" + a.output + "': expected a path ending in .exr");
  if (a.integrator && a.integrator->empty())
    throw std::runtime_error("--integrator: expected one of " + knownIntegrators() + ", got ''");
  const std::optional<std::uint64_t> seed = a.seed ? std::optional(parseSeed(*a.seed)) : std::nullopt;
  const std::optional<PixelRect> crop = a.crop ? std::optional(parseCrop(*a.crop, "--crop")) : std::nullopt;
  RenderFiles files = checkRenderFiles(a);

  auto scene = loadScene(a.scene);
  RenderOptions o = renderOptions(*scene, {.width = a.width,
                                           .height = a.height,
                                           .spp = a.spp,
                                           .maxDepth = a.maxDepth,
                                           .seed = seed,
                                           .threads = a.threads,
                                           .progress = !a.quiet,
                                           .crop = crop});
  o.aovs = files.aovs;
  o.comm = &world;  // under mpirun: the ranks share the work, rank 0 writes (docs/distributed.md)
  const std::string name = a.integrator.value_or(scene->defaults.integrator);
  // Counts are integrator settings: the flags override the scene's for the integrator used.
  const nlohmann::json overrides = countOverrides(name, a.photons, a.agents);
  auto integrator = makeIntegrator(name, *scene, overrides);
  // The AOV PNGs (their oracle channels are the integrator's decisions) and the inputs found by
  // loading (the meshes, the model file) join the check; then the integrator refuses what cannot
  // fit or is invalid (the model file), all before any output.
  for (const std::string& p : aovPngPaths(a.output, files.aovs, integrator->decisionGroup()))
    files.rules.output("--aov", p);
  for (const auto& m : scene->meshFiles) files.rules.input(a.scene + ": " + m.jsonPath, m.file);
  for (const auto& in : integrator->inputFiles()) files.rules.input(in.what, in.file);
  files.rules.check();
  integrator->preflight(*scene, o, settingOrigins(*integrator, *scene, overrides));

  // Everything is valid: the temporaries are created now, so that an unwritable place is found
  // before the render, and the outputs (and their missing directories) land together at the end.
  std::optional<StagedOutputs> staged;
  if (world.isRoot()) staged.emplace(files.rules.outputs());
  // The first SIGINT or SIGTERM stops the workers at a tile boundary; what they did is written
  // (marked partial) and the exit status says the run was interrupted. A second one exits at once.
  static std::atomic<bool> stop{false};
  o.stop = &stop;
  setInterruptFlag(&stop);
  RenderResult r;
  try {
    r = integrator->render(*scene, o);
  } catch (const Interrupted& e) {
    // Before the pixels: no image exists, so nothing is written (the temporaries are removed
    // as `staged` goes).
    setInterruptFlag(nullptr);
    std::cerr << "ala: interrupted while " << e.what() << ", before any pixel was rendered: wrote nothing\n";
    return 128 + interruptSignal();
  }
  if (!world.isRoot()) return stop.load() ? 128 + interruptSignal() : 0;
  r.stats["scene"] = a.scene;
  const std::vector<std::string> aovPngs = writeRenderOutputs(a, files, r, *staged);
  staged->commit();
  setInterruptFlag(nullptr);
  return reportRender(a, files, o, r, aovPngs, stop.load());
}

}  // namespace lighting::cli
