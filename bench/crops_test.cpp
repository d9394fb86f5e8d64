// Judging on crops (crops.h): the crops are stratified and seeded, and the crop estimate of an
// image's relMSE agrees with the whole image's figure within its standard error, on a real
// render of the Cornell box at 128x128 against the stored 8,192-spp reference.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>

#include "bench/crops.h"
#include "bench/reference.h"
#include "bench/reference_test_util.h"
#include "bench/run.h"
#include "lighting/app/registry.h"

namespace {

using bench::JudgeCrop;
using lighting::PixelRect;

TEST(Crops, OneCropPerCellOfAJitteredGridDrawnFromTheSeed) {
  const std::vector<JudgeCrop> crops = bench::stratifiedCrops(512, 256, 8, 32, 1);
  ASSERT_EQ(crops.size(), 8u);
  // 8 cells over 512x256: 4 columns of 128, 2 rows of 128 (the squarest grid); serpentine order.
  std::set<std::pair<int, int>> corners;
  for (std::size_t k = 0; k < crops.size(); ++k) {
    const JudgeCrop& c = crops[k];
    const int row = static_cast<int>(k / 4);
    const int column = row == 0 ? static_cast<int>(k) : 3 - static_cast<int>(k % 4);
    EXPECT_EQ(c.cell, (PixelRect{column * 128, row * 128, column * 128 + 128, row * 128 + 128})) << k;
    EXPECT_EQ(c.size, 32);
    EXPECT_TRUE(c.x >= c.cell.x0 && c.x < c.cell.x1 && c.y >= c.cell.y0 && c.y < c.cell.y1) << k;
    corners.insert({c.x % 128, c.y % 128});
  }
  EXPECT_GT(corners.size(), 4u);  // jittered: not the same place in every cell
  const auto again = bench::stratifiedCrops(512, 256, 8, 32, 1),
             other = bench::stratifiedCrops(512, 256, 8, 32, 2);
  EXPECT_EQ(again[3].x, crops[3].x);
  EXPECT_EQ(again[3].y, crops[3].y);
  bool moved = false;
  for (std::size_t k = 0; k < crops.size(); ++k)
    moved |= other[k].x != crops[k].x || other[k].y != crops[k].y;
  EXPECT_TRUE(moved);
  try {
    bench::stratifiedCrops(64, 64, 16, 32, 1);
    ADD_FAILURE() << "16 crops of 32 pixels fitted a 64x64 film";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "--judge-crops 16 --crop-size 32: no grid of 16 cells over the 64x64 film has cells of at "
              "least 32 pixels each way (fewer or smaller crops)");
  }
}

// A crop past its cell's edges wraps around the cell: its pieces cover size x size distinct
// pixels of the cell, so that every pixel of the film is in its cell's crop equally often.
TEST(Crops, CropsWrapAroundTheirCellSoEveryPixelIsEquallyLikely) {
  JudgeCrop c{{10, 20, 20, 30}, 17, 28, 4};  // a 10x10 cell, the corner 3 from its right, 2 from its bottom
  const std::vector<PixelRect> pieces = c.pieces();
  ASSERT_EQ(pieces.size(), 4u);
  EXPECT_EQ(pieces[0], (PixelRect{17, 28, 20, 30}));
  EXPECT_EQ(pieces[1], (PixelRect{10, 28, 11, 30}));
  EXPECT_EQ(pieces[2], (PixelRect{17, 20, 20, 22}));
  EXPECT_EQ(pieces[3], (PixelRect{10, 20, 11, 22}));
  EXPECT_EQ(c.column(3), 10);
  EXPECT_EQ(c.row(2), 20);
  EXPECT_EQ((JudgeCrop{{0, 0, 10, 10}, 2, 3, 4}.pieces()), (std::vector<PixelRect>{{2, 3, 6, 7}}));
  // Over many seeds, each pixel of a 12x12 film (4 cells of 6, crops of 3) is covered about
  // (3/6)^2 = 1/4 of the time, the cells' borders as often as their middles.
  std::vector<int> covered(144, 0);
  const int seeds = 4000;
  for (int seed = 0; seed < seeds; ++seed)
    for (const JudgeCrop& crop : bench::stratifiedCrops(12, 12, 4, 3, static_cast<std::uint64_t>(seed)))
      for (const PixelRect& p : crop.pieces())
        for (int y = p.y0; y < p.y1; ++y)
          for (int x = p.x0; x < p.x1; ++x) ++covered[static_cast<std::size_t>(y * 12 + x)];
  for (int i = 0; i < 144; ++i)
    EXPECT_NEAR(covered[static_cast<std::size_t>(i)] / double(seeds), 0.25, 0.03) << i;
}

