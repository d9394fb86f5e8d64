// `ala show` and `ala compare --diff`: points project to the pixel whose ray meets them, hidden
// points are not drawn, and the pictures have the stated size and scale.

#include <cmath>

#include "lighting/app/show.h"
#include "lighting/film/false_colour.h"
#include "lighting/film/image.h"
#include "tests/lighting/test_util.h"

namespace {

const lighting::Scene& cornell() {
  static std::unique_ptr<lighting::Scene> scene =
      lighting::loadScene(testutil::sourcePath("scenes/cornell-box.json"));
  return *scene;
}

TEST(Show, AKnownPointProjectsToThePixelWhoseRayMeetsIt) {
  const lighting::Scene& s = cornell();
  int tested = 0;
  for (auto [x, y] :
       {std::pair{20, 30}, std::pair{5, 60}, std::pair{63, 0}, std::pair{32, 32}, std::pair{50, 12}}) {
    lighting::Ray ray = s.camera.generateRay(x + 0.5f, y + 0.5f, 64, 64);
    lighting::SurfaceHit hit;
    if (!s.intersect(ray, hit)) continue;  // a corner past the box
    ++tested;
    lighting::Projection p = lighting::projectPoint(s, 64, 64, hit.p);
    EXPECT_TRUE(p.visible) << x << "," << y;
    EXPECT_EQ(p.x, x);
    EXPECT_EQ(p.y, y);
    EXPECT_NEAR(p.sx, x + 0.5f, 1e-2f);
    EXPECT_NEAR(p.sy, y + 0.5f, 1e-2f);
    // The same direction, farther than the surface: behind it, hidden.
    lighting::Projection behind =
        lighting::projectPoint(s, 64, 64, hit.p + ray.direction * (0.05f * s.radius()));
    EXPECT_FALSE(behind.visible) << x << "," << y;
    EXPECT_EQ(behind.x, x);
  }
  EXPECT_GE(tested, 4);
  // Behind the camera.
  EXPECT_FALSE(lighting::projectPoint(s, 64, 64, s.camera.position() - s.camera.forward()).inFront);
}

TEST(ShowCli, AgentsOverTheSceneWithAColourBar) {
  auto dir = testutil::tempDir("show");
  std::string png = (dir / "agents.png").string();
  testutil::CommandResult r = testutil::runAla("show " + testutil::sourcePath("scenes/cornell-box.json") +
                                               " --what agents --agents 2000 --width 64 --height 48 --spp 1 "
                                               "--threads 2 -o " +
                                               png);
  ASSERT_EQ(r.status, 0) << r.output;
  nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["color_by"], "crossings");
  EXPECT_GT(j["visible"].get<long>(), 100);
  EXPECT_GT(j["hidden"].get<long>(), 100);  // the clones behind walls and the bunny
  EXPECT_EQ(j["range"][0], 0.0);
  lighting::Image img = lighting::readImage(png);
  EXPECT_EQ(img.width, 64);
  EXPECT_EQ(img.height, 48 + lighting::colourBarRows(48));
  EXPECT_EQ(j["height"], img.height);
}

TEST(ShowCli, NetworkEdgesAndBadOptions) {
  auto dir = testutil::tempDir("show-net");
  std::string png = (dir / "net.png").string();
  testutil::CommandResult r = testutil::runAla("show " + testutil::sourcePath("scenes/cornell-box.json") +
                                               " --what network --agents 800 --width 32 --height 32 --spp 1 "
                                               "--threads 2 -o " +
                                               png);
  ASSERT_EQ(r.status, 0) << r.output;
  nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_GT(j["edges"].get<long>(), 0);
  EXPECT_GT(j["edges_drawn"].get<long>(), 0);
  EXPECT_LE(j["edges_drawn"].get<long>(), j["edges"].get<long>());
  testutil::CommandResult bad = testutil::runAla("show " + testutil::sourcePath("scenes/cornell-box.json") +
                                                 " --what agents --agents 100 --color-by colour -o " + png);
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.output.find("--color-by colour: agents have no such scalar variable"), std::string::npos)
      << bad.output;
}

