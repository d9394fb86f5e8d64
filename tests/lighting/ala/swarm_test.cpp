// The swarm as a step-by-step simulation: its phases run one at a time, once each, and neither
// stepping the phases nor stepping the simulation past the deployment deploys a second time
// beyond the model's bounds.

#include <gtest/gtest.h>

#include "lighting/ala/model_file.h"
#include "lighting/ala/swarm.h"
#include "lighting/app/registry.h"
#include "tests/lighting/test_util.h"

namespace {

const lighting::Scene& cornell() {
  static std::unique_ptr<lighting::Scene> scene =
      lighting::loadScene(testutil::sourcePath("scenes/cornell-box.json"));
  return *scene;
}

lighting::AlaSwarmOptions small() {
  lighting::AlaSwarmOptions o;
  o.agents = 1500;
  o.seed = 5;
  o.threads = 2;
  return o;
}

TEST(AlaSwarm, PhasesRunOneAtATimeInTheirNamedOrder) {
  lighting::AlaSwarm swarm;
  swarm.begin(cornell(), small());
  EXPECT_EQ(swarm.phases().names(), (std::vector<std::string>{"cast", "network", "deploy"}));
  EXPECT_EQ(swarm.agents().size(), 0u);
  ASSERT_TRUE(swarm.stepPhase());  // cast
  EXPECT_GT(swarm.agents().size(), 1000u);
  EXPECT_FALSE(swarm.simulation().initialised());
  EXPECT_EQ(swarm.agents().sensors().size(), 0u);
  ASSERT_TRUE(swarm.stepPhase());  // network
  EXPECT_TRUE(swarm.simulation().initialised());
  EXPECT_GT(swarm.simulation().graph("proximity").edgeCount(), 0u);
  EXPECT_EQ(swarm.agents().sensors().size(), 0u);
  ASSERT_TRUE(swarm.stepPhase());  // deploy
  EXPECT_GT(swarm.agents().sensors().size(), 0u);
  EXPECT_TRUE(swarm.phases().done());
}

TEST(AlaSwarm, SteppingPastTheDeploymentChangesNothing) {
  lighting::AlaSwarm swarm;
  swarm.build(cornell(), small());
  const std::size_t sensors = swarm.agents().sensors().size();
  const std::uint64_t steps = swarm.simulation().stepCount();
  EXPECT_FALSE(swarm.stepPhase());
  EXPECT_FALSE(swarm.stepPhase());
  EXPECT_EQ(swarm.agents().sensors().size(), sensors);
  EXPECT_EQ(swarm.simulation().stepCount(), steps);
}

TEST(AlaSwarm, SteppingTheSimulationAgainKeepsEveryAgentWithinItsBounds) {
  lighting::AlaSwarm swarm;
  swarm.build(cornell(), small());
  swarm.simulation().step();  // a caller going around the phases
  swarm.simulation().step();
  const auto& pop = swarm.agents();
  const auto& sensors = pop.sensors();
  auto deployed = pop.column<std::int32_t>("sensors");
  for (std::size_t i = 0; i < pop.size(); ++i) {
    ASSERT_LE(sensors.count(i), 20u) << "agent " << i;
    ASSERT_EQ(static_cast<std::size_t>(deployed[i]), sensors.count(i)) << "agent " << i;
    int perKind[4] = {0, 0, 0, 0};
    for (std::uint32_t s = sensors.begin(i); s < sensors.end(i); ++s) ++perKind[sensors.kinds()[s]];
    for (int k = 0; k < 4; ++k) ASSERT_LE(perKind[k], 6) << "agent " << i << " kind " << k;
  }
}

// The sensors of one kind index, agent by agent: (agent, position) in store order.
std::vector<std::pair<std::size_t, framework::Vec3>> sensorsOfKind(const lighting::AlaSwarm& swarm,
                                                                   std::uint16_t kind) {
  const auto& sensors = swarm.agents().sensors();
  std::vector<std::pair<std::size_t, framework::Vec3>> out;
  for (std::size_t i = 0; i < swarm.agents().size(); ++i)
    for (std::uint32_t s = sensors.begin(i); s < sensors.end(i); ++s)
      if (sensors.kinds()[s] == kind) out.emplace_back(i, sensors.positions()[s]);
  return out;
}

bool samePoints(const std::vector<std::pair<std::size_t, framework::Vec3>>& a,
                const std::vector<std::pair<std::size_t, framework::Vec3>>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].first != b[i].first || a[i].second.x != b[i].second.x || a[i].second.y != b[i].second.y ||
        a[i].second.z != b[i].second.z)
      return false;
  return true;
}

