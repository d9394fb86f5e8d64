#include "lighting/render/aov.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "lighting/film/false_colour.h"
#include "lighting/render/tile_driver.h"

namespace lighting {

namespace {
const std::vector<std::string> kOracleChannels = {"shadow_traced",
                                                  "shadow_visible",
                                                  "shadow_occluded",
                                                  "irradiance_interpolated",
                                                  "irradiance_recomputed_few_sensors",
                                                  "irradiance_recomputed_far"};
}  // namespace

AovSelection AovSelection::parse(const std::string& list) {
  AovSelection s;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    if (item == "all")
      s.albedo = s.normal = s.depth = s.oracle = true;
    else if (item == "albedo")
      s.albedo = true;
    else if (item == "normal")
      s.normal = true;
    else if (item == "depth")
      s.depth = true;
    else if (item == "oracle")
      s.oracle = true;
    else
      throw std::invalid_argument("--aov: unknown layer '" + item +
                                  "' (expected albedo, normal, depth, oracle or all)");
  }
  return s;
}

AovFilm::AovFilm(int width, int height, AovSelection selection)
    : width_(width),
      height_(height),
      selection_(selection),
      sums_(static_cast<std::size_t>(width) * height * kSlots, 0.0) {}

void AovFilm::addSample(std::size_t pixel, const Scene& scene, const Ray& ray, const RayCounts& c) {
  double* s = &sums_[pixel * kSlots];
  if (selection_.albedo || selection_.normal || selection_.depth) {
    SurfaceHit hit;
    if (scene.intersect(ray, hit)) {
      Rgb albedo =
          hit.material >= 0 ? scene.materials[static_cast<std::size_t>(hit.material)].albedo : Rgb(0.0f);
      for (int k = 0; k < 3; ++k) {
        s[k] += albedo[k];
        s[3 + k] += hit.ns[k];
      }
      s[6] += hit.t;
    }
  }
  s[7] += static_cast<double>(c.shadow);
  s[8] += static_cast<double>(c.shadowVisible);
  s[9] += static_cast<double>(c.shadowOccluded);
  s[10] += static_cast<double>(c.indirectInterpolated);
  s[11] += static_cast<double>(c.indirectRecomputedFew);
  s[12] += static_cast<double>(c.indirectRecomputedFar);
}

std::vector<AovLayer> AovFilm::layers(int samples) const {
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  std::vector<AovLayer> out;
  auto layer = [&](const char* name, std::vector<std::string> channels, auto value) {
    AovLayer l{name, std::move(channels), {}};
    l.values.resize(n * l.channels.size());
    for (std::size_t p = 0; p < n; ++p)
      for (std::size_t c = 0; c < l.channels.size(); ++c)
        l.values[p * l.channels.size() + c] = static_cast<float>(value(&sums_[p * kSlots], c));
    out.push_back(std::move(l));
  };
  const double inv = samples > 0 ? 1.0 / samples : 0.0;
  if (selection_.albedo)
    layer("albedo", {"R", "G", "B"}, [&](const double* s, std::size_t c) { return s[c] * inv; });
  if (selection_.normal)
    layer("normal", {"X", "Y", "Z"}, [&](const double* s, std::size_t c) { return s[3 + c] * inv; });
  if (selection_.depth) layer("depth", {"Z"}, [&](const double* s, std::size_t) { return s[6] * inv; });
  if (selection_.oracle)
    layer("oracle", kOracleChannels, [](const double* s, std::size_t c) {
      const double* group = c < 3 ? s + 7 : s + 10;
      double total = group[0] + group[1] + group[2];
      return total > 0 ? group[c % 3] / total : 0.0;
    });
  return out;
}

std::vector<std::string> writeImageWithAovs(const std::string& exrPath, const Image& image,
                                            const std::vector<AovLayer>& layers,
                                            const std::function<std::string(const std::string&)>& fileFor) {
  const auto file = [&](const std::string& path) { return fileFor ? fileFor(path) : path; };
  const std::size_t n = image.pixels.size();
  std::vector<std::string> names = {"R", "G", "B"};
  for (const AovLayer& l : layers)
    for (const std::string& c : l.channels) names.push_back(l.name + "." + c);
  std::vector<float> data(n * names.size());
  for (std::size_t p = 0; p < n; ++p) {
    float* d = &data[p * names.size()];
    for (int c = 0; c < 3; ++c) *d++ = image.pixels[p][c];
    for (const AovLayer& l : layers)
      for (std::size_t c = 0; c < l.channels.size(); ++c) *d++ = l.at(p, c);
  }
  writeExrChannels(file(exrPath), image.width, image.height, names, data);

  std::vector<std::string> written;
  const std::string stem = replaceExtension(exrPath, "");
  std::vector<std::array<float, 3>> rgb(n);
  for (const AovLayer& l : layers) {
    if (l.name == "albedo") {
      Image albedo(image.width, image.height);
      for (std::size_t p = 0; p < n; ++p) albedo.pixels[p] = Rgb(l.at(p, 0), l.at(p, 1), l.at(p, 2));
      written.push_back(stem + ".albedo.png");
      writePngSrgb(file(written.back()), albedo);
    } else if (l.name == "normal") {
      for (std::size_t p = 0; p < n; ++p)
        for (int c = 0; c < 3; ++c) rgb[p][c] = 0.5f * (l.at(p, c) + 1.0f);
      written.push_back(stem + ".normal.png");
      writeColourPng(file(written.back()), image.width, image.height, rgb);
    } else if (l.name == "depth") {
      std::vector<double> depth(l.values.begin(), l.values.end());
      const double far = depth.empty() ? 0.0 : *std::max_element(depth.begin(), depth.end());
      written.push_back(stem + ".depth.png");
      writeFalseColourPng(file(written.back()), image.width, image.height, depth, 0.0, far);
    } else {
      for (std::size_t c = 0; c < l.channels.size(); ++c) {
        std::vector<double> share(n);
        for (std::size_t p = 0; p < n; ++p) share[p] = l.at(p, c);
        written.push_back(stem + "." + l.name + "." + l.channels[c] + ".png");
        writeFalseColourPng(file(written.back()), image.width, image.height, share, 0.0, 1.0);
      }
    }
  }
  return written;
}

std::vector<std::string> aovPngPaths(const std::string& exrPath, const AovSelection& selection) {
  const std::string stem = replaceExtension(exrPath, "");
  std::vector<std::string> paths;
  if (selection.albedo) paths.push_back(stem + ".albedo.png");
  if (selection.normal) paths.push_back(stem + ".normal.png");
  if (selection.depth) paths.push_back(stem + ".depth.png");
  if (selection.oracle)
    for (const std::string& c : kOracleChannels) paths.push_back(stem + ".oracle." + c + ".png");
  return paths;
}

}  // namespace lighting
