// AOVs (lighting/render/aov.h): the layers every integrator gives (albedo, normal, depth), the
// oracle's decisions as shares that sum to 1, an image that does not change when they are on,
// and the multi-layer EXR that oiiotool reads.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>

#include "lighting/app/registry.h"
#include "lighting/render/aov.h"
#include "tests/lighting/test_util.h"

namespace {

const lighting::Scene& cornell() {
  static std::unique_ptr<lighting::Scene> scene =
      lighting::loadScene(testutil::sourcePath("scenes/cornell-box.json"));
  return *scene;
}

lighting::RenderResult renderWith(const std::string& integrator, const std::string& aovs, int size = 32) {
  lighting::RenderOptions o;
  o.width = o.height = size;
  o.spp = 2;
  o.seed = 4;
  o.threads = 2;
  o.maxDepth = cornell().defaults.maxDepth;
  if (!aovs.empty()) o.aovs = lighting::AovSelection::parse(aovs);
  nlohmann::json settings = nlohmann::json::object();
  if (integrator == "ala") settings = {{"agents", 3000}, {"photons", 5000}};
  if (integrator == "pm") settings = {{"photons", 5000}};
  return lighting::makeIntegrator(integrator, settings)->render(cornell(), o);
}

const lighting::AovLayer& layer(const lighting::RenderResult& r, const std::string& name) {
  for (const auto& l : r.aovs)
    if (l.name == name) return l;
  throw std::runtime_error("no layer " + name);
}

// Each group of shares (channels [first, first + size)) sums to 1 where the pixel took a
// decision, and is all 0 elsewhere; returns how many pixels took one.
std::size_t checkShares(const lighting::AovLayer& oracle, std::size_t first, std::size_t size = 3) {
  std::size_t decided = 0;
  for (std::size_t p = 0; p < oracle.values.size() / oracle.channels.size(); ++p) {
    float sum = 0;
    for (std::size_t c = first; c < first + size; ++c) {
      EXPECT_GE(oracle.at(p, c), 0.0f);
      sum += oracle.at(p, c);
    }
    if (sum == 0) continue;
    ++decided;
    EXPECT_NEAR(sum, 1.0f, 1e-5f) << "pixel " << p;
  }
  return decided;
}

TEST(Aov, OracleSharesSumToOneAndAlaAnswersSomeShadowQuestions) {
  lighting::RenderResult r = renderWith("ala", "oracle");
  ASSERT_EQ(r.aovs.size(), 1u);
  const lighting::AovLayer& o = layer(r, "oracle");
  ASSERT_EQ(o.channels, (std::vector<std::string>{
                            "shadow_traced", "shadow_visible", "shadow_occluded", "irradiance_interpolated",
                            "irradiance_recomputed_few_sensors", "irradiance_recomputed_far"}));
  EXPECT_GT(checkShares(o, 0), 32u * 32u / 2);  // most pixels see a diffuse surface
  EXPECT_GT(checkShares(o, 3), 32u * 32u / 2);
  // The layers are the integrator's own record: summed over pixels, the decisions are the stats'.
  double visible = 0, traced = 0;
  for (std::size_t p = 0; p < 32u * 32u; ++p) {
    visible += o.at(p, 1);
    traced += o.at(p, 0);
  }
  EXPECT_GT(visible, 0.0);
  EXPECT_GT(traced, 0.0);
  EXPECT_GT(r.stats["oracle"]["shadow"]["visible"].get<double>(), 0.0);
  EXPECT_EQ(r.rays.shadowVisible, r.stats["oracle"]["shadow"]["visible"].get<std::uint64_t>());
  EXPECT_EQ(r.rays.decisions[0] + r.rays.decisions[1] + r.rays.decisions[2],
            r.stats["oracle"]["irradiance"]["recomputed"].get<std::uint64_t>() +
                r.stats["oracle"]["irradiance"]["interpolated"].get<std::uint64_t>());
}

TEST(Aov, ThePathTracerTracesEveryShadowRay) {
  lighting::RenderResult r = renderWith("path", "oracle,depth");
  const lighting::AovLayer& o = layer(r, "oracle");
  EXPECT_GT(checkShares(o, 0), 0u);
  for (std::size_t p = 0; p < 32u * 32u; ++p)
    if (o.at(p, 0) + o.at(p, 1) + o.at(p, 2) > 0) {
      EXPECT_EQ(o.at(p, 0), 1.0f);
    }
}

// Path and pm declare no decision group: their oracle layer is the shadow question's alone.
TEST(Aov, IntegratorsWithoutDecisionsHaveOnlyTheShadowChannels) {
  for (const char* integrator : {"path", "pm"}) {
    lighting::RenderResult r = renderWith(integrator, "oracle", 16);
    EXPECT_EQ(layer(r, "oracle").channels,
              (std::vector<std::string>{"shadow_traced", "shadow_visible", "shadow_occluded"}))
        << integrator;
    EXPECT_EQ(r.rays.decisions, (std::array<std::uint64_t, lighting::kDecisionCounters>{})) << integrator;
    EXPECT_TRUE(
        lighting::makeIntegrator(integrator, nlohmann::json::object())->decisionGroup().decisions.empty());
  }
}

// The render layer knows a decision group by its names alone: the channels are
// <prefix>_<decision>, the shares those of the counters recorded by index.
TEST(Aov, ADecisionGroupNamesItsChannelsAndItsCountersGiveTheShares) {
  const lighting::DecisionGroup group{"question", {"yes", "no"}};
  lighting::AovFilm film(2, 1, lighting::AovSelection::parse("oracle"));
  lighting::RayCounts sample;
  sample.recordDecision(0);
  sample.recordDecision(0);
  sample.recordDecision(0);
  sample.recordDecision(1);
  const lighting::Ray ray{{0, 0, 0}, {0, 0, 1}};
  film.addSample(0, cornell(), ray, sample);
  film.addSample(1, cornell(), ray, lighting::RayCounts{});
  const std::vector<lighting::AovLayer> layers = film.layers(1, group);
  ASSERT_EQ(layers.size(), 1u);
  EXPECT_EQ(layers[0].channels, (std::vector<std::string>{"shadow_traced", "shadow_visible",
                                                          "shadow_occluded", "question_yes", "question_no"}));
  EXPECT_FLOAT_EQ(layers[0].at(0, 3), 0.75f);
  EXPECT_FLOAT_EQ(layers[0].at(0, 4), 0.25f);
  EXPECT_EQ(layers[0].at(1, 3) + layers[0].at(1, 4), 0.0f);
  EXPECT_EQ(lighting::aovPngPaths("d/x.exr", lighting::AovSelection::parse("depth,oracle"), group),
            (std::vector<std::string>{"d/x.depth.png", "d/x.oracle.shadow_traced.png",
                                      "d/x.oracle.shadow_visible.png", "d/x.oracle.shadow_occluded.png",
                                      "d/x.oracle.question_yes.png", "d/x.oracle.question_no.png"}));
}

TEST(Aov, AGroupWithMoreDecisionsThanCountersIsRefused) {
  const lighting::DecisionGroup group{"q", {"a", "b", "c", "d", "e"}};
  try {
    group.channels();
    FAIL();
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "the decision group 'q' has 5 decisions; the render layer counts at most 4");
  }
}

