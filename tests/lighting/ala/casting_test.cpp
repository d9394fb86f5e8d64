// ALA casting (paper 4.2): counts, crossing numbers in a hand-built scene, light paths as
// framework chain graphs, determinism.

#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <algorithm>
#include <map>

#include "lighting/ala/casting.h"
#include "lighting/ala/swarm.h"
#include "lighting/app/registry.h"
#include "tests/lighting/test_util.h"

namespace {

// A point light 2 above a 2 x 2 quad at y = 1, above a 8 x 8 floor at y = 0. Seen from the
// light, the small quad covers |x|, |z| < 2 on the floor.
const char* kTwoQuads = R"({
  "camera": {"position": [0, 5, -6], "look_at": [0, 0, 0], "fov": 60},
  "film": {"width": 16, "height": 16},
  "materials": [{"name": "white", "type": "diffuse", "albedo": [0.5, 0.5, 0.5]}],
  "lights": [{"name": "bulb", "type": "point", "position": [0, 2, 0], "intensity": [10, 10, 10]}],
  "shapes": [
    {"name": "blocker", "type": "quad", "corner": [-1, 1, -1], "edge_u": [2, 0, 0], "edge_v": [0, 0, 2], "material": "white"},
    {"name": "floor", "type": "quad", "corner": [-4, 0, -4], "edge_u": [8, 0, 0], "edge_v": [0, 0, 8], "material": "white"}
  ]
})";

std::unique_ptr<lighting::Scene> twoQuads() {
  auto dir = testutil::tempDir("ala-casting");
  return lighting::loadScene(testutil::writeFile(dir / "two-quads.json", kTwoQuads));
}

TEST(AlaCasting, CrossingCountsMatchTheGeometryOfTwoParallelQuads) {
  auto scene = twoQuads();
  lighting::CastOptions o;
  o.agents = 20000;
  o.seed = 3;
  o.maxBounces = 0;  // the straight clones only (reflected agents: below)
  lighting::CastResult r = lighting::castAgents(*scene, o);
  EXPECT_EQ(r.cast, 20000u);
  ASSERT_EQ(r.castPerLight.size(), 1u);
  EXPECT_EQ(r.castPerLight[0], 20000u);
  int onBlocker = 0, shadowed = 0, lit = 0, crossedOne = 0;
  for (const lighting::CastAgent& a : r.agents) {
    ASSERT_GE(a.path, 0);
    ASSERT_LT(a.path, 20000);
    EXPECT_NEAR(a.lightDistance, lighting::length(a.position - lighting::Vec3(0, 2, 0)), 1e-3f);
    if (a.crossings == 1) ++crossedOne;
    if (a.position.y > 0.5f) {
      EXPECT_EQ(a.crossings, 0);
      EXPECT_GT(a.normal.y, 0.99f);  // facing the light
      ++onBlocker;
    } else if (std::abs(a.position.x) < 1.99f && std::abs(a.position.z) < 1.99f) {
      EXPECT_EQ(a.crossings, 1) << a.position.x << " " << a.position.z;
      ++shadowed;
    } else if (std::abs(a.position.x) > 2.01f || std::abs(a.position.z) > 2.01f) {
      EXPECT_EQ(a.crossings, 0);
      ++lit;
    }
  }
  // Every ray that hits the blocker continues to the floor: one clone each.
  EXPECT_GT(onBlocker, 1000);
  EXPECT_EQ(crossedOne, onBlocker);
  EXPECT_GT(shadowed, onBlocker - 50);  // all but the band |x| or |z| in [1.99, 2.01]
  EXPECT_GT(lit, 1000);
  // Downward rays only hit something: half the sphere of directions, some miss the floor.
  EXPECT_LT(static_cast<std::size_t>(onBlocker + lit + shadowed), r.agents.size() + 1);
}

