// The `ala` command-line program: render a scene, compare two images.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <optional>

#include "framework/core/strict_json.h"
#include "lighting/app/registry.h"
#include "lighting/film/image.h"
#include "lighting/render/integrator.h"
#include "lighting/scene/scene.h"
#include "lighting/scene/scene_hash.h"

namespace {

struct RenderArgs {
  std::string scene, output, statsPath, integrator;
  std::optional<int> spp, width, height, maxDepth;
  std::optional<std::int64_t> photons, agents;
  std::optional<std::uint64_t> seed;
  int threads = 0;
  bool quiet = false;
};

void ensureParentDirectory(const std::string& path, const char* what) {
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec || !std::filesystem::is_directory(parent))
    throw std::runtime_error(std::string(what) + " '" + path + "': cannot create directory '" +
                             parent.string() + "'" + (ec ? ": " + ec.message() : ""));
}

int runRender(const RenderArgs& a) {
  if (std::filesystem::path(a.output).extension() != ".exr")
    throw std::runtime_error("--output '" + a.output + "': expected a path ending in .exr");
  ensureParentDirectory(a.output, "--output");
  if (!a.statsPath.empty()) ensureParentDirectory(a.statsPath, "--stats");

  auto scene = lighting::loadScene(a.scene);
  lighting::RenderOptions o;
  o.width = a.width.value_or(scene->width);
  o.height = a.height.value_or(scene->height);
  o.spp = a.spp.value_or(scene->defaults.spp);
  o.seed = a.seed.value_or(scene->defaults.seed);
  o.maxDepth = a.maxDepth.value_or(scene->defaults.maxDepth);
  o.threads = a.threads;
  o.progress = !a.quiet;
  // Counts are integrator settings: the flags override the scene's for the integrator used.
  const std::string name = a.integrator.empty() ? scene->defaults.integrator : a.integrator;
  const std::vector<std::string> counts = lighting::integratorCounts(name);
  auto takes = [&](const char* key) { return std::find(counts.begin(), counts.end(), key) != counts.end(); };
  nlohmann::json overrides = nlohmann::json::object();
  if (a.photons) {
    if (!takes("photons"))
      throw std::runtime_error("--photons: the " + name + " integrator traces no photons");
    overrides["photons"] = *a.photons;
  }
  if (a.agents) {
    if (!takes("agents")) throw std::runtime_error("--agents: the " + name + " integrator casts no agents");
    overrides["agents"] = *a.agents;
  }
  auto integrator = lighting::makeIntegrator(name, *scene, overrides);

  lighting::RenderResult r = integrator->render(*scene, o);
  r.stats["scene"] = a.scene;

  std::string png = lighting::replaceExtension(a.output, ".png");
  lighting::writeImage(a.output, r.image);
  lighting::writePngSrgb(png, r.image);
  if (!a.statsPath.empty()) lighting::writeTextFile(a.statsPath, r.stats.dump(2) + "\n");
  if (!a.quiet)
    std::cerr << "ala: " << r.stats["integrator"].get<std::string>() << ", " << o.width << "x" << o.height
              << ", " << o.spp << " spp, " << r.stats["threads"]
              << " threads: " << r.stats["time"]["total_s"].get<double>() << " s\nala: wrote " << a.output
              << " (linear EXR) and " << png << " (sRGB PNG)"
              << (a.statsPath.empty() ? "" : " and " + a.statsPath) << "\n";
  return 0;
}

int runCompare(const std::string& a, const std::string& b, std::optional<double> maxRelmse) {
  lighting::Image ia = lighting::readImage(a), ib = lighting::readImage(b);
  lighting::ImageError e = lighting::compareImages(ia, ib);
  nlohmann::json out = {{"rmse", e.rmse},
                        {"relmse", e.relmse},
                        {"nonfinite_pixels", e.nonfinitePixels},
                        {"width", ia.width},
                        {"height", ia.height}};
  std::cout << out.dump() << "\n";
  if (e.nonfinitePixels > 0) return 1;
  if (maxRelmse && e.relmse > *maxRelmse) return 1;
  return 0;
}

