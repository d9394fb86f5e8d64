// Every class of scene error is reported with the file and the JSON path of the culprit.

#include <filesystem>

#include "framework/core/strict_json.h"
#include "lighting/app/registry.h"
#include "tests/lighting/test_util.h"

namespace {

using nlohmann::json;

// A small valid scene; each test breaks one thing in it.
json validScene() {
  return json::parse(R"({
    "camera": { "position": [0, 1, -3], "look_at": [0, 1, 0], "fov": 45 },
    "film": { "width": 16, "height": 16 },
    "materials": [
      { "name": "white", "type": "diffuse", "albedo": [0.7, 0.7, 0.7] },
      { "name": "glass", "type": "glass", "ior": 1.5 },
      { "name": "lamp", "type": "emission", "radiance": [5, 5, 5] }
    ],
    "lights": [ { "name": "sun", "type": "sphere", "center": [0, 3, 0], "radius": 0.2, "material": "lamp" } ],
    "shapes": [
      { "name": "floor", "type": "quad", "corner": [-2, 0, -2], "edge_u": [4, 0, 0], "edge_v": [0, 0, 4], "material": "white" },
      { "name": "ball", "type": "sphere", "center": [0, 1, 0], "radius": 0.5, "material": "glass" }
    ]
  })");
}

// Loads `scene` from a file and returns the error message ("" if it loaded).
std::string loadError(const json& scene, const std::string& name) {
  auto dir = testutil::tempDir("scene-errors");
  std::string path = testutil::writeFile(dir / (name + ".json"), scene.dump(2));
  try {
    lighting::loadScene(path);
  } catch (const framework::json::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos)
        << "message does not name the file: " << e.what();
    return e.what();
  }
  return "";
}

void expectError(const json& scene, const std::string& name, const std::string& pathAndMessage) {
  std::string message = loadError(scene, name);
  EXPECT_NE(message.find(pathAndMessage), std::string::npos) << "got: '" << message << "'";
}

TEST(SceneErrors, ValidSceneLoads) { EXPECT_EQ(loadError(validScene(), "valid"), ""); }

// Every scene shipped in scenes/ loads, with its meshes.
TEST(SceneErrors, EveryShippedSceneLoads) {
  int scenes = 0;
  for (const auto& e : std::filesystem::directory_iterator(testutil::sourcePath("scenes"))) {
    if (e.path().extension() != ".json") continue;
    ++scenes;
    EXPECT_NO_THROW(lighting::loadScene(e.path().string())) << e.path();
  }
  EXPECT_GE(scenes, 5);
}

TEST(SceneErrors, MissingKeyNamesItsParent) {
  json s = validScene();
  s["camera"].erase("fov");
  expectError(s, "missing", "camera: missing required key 'fov'");
}

TEST(SceneErrors, WrongTypeNamesThePath) {
  json s = validScene();
  s["shapes"][1]["radius"] = "big";
  expectError(s, "type", "shapes[1].radius: expected a number, got a string");
}

TEST(SceneErrors, OutOfRangeValues) {
  json s = validScene();
  s["materials"][1]["ior"] = 0.9;
  expectError(s, "ior", "materials[1].ior: expected a number > 1");
  s = validScene();
  s["film"]["width"] = -4;
  expectError(s, "width", "film.width: expected an integer in [1, 16384], got -4");
  s = validScene();
  s["film"]["height"] = 1000000;
  expectError(s, "height", "film.height: expected an integer in [1, 16384], got 1000000");
  s = validScene();
  s["materials"][0]["albedo"][1] = 1.5;
  expectError(s, "albedo", "materials[0].albedo[1]: expected a colour component in [0, 1]");
  s = validScene();
  s["lights"][0]["radius"] = 0;
  expectError(s, "radius", "lights[0].radius: expected a radius in [1e-06, 1e+06], got 0");
}

TEST(SceneErrors, UnknownKeyIsRejected) {
  json s = validScene();
  s["shapes"][1]["raduis"] = 2;
  expectError(s, "unknown", "shapes[1].raduis: unknown key");
  s = validScene();
  s["lens"] = {};
  expectError(s, "unknown-top", "lens: unknown key");
}

TEST(SceneErrors, DanglingNameIsRejected) {
  json s = validScene();
  s["shapes"][0]["material"] = "marble";
  expectError(s, "dangling", "shapes[0].material: no material named 'marble'");
}

TEST(SceneErrors, DuplicateNameIsRejected) {
  json s = validScene();
  s["shapes"][1]["name"] = "floor";
  expectError(s, "duplicate", "shapes[1].name: duplicate name 'floor'");
}

TEST(SceneErrors, UnknownEnumValueListsTheChoices) {
  json s = validScene();
  s["materials"][0]["type"] = "velvet";
  expectError(s, "enum",
              "materials[0].type: expected one of 'diffuse', 'mirror', 'glass', 'emission', got 'velvet'");
}

TEST(SceneErrors, EmissionOnAShapeAndNonEmissiveLight) {
  json s = validScene();
  s["shapes"][0]["material"] = "lamp";
  expectError(s, "emissive-shape",
              "shapes[0].material: emission material 'lamp' can only be used by a light");
  s = validScene();
  s["lights"][0]["material"] = "white";
  expectError(s, "dull-light", "lights[0].material: a light needs an emission material, 'white' is not one");
}

