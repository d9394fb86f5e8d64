// The subcommands of `ala` that compare, describe, simulate and draw: compare, info, simulate,
// show and ludd.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "lighting/app/cli/run_commands.h"
#include "lighting/app/output_rules.h"
#include "lighting/app/registry.h"
#include "lighting/app/scene_info.h"
#include "lighting/film/false_colour.h"
#include "lighting/film/image.h"
#include "lighting/film/staged_outputs.h"
#include "lighting/scene/scene.h"

namespace lighting::cli {

namespace {

// show and ludd: one picture of a scene. Checked against the scene and its meshes, staged
// once the scene has loaded (a scene that fails to load leaves nothing behind), committed when
// drawn; the JSON names the picture, not its temporary.
template <typename Options, typename Draw>
int drawScene(const std::string& scenePath, const Options& o, Draw&& draw) {
  if (std::filesystem::path(o.output).extension() != ".png")
    throw std::runtime_error("--output '" + o.output + "': expected a path ending in .png");
  OutputRules files;
  files.input("scene", scenePath);
  files.output("--output", o.output);
  files.check();
  auto scene = loadScene(scenePath);
  for (const auto& m : scene->meshFiles) files.input(scenePath + ": " + m.jsonPath, m.file);
  files.check();
  StagedOutputs staged(files.outputs());
  Options toTemporary = o;
  toTemporary.output = staged.temporary(0);
  nlohmann::json out = draw(*scene, toTemporary);
  staged.commit();
  out["png"] = o.output;
  out["scene"] = scenePath;
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace

std::vector<std::string> splitCommas(const std::string& list) {
  std::vector<std::string> items;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) items.push_back(item);
  return items;
}

int runCompare(const CompareArgs& args) {
  const std::string &a = args.test, &b = args.reference, &diffPath = args.diff;
  const std::optional<double> maxRelmse = args.maxRelmse, scale = args.scale;
  if (!diffPath.empty() && std::filesystem::path(diffPath).extension() != ".png")
    throw std::runtime_error("--diff '" + diffPath + "': expected a path ending in .png");
  if (scale && diffPath.empty()) throw std::runtime_error("--scale: only with --diff");
  if (maxRelmse && !(std::isfinite(*maxRelmse) && *maxRelmse >= 0))
    throw std::runtime_error("--max-relmse: expected a finite number >= 0, got " +
                             std::to_string(*maxRelmse));
  OutputRules files;
  files.input("test", a);
  files.input("reference", b);
  // An EXR's picture beside it (what `ala render` writes) is the image's too.
  for (const auto& [role, image] : {std::pair{"test", a}, std::pair{"reference", b}})
    if (std::filesystem::path(image).extension() == ".exr")
      files.input(std::string("the PNG of ") + role + " '" + image + "'", replaceExtension(image, ".png"));
  if (!diffPath.empty()) files.output("--diff", diffPath);
  files.check();
  Image ia = readImage(a), ib = readImage(b);
  ImageError e = compareImages(ia, ib);
  nlohmann::json out = {{"rmse", e.rmse},
                        {"relmse", e.relmse},
                        {"nonfinite_pixels", e.nonfinitePixels},
                        {"width", ia.width},
                        {"height", ia.height}};
  if (!diffPath.empty()) {
    StagedOutputs staged(files.outputs());
    DifferenceImage d = signedDifference(ia, ib, scale);
    writeDifferencePng(staged.temporary(0), d);
    staged.commit();
    out["diff"] = {{"png", diffPath},
                   {"quantity", "luminance(test) - luminance(reference)"},
                   {"scale", d.scale},
                   {"mean_abs", d.meanAbs},
                   {"max_abs", d.maxAbs},
                   {"width", d.width},
                   {"height", d.height + colourBarRows(d.height)},
                   {"colour_bar_rows", colourBarRows(d.height)}};
  }
  std::cout << out.dump() << "\n";
  if (e.nonfinitePixels > 0) return 1;
  if (maxRelmse && e.relmse > *maxRelmse) return 1;
  return 0;
}

int runInfo(const std::string& path) {
  auto scene = loadScene(path);
  std::cout << sceneInfo(*scene, path).dump(2) << "\n";
  return 0;
}

int runSimulate(const std::string& scenePath, const SimulateOptions& o) {
  auto scene = loadScene(scenePath);
  nlohmann::json summary = simulate(*scene, scenePath, o);
  std::cout << summary.dump(2) << "\n";
  return 0;
}

int runShow(const std::string& scenePath, const ShowOptions& o) {
  return drawScene(scenePath, o, [](const Scene& s, const ShowOptions& x) { return show(s, x); });
}

int runLudd(const std::string& scenePath, const LuddMapOptions& o) {
  return drawScene(scenePath, o, [](const Scene& s, const LuddMapOptions& x) { return luddMap(s, x); });
}

}  // namespace lighting::cli