int runInfo(const std::string& path) {
  auto scene = lighting::loadScene(path);
  nlohmann::json lights = nlohmann::json::array();
  for (const auto& l : scene->lights) lights.push_back(l.name());
  const lighting::Bounds3& b = scene->bounds();
  nlohmann::json out = {{"scene", path},
                        {"fingerprint", lighting::sceneFingerprint(path)},
                        {"width", scene->width},
                        {"height", scene->height},
                        {"materials", scene->materials.size()},
                        {"shapes", scene->shapes.size()},
                        {"triangles", scene->triangleCount()},
                        {"lights", lights},
                        {"has_specular", scene->hasSpecular()},
                        {"bounds", {{b.lo.x, b.lo.y, b.lo.z}, {b.hi.x, b.hi.y, b.hi.z}}},
                        {"bvh_bytes", scene->bvhBytes()}};
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ala: photon mapping with Autonomous Lighting Agents (Herubel, Biri, Deverly, ISVC 2009)"};
  app.require_subcommand(1);

  RenderArgs ra;
  CLI::App* render =
      app.add_subcommand("render", "Render a JSON scene to a linear EXR (and an sRGB PNG beside it)");
  render->add_option("scene", ra.scene, "Scene file (JSON, see docs/scene-format.md)")->required();
  render->add_option("--integrator", ra.integrator,
                     "Integrator: " + lighting::knownIntegrators() + " (default: the scene's)");
  render->add_option("--spp", ra.spp, "Samples per pixel (default: the scene's)")
      ->check(CLI::Range(1, 1 << 20));
  render->add_option("--width", ra.width, "Image width in pixels (default: the scene's)")
      ->check(CLI::Range(1, 16384));
  render->add_option("--height", ra.height, "Image height in pixels (default: the scene's)")
      ->check(CLI::Range(1, 16384));
  render->add_option("--threads", ra.threads, "Worker threads, 0 for all cores")->check(CLI::Range(0, 4096));
  render->add_option("--seed", ra.seed, "Random seed (default: the scene's)");
  render->add_option("--max-depth", ra.maxDepth, "Maximum path length in segments")
      ->check(CLI::Range(1, 1024));
  render->add_option("--photons", ra.photons, "Photons to trace (pm; ala's caustic map)")
      ->check(CLI::Range(int64_t{1}, int64_t{2000000000}));
  render->add_option("--agents", ra.agents, "Agent rays cast from the lights (ALA integrator)")
      ->check(CLI::Range(int64_t{1}, int64_t{2000000000}));
  render->add_option("-o,--output", ra.output, "Output image, ending in .exr")->required();
  render->add_option("--stats", ra.statsPath,
                     "Write statistics (times, memory, rays, skipped stages) as JSON");
  render->add_flag("-q,--quiet", ra.quiet, "No progress bar or summary");

  std::string ca, cb;
  std::optional<double> maxRelmse;
  CLI::App* compare =
      app.add_subcommand("compare", "Compare two images: prints {rmse, relmse, nonfinite_pixels} as JSON");
  compare->add_option("test", ca, "Image to judge")->required();
  compare->add_option("reference", cb, "Reference image")->required();
  compare->add_option("--max-relmse", maxRelmse, "Exit with status 1 if relMSE exceeds this");

  std::string infoScene;
  CLI::App* info = app.add_subcommand(
      "info", "Validate a scene and print a summary (with its content fingerprint) as JSON");
  info->add_option("scene", infoScene, "Scene file")->required();

  try {
    app.parse(argc, argv);
    if (*info) return runInfo(infoScene);
    if (*render) return runRender(ra);
    if (*compare) return runCompare(ca, cb, maxRelmse);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "ala: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
