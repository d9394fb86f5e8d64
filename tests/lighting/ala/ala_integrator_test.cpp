// `--integrator ala`: error against the path-traced reference, determinism across threads,
// the stages it skips and its statistics.

#include <gtest/gtest.h>

#include <cstring>
#include <set>

#include "lighting/ala/ala_integrator.h"
#include "lighting/app/registry.h"
#include "lighting/film/image.h"
#include "tests/lighting/test_util.h"

namespace {

const lighting::Scene& cornell() {
  static std::unique_ptr<lighting::Scene> scene =
      lighting::loadScene(testutil::sourcePath("scenes/cornell-box.json"));
  return *scene;
}

lighting::RenderOptions options(int size, int spp, int threads) {
  lighting::RenderOptions o;
  o.width = o.height = size;
  o.spp = spp;
  o.threads = threads;
  o.seed = 1;
  o.maxDepth = 32;
  return o;
}

lighting::AlaSettings agents(std::int64_t n, lighting::AlaSettings s = {}) {
  s.agents = n;
  s.photons = 50000;  // the caustic map's photons (the glass ball)
  return s;
}

// The same image to the byte (same size, same bits in every channel of every pixel).
void expectSameBytes(const lighting::Image& a, const lighting::Image& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  EXPECT_EQ(std::memcmp(a.pixels.data(), b.pixels.data(), a.bytes()), 0);
}

// Measured 0.0251 at 128x128, 4 spp, 50,000 agents (docs/ala.md).
TEST(AlaIntegrator, CornellRelMseAgainstThePathTracedReference) {
  lighting::AlaIntegrator ala(agents(50000));
  lighting::RenderResult r = ala.render(cornell(), options(128, 4, 2));
  lighting::Image ref = lighting::readImage(testutil::sourcePath("tests/data/cornell-box-128-path-ref.exr"));
  double relmse = lighting::compareImages(r.image, ref).relmse;
  std::cout << "ala relMSE " << relmse << ", shadow answered "
            << r.stats["oracle"]["shadow"]["answered_share"] << ", irradiance "
            << r.stats["oracle"]["irradiance"] << "\n";
  EXPECT_LT(relmse, 0.03);
  EXPECT_EQ(r.stats["nonfinite_samples"], 0);
  EXPECT_GT(r.stats["shadow_rays"]["skipped_share"].get<double>(), 0.5);
}

// Where the shadow oracle answers it must agree with the shadow ray: the image with the oracle
// differs from the image tracing every shadow ray by far less than the noise (measured: 0, with
// 51.6% of the shadow rays skipped; the pixel samples are the same, only skipped rays can differ).
TEST(AlaIntegrator, ShadowOracleDoesNotChangeTheImage) {
  lighting::AlaSettings off = agents(20000);
  off.shadowOracle = false;
  lighting::AlaIntegrator with(agents(20000)), without(off);
  lighting::RenderResult a = with.render(cornell(), options(64, 2, 2));
  lighting::RenderResult b = without.render(cornell(), options(64, 2, 2));
  double diff = lighting::compareImages(a.image, b.image).relmse;
  std::cout << "relMSE oracle vs traced " << diff << ", skipped " << a.stats["shadow_rays"]["skipped_share"]
            << "\n";
  EXPECT_LT(diff, 1e-5);
  EXPECT_GT(a.stats["shadow_rays"]["skipped_share"].get<double>(), 0.4);
  EXPECT_EQ(b.stats["shadow_rays"]["skipped"], 0);
}

// The light samples at gather rays' landing points trace their shadow rays by default; asking
// the shadow oracle there instead (source_shadow_oracle) must give the same image, since where it
// answers it is right, and the default must trace the rays the oracle would have answered
// (counted in rays.indirect with the gathers' other rays).
TEST(AlaIntegrator, LandingPointsTraceTheirShadowRaysUnlessAskedToTheOracle) {
  lighting::AlaSettings asked = agents(8000);
  asked.sourceShadowOracle = true;
  lighting::AlaIntegrator traced(agents(8000)), oracle(asked);
  lighting::RenderResult a = traced.render(cornell(), options(48, 2, 2));
  lighting::RenderResult b = oracle.render(cornell(), options(48, 2, 2));
  expectSameBytes(a.image, b.image);
  EXPECT_EQ(a.stats["settings"]["source_shadow_oracle"], false);
  EXPECT_EQ(b.stats["settings"]["source_shadow_oracle"], true);
  EXPECT_GT(a.stats["rays"]["indirect"].get<std::uint64_t>(),
            b.stats["rays"]["indirect"].get<std::uint64_t>());
  // The camera hits' questions are asked either way, and counted alike.
  EXPECT_EQ(a.stats["oracle"]["shadow"], b.stats["oracle"]["shadow"]);
}

TEST(AlaIntegrator, OneAndTwoThreadsGiveByteIdenticalImages) {
  lighting::AlaIntegrator a(agents(8000)), b(agents(8000));
  lighting::RenderResult one = a.render(cornell(), options(64, 2, 1));
  lighting::RenderResult two = b.render(cornell(), options(64, 2, 2));
  expectSameBytes(one.image, two.image);
  EXPECT_EQ(one.stats["ala"], two.stats["ala"]);
}

TEST(AlaIntegrator, ReportsItsStructuresAndSkipsThePhotonMaps) {
  lighting::AlaIntegrator ala(agents(5000));
  lighting::RenderResult r = ala.render(cornell(), options(32, 1, 2));
  const auto& s = r.stats;
  for (const char* key : {"ala_agents_bytes", "ala_sensors_bytes", "ala_network_bytes", "caustic_map_bytes"})
    EXPECT_GT(s["memory"][key].get<std::uint64_t>(), 0u) << key;
  for (const char* key : {"cast_s", "network_s", "deploy_s"}) EXPECT_TRUE(s["time"].contains(key)) << key;
  EXPECT_EQ(s["ala"]["agents_cast"], 5000);
  EXPECT_GT(s["ala"]["network_edges"].get<std::uint64_t>(), s["ala"]["agents"].get<std::uint64_t>());
  std::set<std::string> skipped;
  for (const auto& e : s["skipped"]) skipped.insert(e["stage"].get<std::string>());
  for (const char* stage : {"direct_map", "global_map", "shadow_photons"})
    EXPECT_TRUE(skipped.count(stage)) << stage;
  // The default "cache" mode fills an irradiance cache whose gathers read the sensors.
  EXPECT_FALSE(skipped.count("irradiance_cache"));
  EXPECT_EQ(s["oracle"]["irradiance"]["mode"], "cache");
  EXPECT_GT(s["irradiance_cache"]["records_computed"].get<std::uint64_t>(), 0u);
  EXPECT_TRUE(s["time"].contains("cache_s"));
  // At 1 spp, below full_gather_spp = 8, the records gather 6 x 18 strata and the 84 guided rays.
  EXPECT_EQ(s["irradiance_cache"]["record_gather"],
            nlohmann::json({{"theta", 6}, {"phi", 18}, {"extra", 84}, {"rays", 192}}));
  EXPECT_FALSE(skipped.count("caustic_map"));  // the glass ball
  // The memory figure of the agents is what the columns hold.
  std::uint64_t agents = s["ala"]["agents"];
  EXPECT_GE(s["memory"]["ala_agents_bytes"].get<std::uint64_t>(), agents * 60);
}

// A cache record's gather follows the samples per pixel: the whole gather_theta x gather_phi
// strata from full_gather_spp up, 3/4 of each below (the extra rays kept); 0 keeps them always.
TEST(AlaIntegrator, TheRecordsGatherFollowsTheSamplesPerPixel) {
  const lighting::GatherCacheSettings g = lighting::AlaSettings{}.gather;
  EXPECT_EQ(g.fullGatherSpp, 8);
  for (int spp : {1, 4, 7}) {
    const lighting::GatherCacheSettings r = g.recordGather(spp);
    EXPECT_EQ(r.gatherTheta, 6) << spp;
    EXPECT_EQ(r.gatherPhi, 18) << spp;
    EXPECT_EQ(r.gatherExtra, 84) << spp;
  }
  for (int spp : {8, 64}) {
    EXPECT_EQ(g.recordGather(spp).gatherTheta, 8) << spp;
    EXPECT_EQ(g.recordGather(spp).gatherPhi, 24) << spp;
  }
  lighting::GatherCacheSettings always = g;
  always.fullGatherSpp = 0;
  EXPECT_EQ(always.recordGather(1).gatherTheta, 8);
  EXPECT_EQ(lighting::GatherCacheSettings{}.recordGather(1).gatherTheta, 6);  // pm's: never cut
  lighting::GatherCacheSettings tiny;
  tiny.gatherTheta = 2;
  tiny.gatherPhi = 3;
  tiny.fullGatherSpp = 4;
  EXPECT_EQ(tiny.recordGather(1).gatherTheta, 2);
  EXPECT_EQ(tiny.recordGather(1).gatherPhi, 3);

  // The render reports what its records gathered.
  lighting::AlaIntegrator ala(agents(3000));
  const auto eight = ala.render(cornell(), options(24, 8, 2));
  EXPECT_EQ(eight.stats["irradiance_cache"]["record_gather"]["rays"], 8 * 24 + 84);
}

// The geometry and proximity sensors steer only their own deployment, so the render skips
// them: the image is byte-identical to the whole deployment's, and the stats say so.
TEST(AlaIntegrator, SensorsNoOracleReadsAreSkippedWithTheSameImage) {
  lighting::AlaSettings deploy = agents(5000);
  deploy.unreadSensors = lighting::UnreadSensors::Deploy;
  lighting::AlaIntegrator skip(agents(5000)), whole(deploy);
  lighting::RenderResult a = skip.render(cornell(), options(32, 2, 2));
  lighting::RenderResult b = whole.render(cornell(), options(32, 2, 2));
  expectSameBytes(a.image, b.image);
  const auto& perKind = a.stats["ala"]["sensors_per_kind"];
  EXPECT_EQ(perKind["geometry"], 0);
  EXPECT_EQ(perKind["proximity"], 0);
  EXPECT_EQ(perKind["penumbra"], b.stats["ala"]["sensors_per_kind"]["penumbra"]);
  EXPECT_EQ(perKind["irradiance"], b.stats["ala"]["sensors_per_kind"]["irradiance"]);
  EXPECT_GT(b.stats["ala"]["sensors_per_kind"]["geometry"].get<std::uint64_t>(), 0u);
  std::set<std::string> skipped, skippedWhole;
  for (const auto& e : a.stats["skipped"]) skipped.insert(e["stage"].get<std::string>());
  for (const auto& e : b.stats["skipped"]) skippedWhole.insert(e["stage"].get<std::string>());
  EXPECT_TRUE(skipped.count("geometry_sensors"));
  EXPECT_TRUE(skipped.count("proximity_sensors"));
  EXPECT_FALSE(skippedWhole.count("geometry_sensors"));
  EXPECT_EQ(a.stats["settings"]["unread_sensors"], "skip");
}

TEST(AlaIntegrator, SkipsTheCausticMapWithoutSpecularSurfaces) {
  auto dir = testutil::tempDir("ala-integrator-diffuse");
  auto scene = lighting::loadScene(testutil::writeFile(dir / "floor.json", R"({
    "camera": {"position": [0, 3, -4], "look_at": [0, 0, 0], "fov": 60},
    "film": {"width": 16, "height": 16},
    "materials": [{"name": "white", "type": "diffuse", "albedo": [0.5, 0.5, 0.5]}],
    "lights": [{"name": "bulb", "type": "point", "position": [0, 2, 0], "intensity": [4, 4, 4]}],
    "shapes": [{"name": "floor", "type": "quad", "corner": [-4, 0, -4], "edge_u": [8, 0, 0], "edge_v": [0, 0, 8], "material": "white"}]})"));
  lighting::AlaIntegrator ala(agents(2000));
  lighting::RenderResult r = ala.render(*scene, options(16, 1, 2));
  bool caustic = false;
  for (const auto& e : r.stats["skipped"]) caustic |= e["stage"] == "caustic_map";
  EXPECT_TRUE(caustic);
  EXPECT_FALSE(r.stats["memory"].contains("caustic_map_bytes"));
  // A lone floor under a point light: the image is the direct light alone, positive and finite.
  EXPECT_GT(testutil::meanLuminance(r.image), 0.0);
  EXPECT_EQ(r.stats["nonfinite_samples"], 0);
}

}  // namespace

