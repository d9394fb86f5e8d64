// The path tracer against a converged reference of the paper's Cornell box (shipped in
// tests/data with the command that made it), and its convergence as samples grow.

#include "lighting/app/registry.h"
#include "lighting/film/image.h"
#include "lighting/scene/scene_hash.h"
#include "tests/lighting/test_util.h"

namespace {

struct Reference {
  nlohmann::json meta;
  lighting::Image image;
};

const Reference& cornellReference() {
  static const Reference ref = [] {
    Reference r;
    r.meta = testutil::readJson(testutil::sourcePath("tests/data/cornell-box-128-path-ref.json"));
    r.image = lighting::readImage(testutil::sourcePath("tests/data/" + r.meta["image"].get<std::string>()));
    return r;
  }();
  return ref;
}

TEST(PathReference, ReferenceMatchesTheCurrentScene) {
  const Reference& ref = cornellReference();
  EXPECT_EQ(lighting::sceneFingerprint(testutil::sourcePath(ref.meta["scene"])),
            ref.meta["fingerprint"].get<std::string>())
      << "scenes/cornell-box.json (or its mesh) changed since the reference was rendered; regenerate it "
         "with:\n  "
      << ref.meta["command"].get<std::string>()
      << "\nand update the fingerprint in tests/data/cornell-box-128-path-ref.json"
      << " (ala info prints it)";
  EXPECT_EQ(ref.image.width, 128);
  EXPECT_EQ(ref.image.height, 128);
}

TEST(PathReference, ErrorAgainstReferenceFallsWithSamples) {
  const Reference& ref = cornellReference();
  auto scene = lighting::loadScene(testutil::sourcePath("scenes/cornell-box.json"));
  double previous = 1e30;
  for (int spp : {4, 16, 64}) {
    auto r = testutil::render(*scene, "path", 128, 128, spp, 42);
    auto e = lighting::compareImages(r.image, ref.image);
    std::cout << "path " << spp << " spp: relMSE " << e.relmse << ", RMSE " << e.rmse << "\n";
    EXPECT_EQ(e.nonfinitePixels, 0);
    // Unbiased: quadrupling the samples should roughly quarter the error; demand a halving.
    EXPECT_LT(e.relmse, 0.5 * previous) << spp << " spp";
    previous = e.relmse;
  }
  // Measured 0.12 at 64 spp: the caustic under the glass ball (diffuse, glass, small lamp)
  // is reachable only by BSDF sampling and stays noisy; the bound leaves room for that.
  EXPECT_LT(previous, 0.25) << "64 spp should be close to the reference";
}

TEST(PathReference, MeanBrightnessMatchesReference) {
  // A biased estimator (a missing MIS weight, a wrong pdf) shifts the mean; noise does not.
  const Reference& ref = cornellReference();
  auto scene = lighting::loadScene(testutil::sourcePath("scenes/cornell-box.json"));
  auto r = testutil::render(*scene, "path", 128, 128, 64, 43);
  for (int c = 0; c < 3; ++c) {
    double m = testutil::meanChannel(r.image, c), mr = testutil::meanChannel(ref.image, c);
    EXPECT_NEAR(m, mr, 0.02 * mr) << "channel " << c;
  }
}

}  // namespace
