// Crop windows (lighting/render/crop.h): a crop renders the pixels of the full film with their
// own random streams, so the path tracer's crop is the same bytes as those pixels of the full
// render, with any thread count and a crop that does not line up with the 16x16 tiles; pm and
// ala prepare for the full film, and bdpt and vcm trace their light sub-paths over it, so their
// crops are those pixels too. Bad crops are refused
// with a message that names --crop (or render.crop) and the value.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <string>

#include "lighting/film/image.h"
#include "lighting/integrators/vcm/vcm_integrator.h"
#include "lighting/render/crop.h"
#include "lighting/render/tile_driver.h"
#include "tests/lighting/test_util.h"

namespace {

std::unique_ptr<lighting::Scene> cornell() {
  return lighting::loadScene(testutil::sourcePath("scenes/cornell-box.json"));
}

// The pixels `crop` of `full`, as an image of the crop's size.
lighting::Image cut(const lighting::Image& full, const lighting::PixelRect& crop) {
  lighting::Image out(crop.width(), crop.height());
  for (int y = crop.y0; y < crop.y1; ++y)
    for (int x = crop.x0; x < crop.x1; ++x)
      out.pixels[static_cast<std::size_t>(y - crop.y0) * crop.width() + (x - crop.x0)] =
          full.pixels[static_cast<std::size_t>(y) * full.width + x];
  return out;
}

bool sameBits(const lighting::Image& a, const lighting::Image& b) {
  return a.width == b.width && a.height == b.height &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(lighting::Rgb)) == 0;
}

lighting::RenderResult renderCrop(const lighting::Scene& scene, const std::string& integrator,
                                  std::optional<lighting::PixelRect> crop, int threads,
                                  const nlohmann::json& counts = nlohmann::json::object(),
                                  lighting::AovSelection aovs = {},
                                  const nlohmann::json& extra = nlohmann::json::object()) {
  lighting::RenderOptions o = testutil::renderOptions(56, 40, 3, 7, threads, scene.defaults.maxDepth);
  o.crop = crop;
  o.aovs = aovs;
  return lighting::makeIntegrator(integrator, scene, counts, extra)->render(scene, o);
}

// Not on the tile grid at either end, and wider than one tile.
constexpr lighting::PixelRect kCrop{5, 3, 37, 22};

TEST(Crop, PathTracerCropIsTheFullRendersPixelsOnOneAndTwoThreads) {
  auto scene = cornell();
  const lighting::RenderResult full = renderCrop(*scene, "path", std::nullopt, 2);
  const lighting::Image expected = cut(full.image, kCrop);
  for (int threads : {1, 2}) {
    const lighting::RenderResult crop = renderCrop(*scene, "path", kCrop, threads);
    EXPECT_EQ(crop.image.width, kCrop.width());
    EXPECT_EQ(crop.image.height, kCrop.height());
    EXPECT_TRUE(sameBits(crop.image, expected)) << threads << " threads";
    EXPECT_EQ(crop.rays.camera, static_cast<std::uint64_t>(kCrop.width() * kCrop.height() * 3));
    EXPECT_EQ(crop.stats["crop"], nlohmann::json({5, 3, 37, 22}));
    EXPECT_EQ(crop.stats["width"], 56);
  }
  EXPECT_FALSE(full.stats.contains("crop"));
  // The check can fail: the crop moved by one pixel is other pixels.
  const lighting::RenderResult shifted = renderCrop(*scene, "path", lighting::PixelRect{6, 3, 38, 22}, 2);
  EXPECT_FALSE(sameBits(shifted.image, expected));
}

TEST(Crop, AovLayersOfACropAreThoseOfTheFullRender) {
  auto scene = cornell();
  const lighting::AovSelection all = lighting::AovSelection::parse("all");
  const auto full = renderCrop(*scene, "path", std::nullopt, 2, nlohmann::json::object(), all);
  const auto crop = renderCrop(*scene, "path", kCrop, 1, nlohmann::json::object(), all);
  ASSERT_EQ(full.aovs.size(), crop.aovs.size());
  ASSERT_FALSE(crop.aovs.empty());
  for (std::size_t l = 0; l < crop.aovs.size(); ++l) {
    const std::size_t channels = crop.aovs[l].channels.size();
    ASSERT_EQ(crop.aovs[l].values.size(),
              static_cast<std::size_t>(kCrop.width() * kCrop.height()) * channels);
    for (int y = kCrop.y0; y < kCrop.y1; ++y)
      for (int x = kCrop.x0; x < kCrop.x1; ++x)
        for (std::size_t c = 0; c < channels; ++c)
          ASSERT_EQ(
              crop.aovs[l].at(static_cast<std::size_t>(y - kCrop.y0) * kCrop.width() + (x - kCrop.x0), c),
              full.aovs[l].at(static_cast<std::size_t>(y) * 56 + x, c))
              << crop.aovs[l].name << " at " << x << "," << y;
  }
}

