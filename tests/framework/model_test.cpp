// Declaration errors of the builder API: each throws at once, naming what is wrong.
#include <gtest/gtest.h>

#include "framework/model/model_description.h"
#include "framework/sim/agent_context.h"
#include "framework/sim/behaviour_setup.h"
#include "framework/sim/simulation.h"

namespace framework {
namespace {

BehaviourRegistry testRegistry() {
  BehaviourRegistry r;
  r.addSimple("noop", [](AgentContext&) {});
  r.add("reads_x", [](BehaviourSetup& s) {
    auto x = s.read<float>("x");
    return AgentFunction([x](AgentContext& a) { (void)a.get(x); });
  });
  return r;
}

template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const ModelError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(ModelDescription, DuplicateVariableNamesAgent) {
  ModelDescription m("m", testRegistry());
  auto& a = m.newAgent("Boid").newVariable<float>("x", 0.f);
  EXPECT_EQ(errorOf([&] { a.newVariable<int>("x", 1); }), "agent 'Boid': duplicate variable 'x'");
}

TEST(ModelDescription, DuplicateAgentTypeAndSensorKind) {
  ModelDescription m("m", testRegistry());
  m.newAgent("Boid").newSensorKind("light");
  EXPECT_EQ(errorOf([&] { m.newAgent("Boid"); }), "model 'm': duplicate agent type 'Boid'");
  EXPECT_EQ(errorOf([&] { m.agent("Boid").newSensorKind("light"); }),
            "agent 'Boid': duplicate sensor kind 'light'");
}

TEST(ModelDescription, UnknownBehaviourFunctionListsRegistered) {
  ModelDescription m("m", testRegistry());
  m.newAgent("Boid");
  EXPECT_EQ(errorOf([&] { m.agent("Boid").newBehaviour("fly", "flap"); }),
            "behaviour 'fly' of agent 'Boid': unknown behaviour function 'flap' (registered: "
            "noop, reads_x)");
}

TEST(ModelDescription, UndeclaredVariableInBehaviour) {
  ModelDescription m("m", testRegistry());
  m.newAgent("Boid").newVariable<float>("x");
  EXPECT_EQ(errorOf([&] { m.agent("Boid").newBehaviour("b", "noop").reads("y"); }),
            "behaviour 'b' of agent 'Boid': reads unknown variable 'y'");
}

TEST(ModelDescription, UnboundMessageGraph) {
  ModelDescription m("m", testRegistry());
  m.newAgent("Boid").newVariable<Vec3>("position");
  EXPECT_EQ(errorOf([&] { m.agent("Boid").newBehaviour("b", "noop").messageInput("near"); }),
            "behaviour 'b' of agent 'Boid': receives from unbound message graph 'near' (no such "
            "graph)");
  // A graph that is received from but that nothing sends on is unbound too.
  m.newKnnGraph("near", "Boid", 4);
  m.agent("Boid").newBehaviour("listen", "noop").messageInput("near");
  EXPECT_EQ(errorOf([&] { m.validate(); }),
            "behaviour 'listen' of agent 'Boid': receives from message graph 'near', but no "
            "behaviour sends on it (unbound message)");
  EXPECT_EQ(errorOf([&] { Simulation sim(m); }), errorOf([&] { m.validate(); }));
}

TEST(ModelDescription, DependencyCycleIsNamed) {
  ModelDescription m("m", testRegistry());
  m.newAgent("A");
  m.agent("A").newBehaviour("a", "noop");
  m.agent("A").newBehaviour("b", "noop").dependsOn("a");
  m.agent("A").newBehaviour("c", "noop").dependsOn("b");
  EXPECT_EQ(errorOf([&] { m.behaviour("a").dependsOn("c"); }),
            "behaviour 'a' of agent 'A': dependency cycle: a -> b -> c -> a");
  EXPECT_TRUE(m.findDependencyCycle().empty());  // the refused edge was not kept
  auto layers = m.executionLayers();
  ASSERT_EQ(layers.size(), 3u);
  EXPECT_EQ(layers[2], std::vector<std::string>{"c"});
  EXPECT_EQ(errorOf([&] { m.behaviour("a").dependsOn("a"); }),
            "behaviour 'a' of agent 'A': depends on itself");
}

TEST(ModelDescription, ConflictingBehavioursInOneLayer) {
  ModelDescription m("m", testRegistry());
  m.newAgent("A").newVariable<float>("x");
  m.agent("A").newBehaviour("w", "noop").writes("x");
  m.agent("A").newBehaviour("r", "reads_x").reads("x");
  EXPECT_EQ(errorOf([&] { m.validate(); }),
            "behaviours 'w' and 'r' run in the same layer over agent 'A' and both touch "
            "variable 'x', one writing it; order them with dependsOn or layers");
  m.behaviour("r").dependsOn("w");
  EXPECT_NO_THROW(m.validate());
}

TEST(ModelDescription, ExplicitLayersMustCoverAndRespectDependencies) {
  ModelDescription m("m", testRegistry());
  m.newAgent("A");
  m.agent("A").newBehaviour("a", "noop");
  m.agent("A").newBehaviour("b", "noop").dependsOn("a");
  m.newLayer({"b"});
  EXPECT_EQ(errorOf([&] { m.executionLayers(); }),
            "behaviour 'a' of agent 'A': not in any layer (when layers are declared, every step "
            "behaviour must be in one)");
  m.newLayer({"a"});
  EXPECT_EQ(errorOf([&] { m.executionLayers(); }),
            "behaviour 'b' of agent 'A': depends on 'a', which is not in an earlier layer");
  EXPECT_EQ(errorOf([&] { m.newLayer({"zz"}); }), "model 'm': layer 2 names unknown behaviour 'zz'");
}

TEST(ModelDescription, WrongTypes) {
  ModelDescription m("m", testRegistry());
  auto& a = m.newAgent("A").newVariable<float>("x").newVariable<int>("n");
  EXPECT_EQ(errorOf([&] { a.newVariable("y", ValueType::Float, Value(1.0)); }),
            "agent 'A': variable 'y' is declared float but its default is double");
  EXPECT_EQ(errorOf([&] { a.setPositionVariable("x"); }),
            "agent 'A': position variable 'x' must be vec3, not float");
  EXPECT_EQ(errorOf([&] { m.newKnnGraph("g", "A", 3); }),
            "model 'm': message graph 'g': agent 'A' has no vec3 position variable");
  // A handle of the wrong type is refused when the behaviour is bound.
  BehaviourRegistry r = testRegistry();
  r.add("int_as_float", [](BehaviourSetup& s) {
    auto n = s.read<float>("n");
    return AgentFunction([n](AgentContext& c) { (void)c.get(n); });
  });
  ModelDescription m2("m2", r);
  m2.newAgent("A").newVariable<int>("n");
  m2.agent("A").newBehaviour("b", "int_as_float").reads("n");
  EXPECT_EQ(errorOf([&] { Simulation sim(m2); }),
            "behaviour 'b' of agent 'A': variable 'n' is int32, not float");
}

TEST(ModelDescription, UndeclaredAccessIsRefusedAtBinding) {
  ModelDescription m("m", testRegistry());
  m.newAgent("A").newVariable<float>("x");
  m.agent("A").newBehaviour("b", "reads_x");  // declares no reads
  EXPECT_EQ(errorOf([&] { Simulation sim(m); }),
            "behaviour 'b' of agent 'A': reads variable 'x' without declaring it (add it to "
            "reads or writes)");
}

TEST(ModelDescription, SimulationFreezesACopy) {
  ModelDescription m("m", testRegistry());
  m.newAgent("A").newVariable<float>("x", 2.5f).setInitialCount(3);
  Simulation sim(m);
  m.agent("A").newVariable<float>("y");
  m.agent("A").setInitialCount(10);
  EXPECT_EQ(sim.model().agent("A").variables().size(), 1u);
  EXPECT_EQ(sim.population("A").size(), 3u);
  EXPECT_EQ(sim.population("A").column<float>("x")[2], 2.5f);
  // The copy points at itself: declaring on a copy checks against the copy.
  ModelDescription copy = m;
  copy.agent("A").newVariable<int>("z");
  EXPECT_EQ(m.agent("A").findVariable("z"), nullptr);
  EXPECT_NO_THROW(copy.agent("A").newBehaviour("b", "noop").reads("z"));
}

}  // namespace
}  // namespace framework