TEST(SceneErrors, UnreadableMeshIsRejected) {
  json s = validScene();
  s["shapes"].push_back(
      {{"name", "teapot"}, {"type", "mesh"}, {"file", "no/such/teapot.obj"}, {"material", "white"}});
  expectError(s, "mesh", "shapes[2].file: cannot read mesh");
  // A mesh file that exists but has no triangles.
  auto dir = testutil::tempDir("scene-errors-mesh");
  testutil::writeFile(dir / "empty.obj", "# nothing here\nv 0 0 0\n");
  s = validScene();
  s["shapes"].push_back(
      {{"name", "empty"}, {"type", "mesh"}, {"file", (dir / "empty.obj").string()}, {"material", "white"}});
  expectError(s, "empty-mesh",
              "shapes[2].file: mesh '" + (dir / "empty.obj").string() + "' has no triangles");
}

TEST(SceneErrors, DegenerateGeometryIsRejected) {
  json s = validScene();
  s["shapes"][0]["edge_v"] = {8, 0, 0};
  expectError(s, "degenerate", "shapes[0].edge_v: edge_v must not be parallel to edge_u");
  s = validScene();
  s["camera"]["look_at"] = {0, 1, -3};
  expectError(s, "camera", "camera.look_at: look_at must differ from position");
  s = validScene();
  s["shapes"][1]["center"] = {0, 1};
  expectError(s, "short-vector", "shapes[1].center: expected an array of 3 numbers, got 2 elements");
}

TEST(SceneErrors, MalformedJsonNamesLineAndColumn) {
  auto dir = testutil::tempDir("scene-errors-malformed");
  std::string path =
      testutil::writeFile(dir / "broken.json", "{\n  \"camera\": {\n    \"fov\": 45,,\n  }\n}\n");
  try {
    lighting::loadScene(path);
    FAIL() << "malformed JSON was accepted";
  } catch (const framework::json::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": <root>: malformed JSON at line 3"), std::string::npos)
        << e.what();
  }
}

TEST(SceneErrors, MissingFileIsReported) {
  try {
    lighting::loadScene("/nonexistent/scene.json");
    FAIL() << "a missing file was accepted";
  } catch (const framework::json::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/scene.json: <root>: cannot open file for reading");
  }
}

TEST(SceneErrors, SceneWithoutLightIsRejected) {
  json s = validScene();
  s["lights"] = json::array();
  expectError(s, "dark", "the scene has no light");
}

}  // namespace

namespace {

TEST(SceneErrors, IntegratorSettingsAreReadStrictly) {
  json s = validScene();
  s["render"] = {{"integrator", "pm"}, {"pm", {{"gather_extra", 16}, {"cache_error", 0.2}}}};
  EXPECT_EQ(loadError(s, "pm-settings"), "");
  s["render"]["pm"]["gather_extr"] = 16;
  expectError(s, "pm-typo", "render.pm.gather_extr: unknown key");
  s = validScene();
  s["render"] = {{"pm", {{"gather_theta", 1}}}};
  expectError(s, "pm-range", "render.pm.gather_theta: expected an integer in [2, 1024], got 1");
  s["render"] = {{"ala", {{"full_gather_spp", -1}}}};
  expectError(s, "ala-full-gather",
              "render.ala.full_gather_spp: expected an integer in [0, 1048576], got -1");
  s = validScene();
  s["render"] = {{"pm", {{"shadow_lookup", 4}, {"shadow_min_photons", 8}}}};
  expectError(s, "pm-cross",
              "render.pm: pm settings: shadow_min_photons: expected an integer in [1, shadow_lookup]");
  s = validScene();
  s["render"] = {{"path", {{"spp", 4}}}};
  expectError(s, "path-settings",
              "render.path.spp: unknown key (the path tracer has no settings of its own)");
  s = validScene();
  s["render"] = {{"integrator", "radiosity"}};
  expectError(s, "integrator", "render.integrator: expected one of 'path', 'pm'");
}

TEST(SceneErrors, IntegratorSettingsReachTheIntegrator) {
  json s = validScene();
  s["render"] = {{"pm", {{"irradiance_cache", false}, {"caustics", false}}}};
  auto dir = testutil::tempDir("scene-settings");
  auto scene = lighting::loadScene(testutil::writeFile(dir / "pm.json", s.dump()));
  auto r = testutil::render(*scene, "pm", 8, 8, 1);
  bool cacheSkipped = false, causticsSkipped = false;
  for (const auto& entry : r.stats["skipped"]) {
    cacheSkipped |= entry["stage"] == "irradiance_cache" && entry["reason"] == "disabled by the settings";
    causticsSkipped |= entry["stage"] == "caustic_map" && entry["reason"] == "disabled by the settings";
  }
  EXPECT_TRUE(cacheSkipped) << r.stats["skipped"].dump();
  EXPECT_TRUE(causticsSkipped) << r.stats["skipped"].dump();
}

}  // namespace