TEST(Diff, SignedDifferenceHasItsScaleAndColours) {
  lighting::Image a(8, 4), b(8, 4);
  for (auto& p : a.pixels) p = lighting::Rgb(0.5f);
  b.pixels = a.pixels;
  a.at(1, 1) = lighting::Rgb(1.0f);   // +0.5
  a.at(2, 2) = lighting::Rgb(0.25f);  // -0.25
  lighting::DifferenceImage d = lighting::signedDifference(a, b);
  EXPECT_NEAR(d.scale, 0.5, 1e-6);
  EXPECT_NEAR(d.maxAbs, 0.5, 1e-6);
  EXPECT_NEAR(d.values[1 * 8 + 1], 0.5, 1e-6);
  EXPECT_NEAR(d.values[2 * 8 + 2], -0.25, 1e-6);
  EXPECT_EQ(lighting::signedDifference(a, b, 2.0).scale, 2.0);
  EXPECT_THROW(lighting::signedDifference(a, lighting::Image(4, 4)), std::invalid_argument);
  EXPECT_THROW(lighting::signedDifference(a, b, 0.0), std::invalid_argument);
  // Red above, blue below, white where equal.
  EXPECT_EQ(lighting::divergingColour(1.0), (std::array<float, 3>{1, 0, 0}));
  EXPECT_EQ(lighting::divergingColour(-1.0), (std::array<float, 3>{0, 0, 1}));
  EXPECT_EQ(lighting::divergingColour(0.0), (std::array<float, 3>{1, 1, 1}));
}

TEST(DiffCli, CompareWritesTheDifferenceImageWithItsScale) {
  auto dir = testutil::tempDir("diff");
  std::string a = (dir / "a.exr").string(), b = (dir / "b.exr").string(), png = (dir / "d.png").string();
  lighting::Image ia(20, 16), ib(20, 16);
  for (auto& p : ib.pixels) p = lighting::Rgb(0.5f);
  ia.pixels = ib.pixels;
  ia.at(3, 4) = lighting::Rgb(0.7f);
  lighting::writeImage(a, ia);
  lighting::writeImage(b, ib);
  testutil::CommandResult r = testutil::runAla("compare " + a + " " + b + " --diff " + png + " --scale 0.4");
  ASSERT_EQ(r.status, 0) << r.output;
  nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["diff"]["scale"], 0.4);
  EXPECT_NEAR(j["diff"]["max_abs"].get<double>(), 0.2, 1e-6);
  lighting::Image d = lighting::readImage(png);
  EXPECT_EQ(d.width, 20);
  EXPECT_EQ(d.height, 16 + lighting::colourBarRows(16));
  EXPECT_EQ(j["diff"]["height"], d.height);
  // (3, 4) is half-way to red: full red, green and blue at half (colour codes, read back as such).
  lighting::Rgb hot = d.at(3, 4), same = d.at(0, 0);
  EXPECT_GT(hot[0], 0.99f);
  EXPECT_NEAR(hot[1], 0.5f, 0.02f);
  EXPECT_NEAR(hot[2], 0.5f, 0.02f);
  EXPECT_GT(same[1], 0.99f);
  EXPECT_NE(testutil::runAla("compare " + a + " " + b + " --scale 2").status, 0);
}

}  // namespace

namespace {

TEST(LuddCli, MapsHaveTheStatedSizeScaleAndMean) {
  auto dir = testutil::tempDir("ludd");
  double means[2];
  int m = 0;
  for (const char* map : {"global", "agents"}) {
    std::string png = (dir / (std::string(map) + ".png")).string();
    testutil::CommandResult r =
        testutil::runAla("ludd " + testutil::sourcePath("scenes/cornell-box.json") + " --map " + map +
                         " --photons 20000 --agents 3000 --width 24 --height 20 "
                         "--threads 2 -o " +
                         png);
    ASSERT_EQ(r.status, 0) << r.output;
    nlohmann::json j = nlohmann::json::parse(r.output);
    EXPECT_GT(j["points"].get<long>(), 100) << map;
    EXPECT_GT(j["pixels_hit"].get<long>(), 24 * 20 / 2) << map;
    EXPECT_GT(j["mean_ludd"].get<double>(), 0.0) << map;
    EXPECT_LE(j["mean_ludd"].get<double>(), j["max_ludd"].get<double>()) << map;
    EXPECT_EQ(j["scale"][0], 0.0) << map;
    EXPECT_EQ(j["scale"][1], j["p99_ludd"]) << map;  // the default top of the colour bar
    EXPECT_LE(j["p99_ludd"].get<double>(), j["max_ludd"].get<double>()) << map;
    means[m++] = j["mean_ludd"].get<double>();
    lighting::Image img = lighting::readImage(png);
    EXPECT_EQ(img.width, 24);
    EXPECT_EQ(img.height, 20 + lighting::colourBarRows(20));
  }
  EXPECT_NE(means[0], means[1]);
  testutil::CommandResult bad =
      testutil::runAla("ludd " + testutil::sourcePath("scenes/cornell-box.json") +
                       " --map global --criteria colour -o " + (dir / "x.png").string());
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.output.find("--criteria colour: photons have power and direction"), std::string::npos)
      << bad.output;
}

}  // namespace
