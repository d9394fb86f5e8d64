// The swarm as a step-by-step simulation: its phases run one at a time, once each, and neither
// stepping the phases nor stepping the simulation past the deployment deploys a second time
// beyond the model's bounds.

#include <gtest/gtest.h>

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

}  // namespace
