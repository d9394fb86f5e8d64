// Photon maps: memory figures equal to the maps' real sizes, the skip rules, photon tracing
// independent of the thread count.

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cstring>

#include "lighting/app/registry.h"
#include "lighting/integrators/pm/photon_mapper.h"
#include "lighting/photon/photon_tracer.h"
#include "tests/lighting/test_util.h"

namespace {

lighting::RenderOptions options(int w, int h, int spp) {
  lighting::RenderOptions o;
  o.width = w;
  o.height = h;
  o.spp = spp;
  o.threads = 2;
  o.seed = 3;
  return o;
}

lighting::PmSettings photons(std::int64_t n) {
  lighting::PmSettings s;
  s.photons = n;
  return s;
}

bool skipped(const nlohmann::json& stats, const std::string& stage) {
  for (const auto& s : stats["skipped"])
    if (s["stage"] == stage) return true;
  return false;
}

// The tree's size counted here independently (point_kd_tree.h): a node (20 bytes) per node of a
// median-split tree with leaves of at most 8 points, and the leaf-ordered copy of the positions
// (3 floats and an index per record). No two photons of these maps share a position.
std::size_t treeNodes(std::size_t n) { return n <= 8 ? 1 : 1 + treeNodes(n / 2) + treeNodes(n - n / 2); }
template <typename Record>
std::size_t independentTreeBytes(const std::vector<Record>& records) {
  if (records.empty()) return 0;
  return treeNodes(records.size()) * 20 + records.size() * 16;
}

TEST(PhotonMaps, MemoryFiguresAreCountTimesRecordSizePlusTree) {
  auto scene = lighting::loadScene(testutil::sourcePath("scenes/cornell-box.json"));
  lighting::PhotonMapper pm(photons(40000));
  lighting::RenderResult r = pm.render(*scene, options(32, 32, 1));
  const nlohmann::json& maps = r.stats["photon_maps"];
  auto check = [&](const std::string& name, const auto& map, std::size_t recordSize) {
    SCOPED_TRACE(name);
    ASSERT_GT(map.size(), 0u);
    std::size_t expected = map.size() * recordSize + independentTreeBytes(map.records());
    EXPECT_EQ(maps[name]["photons"].get<std::size_t>(), map.size());
    EXPECT_EQ(maps[name]["bytes"].get<std::size_t>(), expected);
    EXPECT_EQ(r.stats["memory"][name + "_map_bytes"].get<std::size_t>(), expected);
  };
  check("direct", pm.maps().direct(), sizeof(lighting::Photon));
  check("global", pm.maps().global(), sizeof(lighting::Photon));
  check("caustic", pm.maps().caustic(), sizeof(lighting::Photon));
  check("shadow", pm.maps().shadow(), sizeof(lighting::ShadowPhoton));
  check("radiance", pm.maps().radiance(), sizeof(lighting::RadiancePhoton));
  EXPECT_EQ(sizeof(lighting::Photon), 52u);
  EXPECT_EQ(sizeof(lighting::ShadowPhoton), 28u);
  ASSERT_NE(pm.cache(), nullptr);
  EXPECT_EQ(r.stats["memory"]["irradiance_cache_bytes"].get<std::size_t>(),
            pm.cache()->size() * sizeof(lighting::CacheRecord) + independentTreeBytes(pm.cache()->records()));
  // The base adds every *_bytes entry into the total.
  std::size_t total = 0;
  for (const auto& [key, value] : r.stats["memory"].items())
    if (key != "total_bytes") total += value.get<std::size_t>();
  EXPECT_EQ(r.stats["memory"]["total_bytes"].get<std::size_t>(), total);
}

TEST(PhotonMaps, CornellBoxNeedsEveryStage) {
  auto scene = lighting::loadScene(testutil::sourcePath("scenes/cornell-box.json"));
  lighting::RenderResult r = lighting::PhotonMapper(photons(40000)).render(*scene, options(16, 16, 1));
  EXPECT_TRUE(r.stats["skipped"].empty()) << r.stats["skipped"].dump();
  EXPECT_GT(r.stats["photon_maps"]["caustic"]["photons"].get<int>(), 100);  // the glass ball's caustic
  EXPECT_GT(r.stats["photon_maps"]["shadow"]["photons"].get<int>(), 100);   // behind bunny and ball
}

// A closed sphere around a point light: no mirror or glass (no caustic map) and nothing
// between the light and any wall (no shadow photons, so no shadow oracle either).
TEST(PhotonMaps, FurnaceSkipsCausticMapAndShadowPhotons) {
  auto scene = lighting::loadScene(testutil::sourcePath("tests/lighting/data/pm-furnace.json"));
  lighting::RenderResult r = lighting::PhotonMapper(photons(20000)).render(*scene, options(8, 8, 1));
  EXPECT_TRUE(skipped(r.stats, "caustic_map"));
  EXPECT_TRUE(skipped(r.stats, "shadow_photons"));
  EXPECT_FALSE(skipped(r.stats, "indirect"));
  EXPECT_EQ(r.stats["photon_maps"]["caustic"]["photons"], 0);
  EXPECT_EQ(r.stats["photon_maps"]["shadow"]["photons"], 0);
  EXPECT_EQ(r.stats["shadow_rays"]["skipped"], 0);
  EXPECT_GT(r.stats["shadow_rays"]["traced"].get<int>(), 0);
}

// Black walls reflect nothing: no global map, no radiance photons, no gather, no cache.
TEST(PhotonMaps, BlackSceneSkipsIndirect) {
  auto dir = testutil::tempDir("pm-black");
  std::string path = testutil::writeFile(dir / "black.json", R"({
    "camera": { "position": [0, 0, 0], "look_at": [0, 0, 1], "up": [0, 1, 0], "fov": 60 },
    "film": { "width": 8, "height": 8 },
    "materials": [ { "name": "black", "type": "diffuse", "albedo": [0, 0, 0] } ],
    "lights": [ { "name": "l", "type": "point", "position": [0, 0, 0], "intensity": [1, 1, 1] } ],
    "shapes": [ { "name": "s", "type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "black" } ]
  })");
  auto scene = lighting::loadScene(path);
  lighting::PhotonMapper pm(photons(5000));
  lighting::RenderResult r = pm.render(*scene, options(8, 8, 1));
  EXPECT_TRUE(skipped(r.stats, "indirect"));
  EXPECT_EQ(r.stats["photon_maps"]["global"]["photons"], 0);
  EXPECT_EQ(r.stats["photon_maps"]["radiance"]["photons"], 0);
  EXPECT_EQ(pm.cache(), nullptr);
  EXPECT_EQ(r.stats["irradiance_cache"]["records_computed"], 0);
}

TEST(PhotonTracer, MapsDoNotDependOnThreadCount) {
  auto scene = lighting::loadScene(testutil::sourcePath("scenes/cornell-box.json"));
  lighting::PhotonTraceOptions o;
  o.photons = 20000;
  o.seed = 9;
  lighting::TracedPhotons one, two;
  tbb::task_arena(1).execute([&] { one = lighting::tracePhotons(*scene, o); });
  tbb::task_arena(2).execute([&] { two = lighting::tracePhotons(*scene, o); });
  ASSERT_EQ(one.global.size(), two.global.size());
  ASSERT_EQ(one.shadow.size(), two.shadow.size());
  ASSERT_EQ(one.direct.size(), two.direct.size());
  EXPECT_EQ(0,
            std::memcmp(one.global.data(), two.global.data(), one.global.size() * sizeof(lighting::Photon)));
  EXPECT_EQ(0,
            std::memcmp(one.direct.data(), two.direct.data(), one.direct.size() * sizeof(lighting::Photon)));
  // Flux is conserved on emission: the direct photons carry what reached a diffuse wall first.
  double power = 0;
  for (const auto& p : one.direct) power += lighting::average(p.power);
  double emitted = lighting::average(scene->lights[0].flux());
  EXPECT_GT(power, 0.8 * emitted);  // the glass ball and bunny take a little of it
  EXPECT_LT(power, 1.0 * emitted);
}

// Caustic-only tracing (ALA's caustic map) skips the photons whose emission ray misses a bounding
// sphere of every mirror and glass shape: they could not leave a caustic record. The map must be
// the same photon for photon as the caustic map of a full trace (which culls nothing), on a
// sphere of glass and a quad mirror (scenes/caustics.json), a glass sphere beside the Cornell
// box's bunny, and a mirror made of a mesh (a tetrahedron) with the light outside its bounds
// and one with the light inside them.
TEST(PhotonTracer, CausticOnlyTracingCullsWhatCannotBeACausticAndKeepsTheSameMap) {
  const auto dir = testutil::tempDir("caustic_cull");
  testutil::writeFile(dir / "tet.obj",
                      "v 0 0 0\nv 0.6 0 0\nv 0 0.6 0\nv 0 0 0.6\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  auto meshScene = [&](const std::string& name, const std::string& lightCenter) {
    return testutil::writeFile(dir / name, R"({
  "camera": {"position": [1, 1, -3], "look_at": [1, 1, 1], "fov": 60},
  "film": {"width": 8, "height": 8},
  "materials": [{"name": "white", "type": "diffuse", "albedo": [0.7, 0.7, 0.7]},
                {"name": "mirror", "type": "mirror", "reflectance": [0.9, 0.9, 0.9]},
                {"name": "glow", "type": "emission", "radiance": [40, 40, 40]}],
  "lights": [{"name": "bulb", "type": "sphere", "center": )" +
                                               lightCenter + R"(, "radius": 0.05, "material": "glow"}],
  "shapes": [
    {"name": "floor", "type": "quad", "corner": [-2, 0, -2], "edge_u": [0, 0, 6], "edge_v": [6, 0, 0], "material": "white"},
    {"name": "tet", "type": "mesh", "file": "tet.obj", "material": "mirror",
     "transform": {"scale": 1.5, "translate": [0.6, 0.2, 0.8]}}]
})");
  };
  const std::vector<std::string> scenes = {
      testutil::sourcePath("scenes/caustics.json"), testutil::sourcePath("scenes/cornell-box.json"),
      meshScene("tet-outside.json", "[1.0, 2.5, 1.0]"), meshScene("tet-inside.json", "[1.0, 0.55, 1.2]")};
  for (const std::string& path : scenes) {
    SCOPED_TRACE(path);
    auto scene = lighting::loadScene(path);
    lighting::PhotonTraceOptions all;
    all.photons = 30000;
    all.seed = 5;
    lighting::PhotonTraceOptions caustic = all;
    caustic.storeDirect = caustic.storeGlobal = caustic.storeShadow = false;
    const lighting::TracedPhotons a = lighting::tracePhotons(*scene, all);
    const lighting::TracedPhotons c = lighting::tracePhotons(*scene, caustic);
    EXPECT_EQ(a.culled, 0u);
    ASSERT_GT(a.caustic.size(), 20u);
    ASSERT_EQ(a.caustic.size(), c.caustic.size());
    EXPECT_EQ(0,
              std::memcmp(a.caustic.data(), c.caustic.data(), a.caustic.size() * sizeof(lighting::Photon)));
    EXPECT_TRUE(c.direct.empty() && c.global.empty() && c.shadow.empty());
    EXPECT_EQ(c.emitted, a.emitted);
    // A culled photon costs no ray, and a photon goes on only after a mirror or glass hit: at most
    // one ray per photon traced plus one per specular hit (following a diffuse hit breaks this).
    EXPECT_LE(c.rays, c.emitted - c.culled + c.specularHits);
    if (path.find("inside") != std::string::npos) {
      EXPECT_EQ(c.culled, 0u);  // the light is within the mirror's bounds: nothing can be culled
    } else {
      EXPECT_GT(c.culled, c.emitted / 2);  // the specular shapes fill less than half the light's view
    }
  }
}

}  // namespace

// Radiance photons (Christensen 1999) estimate the irradiance at a photon from its k nearest.
// Counting the photon itself and the k-th (whose distance sets the radius) overestimated a
// uniform density by k / (k - 2): +4.2% for the default k = 50, which showed as pm's +2.2% mean
// on the two-rooms scene (docs/results.md). Uniform photons on the middle of a large floor, read
// away from their square's edges: the mean estimate must be the density within 1.5%.
TEST(PhotonMaps, RadiancePhotonsEstimateAUniformDensityWithoutBias) {
  const std::string dir = testutil::tempDir("radiance-photon-bias").string();
  auto scene = lighting::loadScene(testutil::writeFile(dir + "/floor.json", R"({
    "camera": { "position": [0, 5, -1], "look_at": [0, 0, 0], "fov": 60 },
    "film": { "width": 8, "height": 8 },
    "materials": [ { "name": "white", "type": "diffuse", "albedo": [0.5, 0.5, 0.5] } ],
    "lights": [ { "name": "lamp", "type": "point", "position": [0, 4, 0], "intensity": [1, 1, 1] } ],
    "shapes": [ { "name": "floor", "type": "quad", "corner": [-5, 0, -5], "edge_u": [10, 0, 0],
                  "edge_v": [0, 0, 10], "material": "white" } ] })"));
  const float half = 3.0f, power = 1e-3f;
  const int count = 40000;
  lighting::TracedPhotons traced;
  framework::CounterRng rng(7, 1, 2, 3);
  lighting::Sampler sampler(rng);
  for (int i = 0; i < count; ++i) {
    lighting::Vec2 u = sampler.next2D();
    lighting::Photon p;
    p.position = {(2 * u.x - 1) * half, 0.0f, (2 * u.y - 1) * half};
    p.wi = p.normal = {0, 1, 0};
    p.power = lighting::Rgb(power);
    p.light = 0;
    traced.global.push_back(p);
  }
  lighting::PhotonMaps maps;
  maps.build(std::move(traced), lighting::PhotonMapSettings{}, *scene, true);
  const double density = count * power / (4.0 * half * half);
  double sum = 0;
  int used = 0;
  for (const lighting::RadiancePhoton& rp : maps.radiance().records()) {
    if (std::fabs(rp.position.x) > half - 2 * rp.reach || std::fabs(rp.position.z) > half - 2 * rp.reach)
      continue;
    sum += rp.irradiance.x;
    ++used;
  }
  ASSERT_GT(used, 1000);
  std::cout << "[ radiance photons ] mean estimate / density: " << sum / used / density << " over " << used
            << " radiance photons\n";
  EXPECT_NEAR(sum / used / density, 1.0, 0.015);
}
