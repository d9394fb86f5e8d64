// The integrator contract: every integrator is created from its settings (counts included),
// its settings type reads and writes JSON, and the stats record the settings actually used.

#include <gtest/gtest.h>

#include "framework/core/strict_json.h"
#include "lighting/ala/ala_settings.h"
#include "lighting/app/registry.h"
#include "lighting/integrators/pm/pm_settings.h"
#include "tests/lighting/test_util.h"

namespace {

template <typename Settings>
Settings readBack(const nlohmann::json& j) {
  auto doc = framework::json::Document::fromValue(j, "settings", "test");
  Settings s = Settings::fromJson(doc.root());
  doc.requireAllRead();
  return s;
}

}  // namespace

TEST(Settings, PmSettingsRoundTripThroughJson) {
  lighting::PmSettings s;
  s.photons = 12345;
  s.cacheError = 0.25f;
  s.gradients = false;
  s.gatherExtra = 7;
  nlohmann::json j = s.toJson();
  EXPECT_EQ(j["photons"], 12345);
  EXPECT_EQ(j["cache_error"], 0.25);
  EXPECT_EQ(j["radiance_normal_cos"], 0.85);  // written as the float's shortest text
  EXPECT_EQ(readBack<lighting::PmSettings>(j).toJson(), j);
}

TEST(Settings, AlaSettingsRoundTripThroughJson) {
  lighting::AlaSettings s;
  s.agents = 777;
  s.photons = 888;
  s.modelFile = "model.json";
  s.oracle.refinePasses = 1;
  s.shadowOracle = false;
  nlohmann::json j = s.toJson();
  EXPECT_EQ(j["agents"], 777);
  EXPECT_EQ(j["irradiance_normal_cos"], 0.9);
  EXPECT_EQ(readBack<lighting::AlaSettings>(j).toJson(), j);
}

TEST(Settings, UnknownKeysAndBadCountsAreRefusedAtTheirPath) {
  try {
    lighting::makeIntegrator("ala", {{"agentz", 5}});
    FAIL() << "an unknown key was accepted";
  } catch (const framework::json::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "settings: ala.agentz: unknown key (nothing reads it; check the spelling)");
  }
  try {
    lighting::makeIntegrator("pm", {{"photons", 0}});
    FAIL() << "0 photons were accepted";
  } catch (const framework::json::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "settings: pm.photons: expected an integer in [1, 2000000000], got 0");
  }
}

TEST(Settings, TheStatsRecordTheSettingsUsedWithSceneCountsAndOverrides) {
  auto dir = testutil::tempDir("settings");
  auto scene = lighting::loadScene(testutil::writeFile(dir / "scene.json", R"({
    "camera": {"position": [0, 3, -4], "look_at": [0, 0, 0], "fov": 60},
    "film": {"width": 8, "height": 8},
    "render": {"photons": 3000, "agents": 400, "pm": {"gather_extra": 8}},
    "materials": [{"name": "white", "type": "diffuse", "albedo": [0.5, 0.5, 0.5]}],
    "lights": [{"name": "bulb", "type": "point", "position": [0, 2, 0], "intensity": [4, 4, 4]}],
    "shapes": [{"name": "floor", "type": "quad", "corner": [-4, 0, -4], "edge_u": [8, 0, 0], "edge_v": [0, 0, 8], "material": "white"}]})"));
  lighting::RenderOptions o;
  o.width = o.height = 8;
  o.spp = 1;
  auto pm = lighting::makeIntegrator("pm", *scene)->render(*scene, o);
  EXPECT_EQ(pm.stats["settings"]["photons"], 3000);  // the scene-wide count
  EXPECT_EQ(pm.stats["settings"]["gather_extra"], 8);
  auto ala = lighting::makeIntegrator("ala", *scene, {{"agents", 300}})->render(*scene, o);
  EXPECT_EQ(ala.stats["settings"]["agents"], 300);  // the override wins
  EXPECT_EQ(ala.stats["settings"]["photons"], 3000);
  EXPECT_EQ(ala.stats["ala"]["agents_cast"], 300);
  EXPECT_EQ(lighting::makeIntegrator("path", *scene)->render(*scene, o).stats["settings"],
            nlohmann::json::object());
  EXPECT_THROW(lighting::makeIntegrator("path", *scene, {{"photons", 10}}), std::invalid_argument);
}