TEST(Aov, GeometryLayersOfEveryIntegrator) {
  for (const char* integrator : {"path", "pm", "ala"}) {
    lighting::RenderResult r = renderWith(integrator, "albedo,normal,depth", 16);
    ASSERT_EQ(r.aovs.size(), 3u) << integrator;
    const lighting::AovLayer& depth = layer(r, "depth");
    const lighting::AovLayer& normal = layer(r, "normal");
    const lighting::AovLayer& albedo = layer(r, "albedo");
    // The centre pixel sees the back wall of the box: a positive depth, a unit-ish normal
    // (averaged over 2 samples of one flat wall: exactly unit), an albedo in [0, 1].
    std::size_t centre = 8 * 16 + 8;
    EXPECT_GT(depth.at(centre, 0), 0.0f) << integrator;
    float n2 = 0;
    for (int c = 0; c < 3; ++c) n2 += normal.at(centre, c) * normal.at(centre, c);
    EXPECT_NEAR(n2, 1.0f, 1e-3f) << integrator;
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(albedo.at(centre, c), 0.0f);
      EXPECT_LE(albedo.at(centre, c), 1.0f);
    }
  }
}

TEST(Aov, TheImageIsTheSameWithAndWithoutLayers) {
  lighting::RenderResult plain = renderWith("ala", "", 24), with = renderWith("ala", "all", 24);
  ASSERT_EQ(plain.image.pixels.size(), with.image.pixels.size());
  EXPECT_EQ(std::memcmp(plain.image.pixels.data(), with.image.pixels.data(), plain.image.bytes()), 0);
  EXPECT_EQ(plain.rays.shadow, with.rays.shadow);
  EXPECT_TRUE(plain.aovs.empty());
  EXPECT_EQ(with.aovs.size(), 4u);
}

TEST(Aov, BadLayerNamesAreRefused) {
  try {
    lighting::AovSelection::parse("albedo,oracles");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--aov: unknown layer 'oracles' (expected albedo, normal, depth, oracle or all)");
  }
}

TEST(Aov, RenderWritesAMultiLayerExrThatOiiotoolReadsAndAPngPerLayer) {
  auto dir = testutil::tempDir("aov");
  std::string exr = (dir / "cb.exr").string();
  testutil::CommandResult r = testutil::runAla(
      "render " + testutil::sourcePath("scenes/cornell-box.json") +
      " --integrator ala --agents 2000 --photons 2000 --spp 1 --width 24 --height 24 --threads 2 "
      "--aov all -q -o " +
      exr);
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* png :
       {"cb.png", "cb.albedo.png", "cb.normal.png", "cb.depth.png", "cb.oracle.shadow_traced.png",
        "cb.oracle.shadow_visible.png", "cb.oracle.shadow_occluded.png",
        "cb.oracle.irradiance_interpolated.png", "cb.oracle.irradiance_recomputed_few_sensors.png",
        "cb.oracle.irradiance_recomputed_far.png"})
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / png)) << png;
  if (std::system("oiiotool --help > /dev/null 2>&1") != 0) GTEST_SKIP() << "no oiiotool on this machine";
  const std::string info = testutil::runCommand("oiiotool --info -v " + exr).output;
  EXPECT_NE(info.find("16 channel"), std::string::npos) << info;
  for (const char* ch :
       {"albedo.R", "normal.X", "depth.Z", "oracle.shadow_traced", "oracle.irradiance_recomputed_far"})
    EXPECT_NE(info.find(ch), std::string::npos) << ch << "\n" << info;
  // The beauty channels come first: the image reads back as before.
  lighting::Image back = lighting::readImage(exr);
  EXPECT_EQ(back.width, 24);
}

}  // namespace
