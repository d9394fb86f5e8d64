// Numerical stress: degenerate geometry, extreme light sizes and radiances, a camera inside
// glass, grazing views. Nothing may come out NaN or infinite, for any integrator.

#include "lighting/app/registry.h"
#include "lighting/film/image.h"
#include "tests/lighting/test_util.h"

namespace {

using nlohmann::json;

json baseScene() {
  return json::parse(R"({
    "camera": { "position": [0, 1, -4], "look_at": [0, 0.5, 0], "fov": 50 },
    "film": { "width": 24, "height": 24 },
    "render": { "photons": 20000, "agents": 2000 },
    "materials": [
      { "name": "white", "type": "diffuse", "albedo": [0.8, 0.8, 0.8] },
      { "name": "black", "type": "diffuse", "albedo": [0, 0, 0] },
      { "name": "glass", "type": "glass", "ior": 1.5 },
      { "name": "mirror", "type": "mirror" },
      { "name": "lamp", "type": "emission", "radiance": [20, 20, 20] }
    ],
    "lights": [ { "name": "sun", "type": "sphere", "center": [0, 3, 0], "radius": 0.3, "material": "lamp" } ],
    "shapes": [
      { "name": "floor", "type": "quad", "corner": [-3, 0, -3], "edge_u": [6, 0, 0], "edge_v": [0, 0, 6], "material": "white" },
      { "name": "ball", "type": "sphere", "center": [0, 0.6, 0], "radius": 0.6, "material": "glass" }
    ]
  })");
}

void expectFinite(const json& scene, const std::string& name, bool lit = true) {
  auto dir = testutil::tempDir("stress-" + name);
  auto s = lighting::loadScene(testutil::writeFile(dir / "scene.json", scene.dump()));
  for (const char* integrator : {"path", "pm", "ala"}) {
    auto r = testutil::render(*s, integrator, 24, 24, 4, 5);
    std::int64_t bad = 0;
    for (const auto& p : r.image.pixels) bad += lighting::isFinite(p) ? 0 : 1;
    EXPECT_EQ(bad, 0) << name << " / " << integrator << ": non-finite pixels";
    EXPECT_EQ(r.rays.nonfiniteSamples, 0u) << name << " / " << integrator << ": non-finite samples";
    if (lit) {
      EXPECT_GT(testutil::meanLuminance(r.image), 0.0) << name << " / " << integrator << ": black image";
    }
  }
}

TEST(Stress, DegenerateTrianglesInAMesh) {
  auto dir = testutil::tempDir("stress-mesh");
  // A zero-area triangle (repeated vertex), a collinear one, a needle, and one good face.
  testutil::writeFile(dir / "bad.obj",
                      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nv 1e-7 1 0\nv 0 1e-12 0\n"
                      "f 1 1 2\nf 1 2 4\nf 1 5 6\nf 1 2 3\n");
  json s = baseScene();
  s["shapes"].push_back({{"name", "junk"},
                         {"type", "mesh"},
                         {"file", (dir / "bad.obj").string()},
                         {"material", "white"},
                         {"smooth_normals", true},
                         {"transform", {{"translate", {-1, 0.2, -1}}}}});
  expectFinite(s, "degenerate");
}

TEST(Stress, TinyDistantLightAndHugeRadiance) {
  json s = baseScene();
  s["lights"][0]["radius"] = 1e-4;
  s["lights"][0]["center"] = {0, 500, 0};
  s["materials"][4]["radiance"] = {1e9, 1e9, 1e9};
  expectFinite(s, "tiny-light");
}

TEST(Stress, CameraInsideGlassAndGrazingViews) {
  json s = baseScene();
  s["camera"] = {{"position", {0.1, 0.6, 0.05}}, {"look_at", {1, 0.6, 0.3}}, {"fov", 90}};
  expectFinite(s, "inside-glass");
  s = baseScene();
  s["camera"] = {{"position", {0, 1e-4, -2.9}}, {"look_at", {0, 1e-4, 3}}, {"fov", 20}};  // along the floor
  expectFinite(s, "grazing");
}

TEST(Stress, BlackSurfacesAndMirrorsFacingEachOther) {
  json s = baseScene();
  s["shapes"][0]["material"] = "black";
  s["shapes"].push_back({{"name", "m1"},
                         {"type", "quad"},
                         {"corner", {-1, 0, 1}},
                         {"edge_u", {2, 0, 0}},
                         {"edge_v", {0, 2, 0}},
                         {"material", "mirror"}});
  s["shapes"].push_back({{"name", "m2"},
                         {"type", "quad"},
                         {"corner", {-1, 0, -1}},
                         {"edge_u", {2, 0, 0}},
                         {"edge_v", {0, 2, 0}},
                         {"material", "mirror"}});
  expectFinite(s, "mirrors", false);
}

TEST(Stress, AbsurdPhotonCountIsRefusedBeforeAllocating) {
  auto dir = testutil::tempDir("stress-photons");
  auto s = lighting::loadScene(testutil::writeFile(dir / "scene.json", baseScene().dump()));
  lighting::RenderOptions o;
  o.width = o.height = 8;
  o.spp = 1;
  try {
    lighting::makeIntegrator("pm", {{"photons", 2000000000}})->render(*s, o);
    FAIL() << "2e9 photons were accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(
        std::string(e.what()).find("the pm setting photons = 2000000000: the photon maps: needs at least"),
        std::string::npos)
        << e.what();
  }
}

TEST(Stress, AbsurdAgentCountIsRefusedBeforeCasting) {
  auto dir = testutil::tempDir("stress-agents");
  auto s = lighting::loadScene(testutil::writeFile(dir / "scene.json", baseScene().dump()));
  lighting::RenderOptions o;
  o.width = o.height = 8;
  o.spp = 1;
  try {
    lighting::makeIntegrator("ala", {{"agents", 2000000000}})->render(*s, o);
    FAIL() << "2e9 agents were accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "the ala setting agents = 2000000000: the agents and their sensors: needs at least"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
