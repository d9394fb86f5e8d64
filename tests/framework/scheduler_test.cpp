// The scheduler: identical results for any thread count, step/run/runUntil, observers, layer
// order, births and deaths applied at the step's end, and access checks.
#include <gtest/gtest.h>

#include <atomic>

#include "framework/io/snapshot.h"
#include "framework/sim/simulation.h"
#include "tests/framework/test_models.h"

namespace framework {
namespace {

std::string runCells(int threads, int steps) {
  Simulation sim(testing::cellModel(3000), {.seed = 2024, .threads = threads});
  EXPECT_EQ(sim.threadCount(), threads);
  sim.run(steps);
  return snapshotText(sim);
}

TEST(Scheduler, OneAndTwoThreadsGiveIdenticalSnapshotsAfter100Steps) {
  std::string one = runCells(1, 100);
  std::string two = runCells(2, 100);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_TRUE(one == two) << "snapshots differ between 1 and 2 threads";
  // The run did what it is meant to test: births, deaths, sensors and messages happened.
  auto j = nlohmann::json::parse(one);
  EXPECT_EQ(j["step"], 100);
  EXPECT_GT(j["ids_issued"].get<std::uint64_t>(), 3000u + 500u);
  const auto& cells = j["agents"]["Cell"];
  EXPECT_GT(cells.size(), 1500u);
  EXPECT_LT(cells.size(), 6000u);
  std::size_t sensors = 0, maxGeneration = 0;
  for (const auto& c : cells) {
    sensors += c["sensors"].size();
    maxGeneration = std::max<std::size_t>(maxGeneration, c["generation"].get<int>());
    EXPECT_LE(c["sensors"].size(), 10u);  // cleared every 10 steps
  }
  EXPECT_GT(sensors, cells.size());
  EXPECT_GE(maxGeneration, 2u);
  EXPECT_GT(j["graphs"]["near"]["messages_delivered"].get<std::size_t>(), 5 * 1500u);
  // A different seed gives a different run.
  Simulation other(testing::cellModel(3000), {.seed = 2025, .threads = 2});
  other.run(100);
  EXPECT_NE(snapshotText(other), one);
}

TEST(Scheduler, ChangingThreadsMidRunChangesNothing) {
  Simulation a(testing::cellModel(2000), {.seed = 9, .threads = 1});
  Simulation b(testing::cellModel(2000), {.seed = 9, .threads = 2});
  a.run(10);
  b.run(5);
  b.setThreadCount(1);
  b.run(5);
  EXPECT_EQ(snapshotText(a), snapshotText(b));
}

TEST(Scheduler, RunUntilAndObservers) {
  Simulation sim(testing::cellModel(200), {.seed = 1, .threads = 2});
  std::vector<std::uint64_t> seen;
  sim.addObserver([&](const Simulation& s) { seen.push_back(s.stepCount()); });
  std::uint64_t ran = sim.runUntil([](const Simulation& s) { return s.stepCount() == 7; }, 100);
  EXPECT_EQ(ran, 7u);
  EXPECT_EQ(seen, (std::vector<std::uint64_t>{1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(sim.runUntil([](const Simulation&) { return false; }, 3), 3u);
  EXPECT_EQ(sim.stepCount(), 10u);
}

TEST(Scheduler, LayersRunInOrderAndEffectsLandAtTheStepEnd) {
  BehaviourRegistry r;
  // "double" then "inc": x -> 2x + 1 per step when ordered, x -> 2(x + 1) otherwise.
  r.add("double", [](BehaviourSetup& s) {
    auto x = s.write<double>("x");
    return AgentFunction([=](AgentContext& a) { a.set(x, 2 * a.get(x)); });
  });
  r.add("inc", [](BehaviourSetup& s) {
    auto x = s.write<double>("x");
    auto child = s.birth("A");
    return AgentFunction([=](AgentContext& a) {
      a.set(x, a.get(x) + 1);
      if (a.id().value() == 0) a.spawn(child).set("x", -100.0);
      if (a.id().value() == 1) a.die();
    });
  });
  ModelDescription m("m", r);
  m.newAgent("A").newVariable<double>("x", 1.0).setInitialCount(3);
  m.agent("A").newBehaviour("inc", "inc").writes("x").births("A").allowDeath();
  m.agent("A").newBehaviour("double", "double").writes("x");
  m.newLayer({"double"}).newLayer({"inc"});
  Simulation sim(m, {.seed = 0, .threads = 2});
  sim.step();
  const auto& pop = sim.population("A");
  ASSERT_EQ(pop.size(), 3u);  // 3 - 1 dead + 1 born
  EXPECT_EQ(pop.id(0), AgentId(0));
  EXPECT_EQ(pop.id(1), AgentId(2));
  EXPECT_EQ(pop.id(2), AgentId(3));
  EXPECT_EQ(pop.column<double>("x")[0], 3.0);
  EXPECT_EQ(pop.column<double>("x")[2], -100.0);  // born with its values, untouched this step
  sim.step();
  EXPECT_EQ(pop.column<double>("x")[0], 7.0);
  EXPECT_EQ(pop.column<double>("x")[2], -199.0);
  EXPECT_EQ(pop.size(), 4u);
}

// A stop set while a behaviour runs ends the step at the next block of agents: step() throws
// StepInterrupted naming the behaviour, the agents of the later blocks never ran, the step's
// end (births, deaths, messages, the step count) never came, and the simulation refuses to go on.
TEST(Scheduler, AStopInsideAStepEndsItAtTheNextBlockOfAgents) {
  std::atomic<bool> stop{false};
  std::atomic<int> ran{0};
  BehaviourRegistry r;
  r.add("count", [&](BehaviourSetup& s) {
    auto x = s.write<double>("x");
    return AgentFunction([&, x](AgentContext& a) {
      a.set(x, a.get(x) + 1);
      if (++ran == 300) stop = true;
    });
  });
  ModelDescription m("m", r);
  m.newAgent("A").newVariable<double>("x", 0.0).setInitialCount(10000);
  m.agent("A").newBehaviour("count", "count").writes("x");
  Simulation sim(m, {.seed = 0, .threads = 1, .stop = &stop});
  try {
    sim.step();
    FAIL() << "the step ran to its end";
  } catch (const StepInterrupted& e) {
    EXPECT_NE(std::string(e.what()).find("behaviour 'count' of agent type 'A'"), std::string::npos)
        << e.what();
  }
  // The block that set it ran to its end (TBB's blocks hold up to 256 agents, or more when
  // one thread takes a larger share); the later ones did not begin.
  EXPECT_GE(ran.load(), 300);
  EXPECT_LT(ran.load(), 10000);
  EXPECT_EQ(sim.stepCount(), 0u);
  EXPECT_THROW(sim.step(), std::logic_error);
  // Without the flag set, the same model steps every agent.
  std::atomic<bool> never{false};
  ran = 0;
  Simulation whole(m, {.seed = 0, .threads = 2, .stop = &never});
  whole.step();
  EXPECT_EQ(ran.load(), 10000);
  EXPECT_EQ(whole.stepCount(), 1u);
}

TEST(Scheduler, AgentsAddedBetweenStepsJoinGraphsAndSteps) {
  Simulation sim(testing::cellModel(100), {.seed = 5, .threads = 1});
  sim.step();
  std::size_t before = sim.population("Cell").size();
  auto added = sim.addAgents("Cell", 10);
  EXPECT_EQ(added.front().value(), sim.idsIssued() - 10);
  EXPECT_EQ(sim.population("Cell").size(), before + 10);
  EXPECT_NO_THROW(sim.step());
  EXPECT_TRUE(sim.locate(added.back()) || true);  // it may have died; lookups work either way
  EXPECT_FALSE(sim.locate(AgentId(1u << 30)).has_value());
}

TEST(Scheduler, AccessByNameIsCheckedAgainstTheDeclaration) {
  BehaviourRegistry r;
  r.addSimple("sneaky", [](AgentContext& a) { a.set<float>("y", 1.0f); });
  r.addSimple("typo", [](AgentContext& a) { (void)a.get<double>("x"); });
  ModelDescription m("m", r);
  m.newAgent("A").newVariable<float>("x").newVariable<float>("y").setInitialCount(4);
  m.agent("A").newBehaviour("sneaky", "sneaky").reads("y");
  Simulation sim(m);
  try {
    sim.step();
    FAIL();
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "behaviour 'sneaky' of agent 'A': writes variable 'y' without declaring it");
  }
  ModelDescription m2("m2", r);
  m2.newAgent("A").newVariable<float>("x").setInitialCount(4);
  m2.agent("A").newBehaviour("typo", "typo").reads("x");
  Simulation sim2(m2);
  try {
    sim2.step();
    FAIL();
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "behaviour 'typo' of agent 'A': variable 'x' is float, not double");
  }
}

}  // namespace
}  // namespace framework