// What the pixel loop keeps: freeing the swarm (and the sensors' values no blend reads) changes
// no pixel, in either irradiance mode, and takes the agents' list and the simulation away.
TEST(AlaIntegrator, FreeingTheSwarmKeepsTheImageToTheByte) {
  for (lighting::IrradianceMode mode : {lighting::IrradianceMode::Cache, lighting::IrradianceMode::Sensors}) {
    lighting::AlaSettings s = agents(5000);
    s.irradianceMode = mode;
    lighting::AlaIntegrator freed(s), kept(s);
    kept.keepSwarm(true);
    lighting::RenderResult a = freed.render(cornell(), options(32, 2, 2));
    lighting::RenderResult b = kept.render(cornell(), options(32, 2, 2));
    expectSameBytes(a.image, b.image);
    EXPECT_TRUE(freed.swarm().released());
    EXPECT_TRUE(freed.swarm().cast().agents.empty());
    EXPECT_EQ(freed.swarm().agentIndex(), nullptr);
    EXPECT_FALSE(kept.swarm().released());
    EXPECT_EQ(kept.swarm().cast().agents.size(), b.stats["ala"]["agents"].get<std::size_t>());
    EXPECT_EQ(a.stats["ala"]["swarm_kept"], false);
    EXPECT_EQ(b.stats["ala"]["swarm_kept"], true);
    // The oracles keep the same tables either way; only the kept swarm adds its own entry.
    EXPECT_EQ(a.stats["memory"]["ala_kept"], b.stats["memory"]["ala_kept"]);
    EXPECT_FALSE(a.stats["memory"].contains("ala_swarm_bytes"));
    EXPECT_GT(b.stats["memory"]["ala_swarm_bytes"].get<std::uint64_t>(),
              b.stats["memory"]["ala_swarm_built"].get<std::uint64_t>());
  }
}