// pm and ala prepare for the whole film (photons, agents, the irradiance cache placed over the
// full image), and their pixel loop reads what was prepared: the crop is the full render's pixels.
TEST(Crop, PhotonMapperAndAlaCropsAreTheFullRendersPixels) {
  auto scene = cornell();
  for (const std::string name : {"pm", "ala"}) {
    nlohmann::json counts = {{"photons", 20000}};
    if (name == "ala") counts["agents"] = 2500;
    const auto full = renderCrop(*scene, name, std::nullopt, 2, counts);
    const auto crop = renderCrop(*scene, name, kCrop, 1, counts);
    EXPECT_TRUE(sameBits(crop.image, cut(full.image, kCrop))) << name;
  }
}

// bdpt and vcm trace one light sub-path per pixel of the full film, whose light-tracing splats
// land anywhere on it; a crop keeps the camera side's pixels and the splats that fall on them.
TEST(Crop, BidirectionalCropsAreTheFullRendersPixels) {
  auto scene = cornell();
  for (const std::string name : {"bdpt", "vcm"}) {
    const auto full = renderCrop(*scene, name, std::nullopt, 2);
    const auto crop = renderCrop(*scene, name, kCrop, 1);
    EXPECT_TRUE(sameBits(crop.image, cut(full.image, kCrop))) << name;
  }
}

// Several windows rendered at once by bdpt and vcm (BidirIntegrator::renderWindows: one light
// side for all of them) are each the full render's pixels, byte for byte, on one and two
// threads, with the default light sub-paths and with fewer than the film's pixels.
TEST(Crop, BidirectionalWindowsRenderedAtOnceAreTheFullRendersPixels) {
  auto scene = cornell();
  const std::vector<lighting::PixelRect> windows = {kCrop, {40, 30, 56, 40}, {0, 0, 8, 8}};
  for (const std::string name : {"bdpt", "vcm"})
    for (int lightPaths : {0, 300}) {
      const nlohmann::json settings = {{"light_paths", lightPaths}};
      const auto full = renderCrop(*scene, name, std::nullopt, 2, {}, {}, settings);
      lighting::RenderOptions o = testutil::renderOptions(56, 40, 3, 7, 1, scene->defaults.maxDepth);
      auto integrator = lighting::makeIntegrator(name, *scene, {}, settings);
      auto* bidir = dynamic_cast<lighting::BidirIntegrator*>(integrator.get());
      ASSERT_NE(bidir, nullptr);
      const auto parts = bidir->renderWindows(*scene, o, windows);
      ASSERT_EQ(parts.size(), windows.size());
      for (std::size_t k = 0; k < windows.size(); ++k)
        EXPECT_TRUE(sameBits(parts[k].image, cut(full.image, windows[k])))
            << name << ", light_paths " << lightPaths << ", window " << windows[k].text();
      EXPECT_EQ(parts.front().stats["light_paths_per_iteration"], lightPaths > 0 ? lightPaths : 56 * 40);
      EXPECT_EQ(parts.front().stats["windows"].size(), windows.size());
    }
}

TEST(Crop, TheTilesCoverTheCropOnlyAndAStopSkipsThem) {
  lighting::RenderOptions o = testutil::renderOptions(56, 40, 1, 7, 1, 8);
  o.crop = kCrop;  // 32 x 19 pixels: 2 x 2 tiles
  std::atomic<bool> stop{true};
  o.stop = &stop;
  lighting::TileDriver driver(o);
  EXPECT_EQ(driver.tileCount(), 4);
  auto scene = cornell();
  struct Black : lighting::SampleEstimator {
    lighting::Rgb Li(const lighting::Scene&, const lighting::Ray&, lighting::Sampler&,
                     lighting::RayCounts&) const override {
      return lighting::Rgb(1.0f);
    }
  } black;
  driver.addSamples(*scene, black, 0, 1);
  EXPECT_EQ(driver.tilesSkipped(), 4);
  const lighting::Image image = driver.image(1);
  EXPECT_EQ(image.width, 32);
  EXPECT_EQ(image.height, 19);
}