// A renderer names the kinds its oracles read; the built-in model's trailing geometry and
// proximity sensors are then not deployed, and the penumbra and irradiance sensors are the
// same, sensor for sensor, as in the whole deployment.
TEST(AlaSwarm, KindsNoCallerReadsAreNotDeployedAndTheOthersStayTheSame) {
  lighting::AlaSwarm whole, read;
  whole.build(cornell(), small());
  lighting::AlaSwarmOptions o = small();
  o.deployOnly = {"irradiance", "penumbra"};
  read.build(cornell(), o);
  EXPECT_TRUE(whole.skippedKinds().empty());
  EXPECT_EQ(read.skippedKinds(), (std::vector<std::string>{"geometry", "proximity"}));
  // Kind indices of the model's declaration: penumbra 0, irradiance 1, geometry 2, proximity 3.
  for (std::uint16_t k : {0, 1}) {
    const auto a = sensorsOfKind(whole, k), b = sensorsOfKind(read, k);
    EXPECT_GT(a.size(), 100u) << "kind " << k;
    EXPECT_TRUE(samePoints(a, b)) << "kind " << k;
  }
  for (std::uint16_t k : {2, 3}) {
    EXPECT_GT(sensorsOfKind(whole, k).size(), 100u) << "kind " << k;
    EXPECT_TRUE(sensorsOfKind(read, k).empty()) << "kind " << k;
  }
}

// Only trailing unread kinds go: an unread kind before a read one is deployed (its sensors
// count against the shared bound of the kinds after it), and at least one kind stays.
TEST(AlaSwarm, OnlyTrailingUnreadKindsAreTrimmedFromTheGoldMiner) {
  const auto kindsOf = [](const framework::ModelDescription& m) {
    std::vector<std::string> out;
    for (const auto& b : m.behaviours())
      if (b.function() == "ala.gold_miner") out = b.parameters().at("kinds").get<std::vector<std::string>>();
    return out;
  };
  std::string text = lighting::builtInAlaModel();
  const std::string kinds = R"("kinds": ["penumbra", "irradiance", "geometry", "proximity"])";
  const auto at = text.find(kinds);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, kinds.size(), R"("kinds": ["geometry", "irradiance", "proximity", "penumbra"])");
  auto dir = testutil::tempDir("ala-swarm-trim");
  const std::string file = testutil::writeFile(dir / "model.json", text);

  framework::ModelDescription m = lighting::loadAlaModel(file);
  EXPECT_EQ(lighting::trimUnreadKinds(m, {"irradiance"}),
            (std::vector<std::string>{"proximity", "penumbra"}));
  EXPECT_EQ(kindsOf(m), (std::vector<std::string>{"geometry", "irradiance"}));

  framework::ModelDescription all = lighting::loadAlaModel(file);
  EXPECT_TRUE(lighting::trimUnreadKinds(all, {}).empty());  // nothing named: the whole deployment
  EXPECT_EQ(kindsOf(all).size(), 4u);

  framework::ModelDescription none = lighting::loadAlaModel(file);
  EXPECT_EQ(lighting::trimUnreadKinds(none, {"light"}).size(), 3u);
  EXPECT_EQ(kindsOf(none), (std::vector<std::string>{"geometry"}));
}

}  // namespace