TEST(AlaCasting, ClonesOfOneRayFormAChainGraphOrderedByCrossings) {
  auto scene = twoQuads();
  lighting::AlaSwarm swarm;
  lighting::AlaSwarmOptions o;
  o.agents = 3000;
  o.seed = 5;
  o.threads = 2;
  swarm.build(*scene, o);
  const auto& pop = swarm.agents();
  ASSERT_EQ(pop.size(), swarm.cast().agents.size());
  auto path = pop.column<std::int64_t>("path");
  auto crossings = pop.column<std::int32_t>("crossings");
  std::map<std::int64_t, int> perPath;
  for (std::size_t i = 0; i < pop.size(); ++i) ++perPath[path[i]];
  std::size_t expectedEdges = 0;
  for (const auto& [p, count] : perPath) expectedEdges += static_cast<std::size_t>(count - 1);
  const framework::MessageGraph& chain = swarm.simulation().graph("light_path");
  EXPECT_EQ(chain.edgeCount(), expectedEdges);
  EXPECT_GT(expectedEdges, 100u);
  for (const framework::GraphEdge& e : chain.edges()) {
    std::size_t a = *pop.indexOf(e.from), b = *pop.indexOf(e.to);
    EXPECT_EQ(path[a], path[b]);
    EXPECT_EQ(crossings[a] + 1, crossings[b]);
  }
}

TEST(AlaCasting, AgentsDoNotDependOnThreadCountAndAreCappedInCrossings) {
  auto scene = lighting::loadScene(testutil::sourcePath("scenes/cornell-box.json"));
  lighting::CastOptions o;
  o.agents = 4000;
  o.seed = 9;
  o.maxCrossings = 3;
  lighting::CastResult one, two;
  {
    tbb::task_arena a1(1);
    a1.execute([&] { one = lighting::castAgents(*scene, o); });
  }
  {
    tbb::task_arena a2(2);
    a2.execute([&] { two = lighting::castAgents(*scene, o); });
  }
  ASSERT_EQ(one.agents.size(), two.agents.size());
  for (std::size_t i = 0; i < one.agents.size(); ++i) {
    EXPECT_EQ(one.agents[i].path, two.agents[i].path);
    EXPECT_EQ(one.agents[i].position.x, two.agents[i].position.x);
    EXPECT_LT(one.agents[i].crossings, 3);
  }
}

}  // namespace

// "An ALA acts like both a photon and a shadow photon": the first-hit agent is also reflected.
// Under a downward quad lamp the ceiling gets no agent from straight rays and their clones
// (they go down and leave through the floor), only from reflections; each reflected agent
// starts its own path (index + bounces x casts) with no clone.
TEST(AlaCasting, ReflectedAgentsReachTheSurfacesOnlyIndirectLightReaches) {
  auto scene = lighting::loadScene(testutil::sourcePath("scenes/diffuse-room.json"));
  auto onCeiling = [](const lighting::CastAgent& a) { return a.position.y > 2.999f && a.normal.y < -0.99f; };
  lighting::CastOptions o;
  o.agents = 4000;
  o.seed = 5;
  o.maxBounces = 0;
  lighting::CastResult straight = lighting::castAgents(*scene, o);
  for (const lighting::CastAgent& a : straight.agents) {
    ASSERT_EQ(a.bounces, 0);
    ASSERT_FALSE(onCeiling(a));
  }
  o.maxBounces = 3;
  lighting::CastResult all = lighting::castAgents(*scene, o);
  int ceiling = 0, deepest = 0;
  for (const lighting::CastAgent& a : all.agents) {
    ASSERT_GE(a.bounces, 0);
    ASSERT_LE(a.bounces, 3);
    deepest = std::max(deepest, a.bounces);
    if (a.bounces > 0) {
      ASSERT_EQ(a.crossings, 0);
      ASSERT_EQ(a.path / o.agents, a.bounces);  // index + bounces x casts
      ASSERT_GT(a.lightDistance, 0.0f);
    }
    ceiling += onCeiling(a);
  }
  EXPECT_GT(ceiling, 100);
  EXPECT_EQ(deepest, 3);
  EXPECT_GT(all.agents.size(), straight.agents.size() * 3 / 2);
  // The straight agents are the same with or without reflections (same random numbers first).
  std::size_t k = 0;
  for (const lighting::CastAgent& a : all.agents)
    if (a.bounces == 0) {
      ASSERT_LT(k, straight.agents.size());
      EXPECT_EQ(a.position, straight.agents[k].position);
      ++k;
    }
  EXPECT_EQ(k, straight.agents.size());
}