std::string errorOf(const std::string& text, int width = 56, int height = 40) {
  try {
    lighting::requireCropInFilm(lighting::parseCrop(text, "--crop"), width, height, "--crop");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(Crop, BadCropsAreRefusedNamingTheFlagAndTheValue) {
  EXPECT_EQ(errorOf("0,0,56,40"), "(accepted)");
  EXPECT_EQ(errorOf("5,3,37,22"), "(accepted)");
  const std::string malformed =
      "expected x0,y0,x1,y1, four integers in [0, 16384] (pixels x0 <= x < x1, y0 <= y < y1)";
  for (const char* text : {"1,2,3", "1,2,3,4,5", "a,b,c,d", "-1,0,4,4", "1, 2,3,4", "1,,3,4", "", "1,2,3,4,",
                           "+1,2,3,4", "0,0,99999,4"})
    EXPECT_EQ(errorOf(text), std::string("--crop '") + text + "': " + malformed) << text;
  EXPECT_EQ(errorOf("5,3,5,22"), "--crop '5,3,5,22': empty or reversed (expected x0 < x1 and y0 < y1)");
  EXPECT_EQ(errorOf("9,3,5,22"), "--crop '9,3,5,22': empty or reversed (expected x0 < x1 and y0 < y1)");
  EXPECT_EQ(
      errorOf("0,0,57,40"),
      "--crop '0,0,57,40': outside the 56x40 film (expected 0 <= x0 < x1 <= 56 and 0 <= y0 < y1 <= 40)");
}

TEST(Crop, RenderWritesTheCropAndRecordsItInTheStats) {
  auto dir = testutil::tempDir("cli");
  const std::string exr = (dir / "c.exr").string(), stats = (dir / "c.json").string();
  auto r =
      testutil::runAla("render " + testutil::sourcePath("scenes/cornell-box.json") +
                       " --width 56 --height 40 --spp 2 --crop 5,3,37,22 -q -o " + exr + " --stats " + stats);
  ASSERT_EQ(r.status, 0) << r.output;
  const lighting::Image image = lighting::readImage(exr);
  EXPECT_EQ(image.width, 32);
  EXPECT_EQ(image.height, 19);
  const nlohmann::json s = testutil::readJson(stats);
  EXPECT_EQ(s["crop"], nlohmann::json({5, 3, 37, 22}));
  EXPECT_EQ(s["rays"]["camera"], 32 * 19 * 2);
  // Refused before the scene loads (malformed) or once the film is known (outside it).
  r = testutil::runAla("render " + testutil::sourcePath("scenes/cornell-box.json") +
                       " --width 56 --height 40 --crop 5,3,60,22 -q -o " + (dir / "d.exr").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("--crop '5,3,60,22': outside the 56x40 film"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "d.exr"));
}

// A scene's render.crop: checked against its film when it loads, against --width/--height when
// they change it, and overridden by --crop.
TEST(Crop, TheScenesRenderCropIsReadCheckedAndOverridden) {
  auto dir = testutil::tempDir("scene");
  nlohmann::json scene = testutil::readJson(testutil::sourcePath("scenes/cornell-box.json"));
  for (auto& shape : scene["shapes"])  // the meshes stay where the scene is
    if (shape.contains("file"))
      shape["file"] = testutil::sourcePath("scenes/" + shape["file"].get<std::string>());
  scene["film"] = {{"width", 40}, {"height", 32}};
  scene["render"]["crop"] = {8, 4, 24, 20};
  const std::string file = testutil::writeFile(dir / "crop.json", scene.dump());
  auto loaded = lighting::loadScene(file);
  ASSERT_TRUE(loaded->defaults.crop);
  auto r =
      testutil::runAla("render " + file + " --integrator path --spp 1 -q -o " + (dir / "a.exr").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(lighting::readImage((dir / "a.exr").string()).width, 16);
  r = testutil::runAla("render " + file + " --integrator path --spp 1 --crop 0,0,4,4 -q -o " +
                       (dir / "b.exr").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(lighting::readImage((dir / "b.exr").string()).width, 4);
  r = testutil::runAla("render " + file + " --integrator path --spp 1 --width 20 -q -o " +
                       (dir / "c.exr").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find(file + ": render.crop '8,4,24,20': outside the 20x32 film"), std::string::npos)
      << r.output;

  for (const auto& [value, message] : std::vector<std::pair<nlohmann::json, std::string>>{
           {nlohmann::json({8, 4, 24}), "render.crop: expected [x0, y0, x1, y1], four integers"},
           {nlohmann::json({8, 4, 8, 20}), "render.crop: [8, 4, 8, 20] is empty or reversed"},
           {nlohmann::json({8, 4, 41, 20}), "render.crop[2]"}}) {
    scene["render"]["crop"] = value;
    const std::string bad = testutil::writeFile(dir / "bad.json", scene.dump());
    try {
      lighting::loadScene(bad);
      ADD_FAILURE() << value.dump() << " was accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

}  // namespace
