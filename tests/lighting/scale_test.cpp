// Scale invariance: the Cornell box scaled by 1e-5 to 1e5 (the ends of the loader's ranges) renders the same
// image within noise, with no non-finite value and no light leaking into a closed box.

#include "lighting/app/registry.h"
#include "lighting/film/image.h"
#include "tests/lighting/test_util.h"

namespace {

using nlohmann::json;

void scaleVec(json& v, double s) {
  for (auto& x : v) x = x.get<double>() * s;
}

// Every length in the scene times s. Radiance is scale invariant; a point light's intensity
// is scaled by s^2 so that the irradiance it gives stays the same.
json scaledScene(json scene, double s) {
  scaleVec(scene["camera"]["position"], s);
  scaleVec(scene["camera"]["look_at"], s);
  for (auto& l : scene["lights"]) {
    for (const char* k : {"center", "corner", "edge_u", "edge_v", "position"})
      if (l.contains(k)) scaleVec(l[k], s);
    if (l.contains("radius")) l["radius"] = l["radius"].get<double>() * s;
    if (l.contains("intensity")) scaleVec(l["intensity"], s * s);
  }
  for (auto& sh : scene["shapes"]) {
    for (const char* k : {"center", "corner", "edge_u", "edge_v"})
      if (sh.contains(k)) scaleVec(sh[k], s);
    if (sh.contains("radius")) sh["radius"] = sh["radius"].get<double>() * s;
    if (sh.contains("transform")) {
      auto& t = sh["transform"];
      t["scale"] = t.value("scale", 1.0) * s;
      if (t.contains("translate")) scaleVec(t["translate"], s);
    }
    if (sh.contains("file"))  // keep the mesh path valid from the temporary directory
      sh["file"] = testutil::sourcePath("scenes/" + sh["file"].get<std::string>());
  }
  return scene;
}

std::unique_ptr<lighting::Scene> loadScaled(double s, const std::string& tag) {
  json base = testutil::readJson(testutil::sourcePath("scenes/cornell-box.json"));
  auto dir = testutil::tempDir("scale-" + tag);
  return lighting::loadScene(testutil::writeFile(dir / "scene.json", scaledScene(base, s).dump(2)));
}

TEST(Scale, CornellBoxScaledByThousandAndThousandthMatchesWithinNoise) {
  const int w = 64, h = 64, spp = 16;
  auto unit = loadScaled(1.0, "1");
  auto ref = testutil::render(*unit, "path", w, h, spp, 11);
  auto otherSeed = testutil::render(*unit, "path", w, h, spp, 12);
  double noise = lighting::compareImages(otherSeed.image, ref.image).relmse;  // independent noise
  double meanRef = testutil::meanLuminance(ref.image);
  // 1e-5 and 1e5 are the ends of the documented ranges (coordinates up to 1e6, the light's radius
  // 3e-6 at 1e-5); beyond them the loader refuses the scene (SceneRanges.*).
  for (double s : {1e-5, 1e-3, 1e3, 1e5}) {
    auto scene = loadScaled(s, std::to_string(s));
    auto r = testutil::render(*scene, "path", w, h, spp, 11);
    auto e = lighting::compareImages(r.image, ref.image);
    std::cout << "scale " << s << ": relMSE " << e.relmse
              << " against the unit scene, independent-seed noise " << noise << "\n";
    EXPECT_EQ(e.nonfinitePixels, 0) << "scale " << s;
    EXPECT_EQ(r.rays.nonfiniteSamples, 0u) << "scale " << s;
    // Same seed, same paths up to rounding: the difference must stay far below the noise of
    // an independent render (measured: ~1e-9 and ~4e-7 against 0.8 at 1e-3 and 1e3; ~1.5e-8 and
    // ~4e-7 at 1e-5 and 1e5), the mean within 1%.
    EXPECT_LT(e.relmse, 0.05 * noise)
        << "scale " << s << ": relMSE " << e.relmse << " against noise " << noise;
    EXPECT_NEAR(testutil::meanLuminance(r.image), meanRef, 0.01 * meanRef) << "scale " << s;
  }
}

// A closed box with the light outside it: any radiance inside is a leak.
json closedBox(double s) {
  json scene = {
      {"camera",
       {{"position", {0.5 * s, 0.5 * s, 0.1 * s}}, {"look_at", {0.5 * s, 0.5 * s, 1.0 * s}}, {"fov", 100}}},
      {"film", {{"width", 32}, {"height", 32}}},
      {"render", {{"spp", 8}}},
      {"materials", json::array({{{"name", "white"}, {"type", "diffuse"}, {"albedo", {0.9, 0.9, 0.9}}},
                                 {{"name", "lamp"}, {"type", "emission"}, {"radiance", {1e4, 1e4, 1e4}}}})},
      {"lights", json::array({{{"name", "sun"},
                               {"type", "sphere"},
                               {"center", {0.5 * s, 1.2 * s, 0.5 * s}},
                               {"radius", 0.15 * s},
                               {"material", "lamp"}}})},
      {"shapes", json::array()}};
  // Six faces of the unit cube (times s); the ceiling at y = s is right under the lamp.
  auto quad = [&](const std::string& name, json c, json u, json v) {
    scaleVec(c, s);
    scaleVec(u, s);
    scaleVec(v, s);
    scene["shapes"].push_back({{"name", name},
                               {"type", "quad"},
                               {"corner", c},
                               {"edge_u", u},
                               {"edge_v", v},
                               {"material", "white"}});
  };
  quad("floor", {0, 0, 0}, {1, 0, 0}, {0, 0, 1});
  quad("ceiling", {0, 1, 0}, {1, 0, 0}, {0, 0, 1});
  quad("back", {0, 0, 1}, {1, 0, 0}, {0, 1, 0});
  quad("front", {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  quad("left", {0, 0, 0}, {0, 0, 1}, {0, 1, 0});
  quad("right", {1, 0, 0}, {0, 0, 1}, {0, 1, 0});
  return scene;
}

TEST(Scale, NoLightLeaksIntoAClosedBoxAtAnyScale) {
  for (double s : {1e-3, 1.0, 1e3}) {
    auto dir = testutil::tempDir("leak");
    auto scene = lighting::loadScene(testutil::writeFile(dir / "box.json", closedBox(s).dump()));
    auto r = testutil::render(*scene, "path", 32, 32, 8, 1);
    double maxValue = 0;
    for (const auto& p : r.image.pixels) maxValue = std::max<double>(maxValue, lighting::maxComponent(p));
    EXPECT_EQ(maxValue, 0.0) << "light leaked into the closed box at scale " << s;
    EXPECT_GT(r.rays.shadow, 0u);  // the test really asked for the light
  }
}

}  // namespace