// The reference of crops (rendered crop by crop, wrapped ones in pieces, cached) holds the full
// reference's pixels at the crops: the halves gathered from full renders, byte for byte.
TEST(Crops, AReferenceOfCropsIsTheFullReferencesPixels) {
  const std::filesystem::path cache =
      std::filesystem::temp_directory_path() / ("ala-crops-reference-" + std::to_string(::getpid()));
  std::filesystem::remove_all(cache);
  ::setenv("ALA_REFERENCE_CACHE", cache.c_str(), 1);
  const std::string path = std::string(ALA_SOURCE_DIR) + "/scenes/cornell-box.json";
  const std::vector<JudgeCrop> crops = bench::stratifiedCrops(48, 32, 6, 8, 5);
  bool wraps = false;
  for (const JudgeCrop& c : crops) wraps |= c.pieces().size() > 1;
  ASSERT_TRUE(wraps) << "choose a seed whose crops wrap";
  const bench::Reference r = bench::loadReference(path, 48, 32, 4, 2, crops);
  auto scene = lighting::loadScene(path);
  bench::expectCropsOfTheHalves(r, *scene, "path", 48, 32, crops);
  EXPECT_FALSE(r.cached);
  EXPECT_NE(r.pathA.find("-crops6x8-"), std::string::npos) << r.pathA;
  EXPECT_EQ(r.cropFloors.size(), 6u);
  const nlohmann::json j = bench::referenceJson(r);
  EXPECT_EQ(j["crops"].size(), 6u);
  EXPECT_EQ(j["crop_size"], 8);
  const bench::Reference again = bench::loadReference(path, 48, 32, 4, 2, crops);
  EXPECT_TRUE(again.cached);
  EXPECT_EQ(again.floor, r.floor);
  ::unsetenv("ALA_REFERENCE_CACHE");
  std::filesystem::remove_all(cache);
}

TEST(Crops, CollapsedStrataStandardError) {
  EXPECT_EQ(bench::stratifiedStderr({}), 0.0);
  EXPECT_EQ(bench::stratifiedStderr({0.5}), 0.0);
  EXPECT_EQ(bench::stratifiedStderr({1, 1, 2, 2}), 0.0);  // neighbours alike: no sampling noise
  // Pairs (1, 3) and (2, 6): var = (4 + 16) / 4^2.
  EXPECT_DOUBLE_EQ(bench::stratifiedStderr({1, 3, 2, 6}), std::sqrt(20.0) / 4.0);
  // Odd: the last three form one group, 3/2 * sum of squares about their mean 2 -> 3/2 * 2 = 3.
  EXPECT_DOUBLE_EQ(bench::stratifiedStderr({1, 3, 1, 2, 3}), std::sqrt(4.0 + 3.0) / 5.0);
}

// How the crop estimates of one image's relMSE, over many crop seeds, compare with its full figure.
struct Agreement {
  double full = 0, meanEstimate = 0, spread = 0, rmsStderr = 0;
  int withinOne = 0, withinTwo = 0, seeds = 0;
};