// Agents carry light as photons do (casting.h): in a closed box (with a shelf under the lamp)
// every cast ray's first surface is diffuse, so the first-hit agents carry the lamp's whole flux
// (4 pi I) and point back at it; Russian roulette keeps the reflected agents' flux unbiased
// (albedo x the flux after one bounce); the clones under the shelf carry none.
TEST(AlaCasting, AgentsCarryTheLampsFluxAsPhotonsDo) {
  const char* box = R"({
    "camera": {"position": [0.5, 0.5, 0.1], "look_at": [0.5, 0.5, 1], "fov": 60},
    "film": {"width": 8, "height": 8},
    "materials": [{"name": "grey", "type": "diffuse", "albedo": [0.6, 0.3, 0.15]}],
    "lights": [{"name": "bulb", "type": "point", "position": [0.3, 0.6, 0.45], "intensity": [2, 2, 2]}],
    "shapes": [
      {"name": "floor", "type": "quad", "corner": [0, 0, 0], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "material": "grey"},
      {"name": "ceiling", "type": "quad", "corner": [0, 1, 0], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "material": "grey"},
      {"name": "front", "type": "quad", "corner": [0, 0, 0], "edge_u": [1, 0, 0], "edge_v": [0, 1, 0], "material": "grey"},
      {"name": "back", "type": "quad", "corner": [0, 0, 1], "edge_u": [1, 0, 0], "edge_v": [0, 1, 0], "material": "grey"},
      {"name": "left", "type": "quad", "corner": [0, 0, 0], "edge_u": [0, 0, 1], "edge_v": [0, 1, 0], "material": "grey"},
      {"name": "right", "type": "quad", "corner": [1, 0, 0], "edge_u": [0, 0, 1], "edge_v": [0, 1, 0], "material": "grey"},
      {"name": "shelf", "type": "quad", "corner": [0.15, 0.3, 0.3], "edge_u": [0.3, 0, 0], "edge_v": [0, 0, 0.3], "material": "grey"}
    ]
  })";
  auto dir = testutil::tempDir("ala-casting-flux");
  auto scene = lighting::loadScene(testutil::writeFile(dir / "box.json", box));
  lighting::CastOptions o;
  o.agents = 40000;
  o.seed = 17;
  lighting::CastResult r = lighting::castAgents(*scene, o);
  const lighting::Vec3 lamp(0.3f, 0.6f, 0.45f);
  const double flux = 4.0 * 3.14159265358979 * 2.0;
  double first[3] = {0, 0, 0}, once[3] = {0, 0, 0};
  int firstCount = 0, clones = 0, reflected = 0;
  for (const lighting::CastAgent& a : r.agents) {
    if (a.bounces == 0 && a.crossings == 0) {
      ++firstCount;
      for (int c = 0; c < 3; ++c) first[c] += a.power[c];
      ASSERT_GT(lighting::dot(a.wi, lighting::normalize(lamp - a.position)), 0.999f);
    } else if (a.bounces == 0) {
      ++clones;
      ASSERT_EQ(a.power, lighting::Rgb(0.0f));
    } else {
      ++reflected;
      ASSERT_GT(lighting::dot(a.wi, a.normal), 0.0f);  // arrived from the side it faces
      if (a.bounces == 1)
        for (int c = 0; c < 3; ++c) once[c] += a.power[c];
    }
  }
  EXPECT_EQ(firstCount, 40000);
  EXPECT_GT(clones, 0);
  EXPECT_GT(reflected, 20000);
  const double albedo[3] = {0.6, 0.3, 0.15};
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(first[c] / flux, 1.0, 1e-4) << c;
    // One bounce survives with probability 0.6 (the largest albedo): about 24,000 agents, so the
    // sum's relative spread is about 0.6%; 3% is five of those.
    EXPECT_NEAR(once[c] / (albedo[c] * flux), 1.0, 0.03) << c;
  }
}