std::uint64_t sumOf(const nlohmann::json& parts, const std::string& except = "") {
  std::uint64_t sum = 0;
  for (const auto& [key, value] : parts.items())
    if (key != except) sum += value.get<std::uint64_t>();
  return sum;
}

// The memory entries add up: the top-level `_bytes` entries to total_bytes, the parts of what
// the pixel loop keeps to ALA's three entries, the preparation's parts to its peak.
TEST(AlaIntegrator, MemoryEntriesAddUpToTheirTotals) {
  for (bool keep : {false, true}) {
    lighting::AlaIntegrator ala(agents(5000));
    ala.keepSwarm(keep);
    const nlohmann::json m = ala.render(cornell(), options(32, 1, 2)).stats["memory"];
    std::uint64_t total = 0;
    for (const auto& [key, value] : m.items())
      if (key != "total_bytes" && key.ends_with("_bytes")) total += value.get<std::uint64_t>();
    EXPECT_EQ(m["total_bytes"].get<std::uint64_t>(), total);
    const nlohmann::json& kept = m["ala_kept"];
    for (const char* part : {"agent_index_bytes", "voters_bytes", "network_bytes", "sensors_bytes",
                             "sensor_index_bytes", "guide_bytes"})
      EXPECT_GT(kept[part].get<std::uint64_t>(), 0u) << part;
    EXPECT_EQ(sumOf(kept), m["ala_agents_bytes"].get<std::uint64_t>() +
                               m["ala_sensors_bytes"].get<std::uint64_t>() +
                               m["ala_network_bytes"].get<std::uint64_t>());
    const nlohmann::json& prep = m["ala_preparation"];
    EXPECT_EQ(prep["peak_bytes"].get<std::uint64_t>(), sumOf(prep, "peak_bytes"));
    for (const char* part : {"agents_bytes", "sensors_bytes", "network_bytes", "cast_agents_bytes",
                             "agent_index_bytes", "oracles_bytes", "caustic_map_bytes"})
      EXPECT_GT(prep[part].get<std::uint64_t>(), 0u) << part;
    // The sensors' direct, indirect and caustic values give way to the one value the landing
    // blend reads: the oracles keep less than they held once prepared.
    EXPECT_LT(sumOf(kept, "agent_index_bytes"), prep["oracles_bytes"].get<std::uint64_t>());
    EXPECT_GT(prep["peak_bytes"].get<std::uint64_t>(), 2 * sumOf(kept));
  }
}

// Without the shadow oracle nothing reads the agents at render time: their kd-tree is freed.
TEST(AlaIntegrator, WithoutTheShadowOracleNoAgentIsKept) {
  lighting::AlaSettings s = agents(5000);
  s.shadowOracle = false;
  lighting::AlaIntegrator ala(s);
  const nlohmann::json m = ala.render(cornell(), options(32, 1, 2)).stats["memory"];
  EXPECT_EQ(m["ala_agents_bytes"], 0);
  EXPECT_EQ(m["ala_network_bytes"], 0);
  EXPECT_EQ(m["ala_kept"]["agent_index_bytes"], 0);
  EXPECT_GT(m["ala_preparation"]["agent_index_bytes"].get<std::uint64_t>(), 0u);
}