// 16 crops of 16x16 pixels (a quarter of the 128x128 image) for crop seeds 1 .. `seeds`, each
// scored through the bench's own path (scoreAgainst with a reference of crops). The reference is
// stored, so there is no floor: the estimates and the full figure are those of the same two
// images, the choice of the crops the only randomness.
Agreement agreement(const lighting::Image& test, const lighting::Image& reference, int seeds) {
  Agreement a;
  a.seeds = seeds;
  a.full = lighting::compareImages(test, reference).relmse;
  std::vector<double> estimates;
  for (int seed = 1; seed <= seeds; ++seed) {
    bench::Reference r;
    r.spp = 8192;
    r.crops = bench::stratifiedCrops(128, 128, 16, 16, static_cast<std::uint64_t>(seed));
    r.cropFloors.assign(r.crops.size(), 0.0);
    r.image = bench::gatherCrops(reference, r.crops);
    const bench::Score s = bench::scoreAgainst(test, r, "test");
    estimates.push_back(s.relmse);
    a.meanEstimate += s.relmse / seeds;
    a.rmsStderr += s.relmseStderr * s.relmseStderr / seeds;
    a.withinOne += std::abs(s.relmse - a.full) <= s.relmseStderr;
    a.withinTwo += std::abs(s.relmse - a.full) <= 2 * s.relmseStderr;
  }
  for (double e : estimates) a.spread += (e - a.meanEstimate) * (e - a.meanEstimate) / (seeds - 1);
  a.spread = std::sqrt(a.spread);
  a.rmsStderr = std::sqrt(a.rmsStderr);
  std::printf(
      "full %.5f, crop estimates: mean %.5f, spread %.5f, rms standard error %.5f, within 1 / 2 "
      "standard errors: %d / %d of %d\n",
      a.full, a.meanEstimate, a.spread, a.rmsStderr, a.withinOne, a.withinTwo, seeds);
  return a;
}

// The photon mapper on the Cornell box at 128x128 against the stored 8,192-spp path-traced
// reference. At 1 spp (an error spread over the image) the crop estimate agrees with the full
// figure within its standard error for most crop seeds, within two for nearly all. At 4 spp
// (a rung of error-time's ladder) the estimate is still unbiased (its mean over the seeds is the
// full figure, within the spread of the mean) and its standard error matches the estimates'
// spread, but part of the error sits in a few pixels, so a crop set that misses them reads low
// with a small standard error: the agreement per seed is weaker, and it weakens further as
// the error concentrates (docs/benchmarks.md, "Judging on crops").
TEST(Crops, CropEstimateOfTheCornellBoxRelMseAgreesWithTheFullImageWithinItsStandardError) {
  auto scene = lighting::loadScene(std::string(ALA_SOURCE_DIR) + "/scenes/cornell-box.json");
  const lighting::Image reference =
      lighting::readImage(std::string(ALA_SOURCE_DIR) + "/tests/data/cornell-box-128-path-ref.exr");
  bench::RunSettings settings;
  settings.width = settings.height = 128;
  settings.threads = 2;
  settings.seed = 3;
  const int seeds = 64;
  for (int spp : {1, 4}) {
    const lighting::Image test = bench::runIntegrator(*scene, "pm", bench::Budget{spp, 0, 0}, settings).image;
    const Agreement a = agreement(test, reference, seeds);
    ASSERT_GT(a.full, 0.0);
    // Unbiased: the mean of 64 estimates within three of its standard errors of the full figure.
    EXPECT_LE(std::abs(a.meanEstimate - a.full), 3 * a.spread / std::sqrt(seeds)) << spp << " spp";
    // Calibrated: the standard error the crops report is the spread the estimates have.
    EXPECT_GT(a.rmsStderr, 0.7 * a.spread) << spp << " spp";
    EXPECT_LT(a.rmsStderr, 2.0 * a.spread) << spp << " spp";
    EXPECT_GT(a.spread, 0.01 * a.full) << spp << " spp";  // the crops are a sample, not the image
    if (spp == 1) {
      EXPECT_GE(a.withinOne, seeds * 3 / 4);
      EXPECT_GE(a.withinTwo, seeds * 15 / 16);
    } else {
      EXPECT_GE(a.withinOne, seeds / 2);
      EXPECT_GE(a.withinTwo, seeds * 2 / 3);
    }
  }
}

}  // namespace
