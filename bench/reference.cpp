#include "bench/reference.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "bench/crops.h"
#include "bench/run.h"
#include "lighting/app/registry.h"
#include "lighting/scene/scene.h"
#include "lighting/scene/scene_hash.h"

namespace bench {

namespace fs = std::filesystem;

std::string referenceCacheDir() {
  if (const char* env = std::getenv("ALA_REFERENCE_CACHE"); env && *env) return env;
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  fs::path dir = ec ? fs::current_path() : exe.parent_path();
  return (dir / "reference-cache").string();
}

namespace {
// The size of a half: the film, or the crops stacked top to bottom (crops.h: gatherCrops).
void halfSize(int width, int height, const std::vector<JudgeCrop>& crops, int& w, int& h) {
  w = crops.empty() ? width : crops.front().size;
  h = crops.empty() ? height : crops.front().size * static_cast<int>(crops.size());
}

// What renders the two halves of one reference: the film, its crops (none: the whole film), the
// integrator, the settings set beside the scene's (a bidirectional reference's light sub-paths on
// crops, as in the reference's settings and cache key) and the threads.
struct HalfJob {
  const lighting::Scene& scene;
  int width, height, spp, threads;
  const std::vector<JudgeCrop>& crops;
  const std::string& integrator;
  const nlohmann::json& extra;
};

// Piece `piece` of crop `k` (its pixels rendered as `image`) placed in the stacked image at the
// crop's own positions (gatherCrops' layout).
void placePiece(const JudgeCrop& crop, std::size_t k, const lighting::PixelRect& piece,
                const lighting::Image& image, lighting::Image& stacked) {
  const int side = crop.size;
  for (int py = piece.y0; py < piece.y1; ++py)
    for (int px = piece.x0; px < piece.x1; ++px) {
      const int i = (px - crop.x + crop.cell.width()) % crop.cell.width();
      const int j = (py - crop.y + crop.cell.height()) % crop.cell.height();
      stacked.pixels[(k * side + static_cast<std::size_t>(j)) * side + i] =
          image.pixels[static_cast<std::size_t>(py - piece.y0) * piece.width() + (px - piece.x0)];
    }
}

// Crop `k` of `job.crops` rendered by the path tracer (`budget`, `settings`): each of its pieces a
// crop render, placed in the stacked image.
double renderCrop(const HalfJob& job, std::size_t k, const Budget& budget, RunSettings settings,
                  lighting::Image& stacked) {
  double seconds = 0;
  for (const lighting::PixelRect& piece : job.crops[k].pieces()) {
    settings.crop = piece;
    RunResult r = runIntegrator(job.scene, "path", budget, settings);
    seconds += r.seconds;
    placePiece(job.crops[k], k, piece, r.image, stacked);
  }
  return seconds;
}

// Every piece of every crop rendered at once by bdpt or vcm (one light side for all the windows,
// job.extra's light sub-paths per iteration), placed in the stacked image.
double renderBidirCrops(const HalfJob& job, const Budget& budget, RunSettings settings,
                        lighting::Image& stacked) {
  std::vector<lighting::PixelRect> windows;
  std::vector<std::size_t> owner;
  for (std::size_t k = 0; k < job.crops.size(); ++k)
    for (const lighting::PixelRect& piece : job.crops[k].pieces()) {
      windows.push_back(piece);
      owner.push_back(k);
    }
  WindowsResult r = runWindows(job.scene, job.integrator, budget, settings, windows);
  for (std::size_t w = 0; w < windows.size(); ++w)
    placePiece(job.crops[owner[w]], owner[w], windows[w], r.images[w], stacked);
  return r.seconds;
}

// One half rendered now with `seed`: the whole film, or its crops stacked. The path tracer
// renders each crop alone; bdpt and vcm render all the crops in one render, their light
// sub-paths shared.
lighting::Image renderHalf(const HalfJob& job, unsigned seed, double& renderSeconds) {
  RunSettings s;
  s.width = job.width;
  s.height = job.height;
  s.threads = job.threads;
  s.seed = seed;
  s.extra = job.extra;
  s.progress = ::isatty(2);
  Budget b;
  b.spp = job.spp;
  if (!job.crops.empty()) {
    int w = 0, h = 0;
    halfSize(job.width, job.height, job.crops, w, h);
    lighting::Image image(w, h);
    if (job.integrator == "path") {
      s.progress = false;
      for (std::size_t k = 0; k < job.crops.size(); ++k) renderSeconds += renderCrop(job, k, b, s, image);
    } else {
      renderSeconds += renderBidirCrops(job, b, s, image);
    }
    return image;
  }
  RunResult r = runIntegrator(job.scene, job.integrator, b, s);
  renderSeconds += r.seconds;
  return std::move(r.image);
}

// One half: read from the cache or rendered now (and cached). Returns whether it was cached.
bool referenceHalf(const HalfJob& job, const fs::path& file, unsigned seed, lighting::Image& image,
                   double& renderSeconds) {
  int w = 0, h = 0;
  halfSize(job.width, job.height, job.crops, w, h);
  if (fs::exists(file)) {
    image = lighting::readImage(file.string());
    if (image.width != w || image.height != h)
      throw std::runtime_error("cached reference " + file.string() + " is " + std::to_string(image.width) +
                               "x" + std::to_string(image.height) + ", expected " + std::to_string(w) + "x" +
                               std::to_string(h) + "; delete it");
    return true;
  }
  std::cerr << "ala-bench: rendering the " << job.integrator << " reference half " << file << " (" << job.spp
            << " spp" << (job.crops.empty() ? "" : ", " + std::to_string(job.crops.size()) + " crops")
            << ")\n";
  image = renderHalf(job, seed, renderSeconds);
  fs::create_directories(file.parent_path());
  lighting::writeImage(file.string(), image);  // atomic: temporary file, then rename
  return false;
}

// 16 hex digits of FNV-1a 64 over `text`.
std::string digest(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (char ch : text) {
    hash ^= static_cast<unsigned char>(ch);
    hash *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

// "-crops<N>x<S>-<digest of the crops' bounds>": the crops in the cache key.
std::string cropsKey(const std::vector<JudgeCrop>& crops) {
  if (crops.empty()) return "";
  std::string bounds;
  for (const JudgeCrop& c : crops)
    bounds += c.cell.text() + "@" + std::to_string(c.x) + "," + std::to_string(c.y) + ";";
  return "-crops" + std::to_string(crops.size()) + "x" + std::to_string(crops.front().size) + "-" +
         digest(bounds);
}

// "-<integrator>-<digest of its settings>" for bdpt and vcm (their render.bdpt / render.vcm
// settings change the image and are not in the scene's fingerprint); nothing for the path
// tracer, so that the path-traced references already cached keep their names and are reused.
std::string integratorKey(const std::string& integrator, const nlohmann::json& settings) {
  return integrator == "path" ? "" : "-" + integrator + "-" + digest(settings.dump());
}
}  // namespace

std::int64_t cropLightPaths(const std::vector<JudgeCrop>& crops, int width, int height) {
  std::int64_t judged = 0;
  for (const JudgeCrop& c : crops) judged += static_cast<std::int64_t>(c.size) * c.size;
  return std::min<std::int64_t>(kCropLightPathsPerPixel * judged, static_cast<std::int64_t>(width) * height);
}

const std::vector<std::string>& referenceIntegrators() {
  static const std::vector<std::string> names = {"path", "bdpt", "vcm"};
  return names;
}

Reference loadReference(const std::string& scenePath, int width, int height, int totalSpp, int threads,
                        const std::vector<JudgeCrop>& crops, const std::string& integrator) {
  if (totalSpp < 2 || totalSpp % 2 != 0)
    throw std::invalid_argument("--reference-spp " + std::to_string(totalSpp) +
                                ": expected an even count >= 2 (it is split between two halves)");
  const std::vector<std::string>& known = referenceIntegrators();
  if (std::find(known.begin(), known.end(), integrator) == known.end())
    throw std::invalid_argument("--reference-integrator '" + integrator + "': expected path, bdpt or vcm");
  const int half = totalSpp / 2;
  auto scene = lighting::loadScene(scenePath);
  Reference ref;
  ref.integrator = integrator;
  nlohmann::json extra = nlohmann::json::object();
  if (!crops.empty() && integrator != "path") extra["light_paths"] = cropLightPaths(crops, width, height);
  ref.settings = lighting::makeIntegrator(integrator, *scene, nlohmann::json::object(), extra)->settings();
  // The fingerprint leaves out the "render" object, but its max_depth changes the image, and so
  // do a bidirectional integrator's settings.
  const std::string stem = fs::path(scenePath).stem().string() + "-" + lighting::sceneFingerprint(scenePath) +
                           "-" + std::to_string(width) + "x" + std::to_string(height) + cropsKey(crops) +
                           "-" + std::to_string(half) + "spp-depth" +
                           std::to_string(scene->defaults.maxDepth) +
                           integratorKey(integrator, ref.settings) + "-seed";
  const fs::path dir = referenceCacheDir();
  ref.spp = totalSpp;
  ref.crops = crops;
  ref.pathA = (dir / (stem + std::to_string(kReferenceSeedA) + ".exr")).string();
  ref.pathB = (dir / (stem + std::to_string(kReferenceSeedB) + ".exr")).string();
  lighting::Image a, b;
  const HalfJob job{*scene, width, height, half, threads, crops, integrator, extra};
  bool cachedA = referenceHalf(job, ref.pathA, kReferenceSeedA, a, ref.renderSeconds);
  bool cachedB = referenceHalf(job, ref.pathB, kReferenceSeedB, b, ref.renderSeconds);
  ref.cached = cachedA && cachedB;
  ref.image = meanOfHalves(a, b);
  ref.floor = referenceFloor(a, b);
  // Each crop's floor, the same estimate on its pixels: the per-crop errors are corrected by them.
  for (std::size_t k = 0; k < crops.size(); ++k) {
    const int side = crops[k].size;
    ref.cropFloors.push_back(referenceFloor(stackedCrop(a, k, side), stackedCrop(b, k, side)));
  }
  return ref;
}

nlohmann::json referenceJson(const Reference& r) {
  nlohmann::json j = {{"integrator", r.integrator},
                      {"settings", r.settings},
                      {"spp", r.spp},
                      {"floor", r.floor},
                      {"judged_above", kFloorMargin * r.floor},
                      {"spp_per_half", r.spp / 2},
                      {"seeds", {kReferenceSeedA, kReferenceSeedB}},
                      {"halves", {r.pathA, r.pathB}},
                      {"cached", r.cached},
                      {"render_seconds", r.renderSeconds}};
  if (!r.crops.empty()) {
    nlohmann::json crops = nlohmann::json::array();
    auto rect = [](const lighting::PixelRect& p) { return nlohmann::json::array({p.x0, p.y0, p.x1, p.y1}); };
    for (const JudgeCrop& c : r.crops) {
      nlohmann::json pieces = nlohmann::json::array();
      for (const lighting::PixelRect& p : c.pieces()) pieces.push_back(rect(p));
      crops.push_back({{"cell", rect(c.cell)}, {"corner", {c.x, c.y}}, {"pieces", pieces}});
    }
    j["crops"] = crops;
    j["crop_size"] = r.crops.front().size;
  }
  return j;
}

double meanBias(const lighting::Image& test, const lighting::Image& reference) {
  auto mean = [](const lighting::Image& img) {
    double sum = 0;
    for (const lighting::Rgb& p : img.pixels)
      if (std::isfinite(lighting::luminance(p))) sum += lighting::luminance(p);
    return img.pixels.empty() ? 0.0 : sum / static_cast<double>(img.pixels.size());
  };
  const double r = mean(reference);
  return r > 0 ? mean(test) / r - 1.0 : 0.0;
}

Score scoreAgainst(const lighting::Image& test, const Reference& reference, const std::string& what) {
  const bool cropped = !reference.crops.empty();
  const lighting::Image gathered = cropped ? gatherCrops(test, reference.crops) : lighting::Image();
  const lighting::Image& judged = cropped ? gathered : test;
  lighting::ImageError e = lighting::compareImages(judged, reference.image);
  Score s;
  CorrectedError c = correctError(e.relmse, reference.floor);
  s.relmse = c.corrected;
  s.relmseRaw = c.raw;
  s.rmse = e.rmse;
  s.meanBias = meanBias(judged, reference.image);
  s.nonfinitePixels = e.nonfinitePixels;
  s.judgement = judgeAgainstFloor(c.corrected, reference.floor, reference.spp, what);
  for (std::size_t k = 0; k < reference.crops.size(); ++k) {
    const int side = reference.crops[k].size;
    const double raw =
        lighting::compareImages(stackedCrop(judged, k, side), stackedCrop(reference.image, k, side)).relmse;
    s.cropRelmse.push_back(correctError(raw, reference.cropFloors[k]).corrected);
  }
  s.relmseStderr = stratifiedStderr(s.cropRelmse);
  return s;
}

nlohmann::json scoreJson(const Score& s) {
  nlohmann::json j = {{"relmse", s.relmse},
                      {"relmse_raw", s.relmseRaw},
                      {"rmse", s.rmse},
                      {"mean_bias", s.meanBias},
                      {"nonfinite_pixels", s.nonfinitePixels},
                      {"below_floor", !s.judgement.judgeable}};
  if (!s.cropRelmse.empty()) j["crop_relmse_stderr"] = s.relmseStderr;
  return j;
}

}  // namespace bench
