// The bidirectional integrators against the path tracer, within noise: each technique family
// alone (unweighted) converges to the path tracer's paths of the lengths it can sample, and the
// MIS-weighted whole to the path tracer's image, on the Cornell box with its glass ball made
// diffuse. The noise of a mean is measured, not assumed: two renders of different seeds give
// it from the spread of their difference.

#include <cmath>

#include "lighting/app/registry.h"
#include "lighting/film/image.h"
#include "tests/lighting/test_util.h"

namespace {

std::unique_ptr<lighting::Scene> diffuseCornellBox() {
  auto scene = lighting::loadScene(testutil::sourcePath("scenes/cornell-box.json"));
  for (lighting::Material& m : scene->materials)
    if (m.isSpecular()) {
      m.type = lighting::MaterialType::Diffuse;
      m.albedo = lighting::Rgb(0.6f);
    }
  return scene;
}

lighting::Image render(const lighting::Scene& scene, const std::string& integrator,
                       const nlohmann::json& settings, int size, int spp, std::uint64_t seed, int maxDepth) {
  return lighting::makeIntegrator(integrator, scene, {}, settings)
      ->render(scene, testutil::renderOptions(size, size, spp, seed, 0, maxDepth))
      .image;
}

// A mean over a region and its standard error, from two independent renders a and b.
struct Measured {
  double mean = 0, error = 0;
};

Measured measure(const lighting::Image& a, const lighting::Image& b, int x0, int y0, int x1, int y1) {
  double sum = 0, spread = 0;
  const int n = (x1 - x0) * (y1 - y0);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const double la = lighting::luminance(a.at(x, y)), lb = lighting::luminance(b.at(x, y));
      sum += 0.5 * (la + lb);
      spread += (la - lb) * (la - lb);
    }
  // Var(a - b) = 2 Var(pixel); the mean of n pixels' (a + b) / 2 has variance Var(pixel) / (2n).
  return {sum / n, std::sqrt(spread / n) / (2.0 * std::sqrt(static_cast<double>(n)))};
}

// Pixel by pixel a - b (the path tracer's paths longer than b's max depth, from one run each).
lighting::Image minus(lighting::Image a, const lighting::Image& b) {
  for (std::size_t i = 0; i < a.pixels.size(); ++i) a.pixels[i] -= b.pixels[i];
  return a;
}

// Whole image and its four quadrants: `test` within 4 standard errors of `reference`, and within
// `bias` x the reference (what a biased estimator may add).
void expectWithinNoise(const lighting::Image* test, const lighting::Image* reference, const std::string& what,
                       double bias = 0.0) {
  const int w = test[0].width, h = test[0].height;
  const int regions[5][4] = {
      {0, 0, w, h}, {0, 0, w / 2, h / 2}, {w / 2, 0, w, h / 2}, {0, h / 2, w / 2, h}, {w / 2, h / 2, w, h}};
  for (const auto& r : regions) {
    const Measured t = measure(test[0], test[1], r[0], r[1], r[2], r[3]);
    const Measured ref = measure(reference[0], reference[1], r[0], r[1], r[2], r[3]);
    const double allowed = 4.0 * std::hypot(t.error, ref.error) + bias * ref.mean;
    std::cout << "[ " << what << " ] region (" << r[0] << "," << r[1] << ")-(" << r[2] << "," << r[3]
              << "): " << t.mean << " +- " << t.error << ", path " << ref.mean << " +- " << ref.error << "\n";
    EXPECT_NEAR(t.mean, ref.mean, allowed) << what << " in region (" << r[0] << "," << r[1] << ")";
    EXPECT_GT(ref.mean, 0.01) << "the region must be lit, or the test means nothing";
  }
}

constexpr int kSize = 24, kMaxDepth = 5;

// The path tracer's paths of lengths [minLength, kMaxDepth], as two independent images.
std::array<lighting::Image, 2> pathReference(const lighting::Scene& scene, int minLength) {
  std::array<lighting::Image, 2> out;
  for (int k = 0; k < 2; ++k) {
    const std::uint64_t seed = 100 + static_cast<std::uint64_t>(k);
    out[k] = render(scene, "path", {}, kSize, 512, seed, kMaxDepth);
    if (minLength > 1) out[k] = minus(out[k], render(scene, "path", {}, kSize, 512, seed, minLength - 1));
  }
  return out;
}

struct Family {
  std::string integrator, strategy;
  int minLength;  // the shortest path the family samples
};

class TechniqueFamily : public ::testing::TestWithParam<Family> {};

TEST_P(TechniqueFamily, AloneConvergesToThePathTracersPathsOfItsLengths) {
  const Family& f = GetParam();
  auto scene = diffuseCornellBox();
  nlohmann::json settings = {{"strategy", f.strategy}};
  double bias = 0.0;
  if (f.strategy == "merge") {  // a radius large enough for few iterations; its bias allowed
    settings["radius_factor"] = 0.01;
    bias = 0.03;
  }
  const lighting::Image test[2] = {render(*scene, f.integrator, settings, kSize, 64, 1, kMaxDepth),
                                   render(*scene, f.integrator, settings, kSize, 64, 2, kMaxDepth)};
  const auto reference = pathReference(*scene, f.minLength);
  expectWithinNoise(test, reference.data(), f.integrator + " " + f.strategy, bias);
}

INSTANTIATE_TEST_SUITE_P(Bidirectional, TechniqueFamily,
                         ::testing::Values(Family{"bdpt", "s=0", 1}, Family{"bdpt", "s=1", 2},
                                           Family{"bdpt", "s=2", 2}, Family{"bdpt", "s=3", 3},
                                           Family{"bdpt", "t=1", 2}, Family{"bdpt", "t=2", 1},
                                           Family{"bdpt", "t=3", 2}, Family{"vcm", "merge", 2}),
                         [](const ::testing::TestParamInfo<Family>& info) {
                           std::string name = info.param.integrator + "_" + info.param.strategy;
                           for (char& c : name)
                             if (c == '=') c = '_';
                           return name;
                         });

class AgainstPathTracer : public ::testing::TestWithParam<std::string> {};

TEST_P(AgainstPathTracer, CornellBoxWithoutGlassMatchesInMeanAndPerRegion) {
  auto scene = diffuseCornellBox();
  const int depth = scene->defaults.maxDepth;
  const lighting::Image test[2] = {render(*scene, GetParam(), {}, 32, 32, 1, depth),
                                   render(*scene, GetParam(), {}, 32, 32, 2, depth)};
  const lighting::Image reference[2] = {render(*scene, "path", {}, 32, 256, 3, depth),
                                        render(*scene, "path", {}, 32, 256, 4, depth)};
  expectWithinNoise(test, reference, GetParam() + " cornell");
}

INSTANTIATE_TEST_SUITE_P(Bidirectional, AgainstPathTracer, ::testing::Values("bdpt", "vcm"));

}  // namespace
