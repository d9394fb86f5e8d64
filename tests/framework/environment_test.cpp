// The model environment: declared typed properties (C++ and JSON), set from C++ between steps,
// read by behaviours through handles checked at bind time; opaque objects with a checked type.
#include <gtest/gtest.h>

#include "framework/io/model_json.h"
#include "framework/sim/agent_context.h"
#include "framework/sim/behaviour_setup.h"
#include "framework/sim/simulation.h"

namespace framework {
namespace {

template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "<no error>";
}

struct Field {  // an opaque domain object: a linear field value(x) = slope * x
  float slope;
};

// Every agent sets its level to gain * (slope of the object) * its index + offset.
BehaviourRegistry envRegistry() {
  BehaviourRegistry r;
  r.add("env.level", [](BehaviourSetup& s) {
    auto level = s.write<float>("level");
    auto gain = s.environment<float>("gain");
    auto offset = s.environment<Vec3>("offset");
    auto field = s.environmentObject<Field>("field");
    return AgentFunction([=](AgentContext& a) {
      a.set(level, a.get(gain) * a.get(field).slope * static_cast<float>(a.index()) + a.get(offset).y);
    });
  });
  return r;
}

ModelDescription envModel() {
  ModelDescription m("env", envRegistry());
  m.environment()
      .newProperty<float>("gain", 2.0f)
      .newProperty<Vec3>("offset", Vec3(0, 0.5f, 0))
      .newObject("field");
  m.newAgent("A").newVariable<float>("level", 0.0f).setInitialCount(4);
  m.agent("A").newBehaviour("level", "env.level").writes("level");
  return m;
}

TEST(Environment, BehavioursReadPropertiesAndObjectsSetBetweenSteps) {
  Simulation sim(envModel(), {.seed = 1, .threads = 2});
  EXPECT_EQ(sim.environment().get<float>("gain"), 2.0f);  // the declared default
  sim.environment().setObject<Field>("field", std::make_shared<const Field>(Field{3.0f}));
  sim.step();
  auto level = sim.population("A").column<float>("level");
  EXPECT_EQ(level[3], 2.0f * 3.0f * 3 + 0.5f);
  sim.environment().set<float>("gain", 0.5f);
  sim.environment().set<Vec3>("offset", Vec3(0, -1, 0));
  sim.step();
  EXPECT_EQ(level[3], 0.5f * 3.0f * 3 - 1.0f);
  EXPECT_EQ(sim.environment().object<Field>("field").slope, 3.0f);
}

TEST(Environment, JsonDeclaresTheSameEnvironment) {
  ModelDescription m = loadModelString(R"({
    "model": "env",
    "environment": [{"name": "gain", "type": "float", "default": 2},
                    {"name": "offset", "type": "vec3", "default": [0, 0.5, 0]},
                    {"name": "field", "type": "object"}],
    "agents": [{"name": "A", "population": 4, "variables": [{"name": "level", "type": "float"}]}],
    "behaviours": [{"name": "level", "agent": "A", "function": "env.level", "writes": ["level"]}]})",
                                       "env.json", envRegistry());
  Simulation sim(m, {.seed = 1, .threads = 1});
  sim.environment().setObject<Field>("field", std::make_shared<const Field>(Field{1.0f}));
  sim.step();
  EXPECT_EQ(sim.population("A").column<float>("level")[2], 2.0f * 2 + 0.5f);
}

TEST(Environment, UndeclaredAndMistypedAccessIsRefused) {
  auto bindWith = [](std::function<void(BehaviourSetup&)> body) {
    ModelDescription m = envModel();
    m.registry().add("probe", [body](BehaviourSetup& s) {
      body(s);
      return AgentFunction([](AgentContext&) {});
    });
    m.agent("A").newBehaviour("probe", "probe").dependsOn("level");
    Simulation sim(m);
  };
  EXPECT_EQ(
      errorOf([&] { bindWith([](BehaviourSetup& s) { s.environment<float>("gian"); }); }),
      "behaviour 'probe' of agent 'A': reads environment property 'gian', which the model does not declare");
  EXPECT_EQ(errorOf([&] { bindWith([](BehaviourSetup& s) { s.environment<double>("gain"); }); }),
            "behaviour 'probe' of agent 'A': environment property 'gain' is float, not double");
  EXPECT_EQ(
      errorOf([&] { bindWith([](BehaviourSetup& s) { s.environmentObject<Field>("scene"); }); }),
      "behaviour 'probe' of agent 'A': reads environment object 'scene', which the model does not declare");

  Simulation sim(envModel(), {.seed = 1, .threads = 1});
  Environment& env = sim.environment();
  EXPECT_EQ(errorOf([&] { env.set<double>("gain", 1.0); }),
            "Environment::set: environment property 'gain' is float, not double");
  EXPECT_EQ(errorOf([&] { env.set<float>("radius", 1.0f); }),
            "Environment::set: the model declares no environment property 'radius'");
  EXPECT_EQ(errorOf([&] { env.get<std::int32_t>("gain"); }),
            "Environment::get: environment property 'gain' is float, not int32");
  // An object read before it is set, or as another type.
  EXPECT_EQ(errorOf([&] { sim.step(); }),
            "environment object 'field' is not set (set it with Simulation::environment().setObject before "
            "the step)");
  env.setObject<int>("field", std::make_shared<const int>(3));
  EXPECT_NE(errorOf([&] { sim.step(); }).find("environment object 'field' holds a "), std::string::npos);
  EXPECT_EQ(errorOf([&] { env.setObject<int>("scene", nullptr); }),
            "Environment::setObject: the model declares no environment object 'scene'");
}

TEST(Environment, ASetDuringAStepIsRefused) {
  ModelDescription m = envModel();
  Simulation* running = nullptr;
  m.registry().add("meddle", [&running](BehaviourSetup&) {
    return AgentFunction([&running](AgentContext& a) {
      if (a.index() == 0) running->environment().set<float>("gain", 9.0f);
    });
  });
  m.agent("A").newBehaviour("meddle", "meddle").dependsOn("level");
  Simulation sim(m, {.seed = 1, .threads = 1});
  running = &sim;
  sim.environment().setObject<Field>("field", std::make_shared<const Field>(Field{1.0f}));
  EXPECT_EQ(errorOf([&] { sim.step(); }),
            "Environment::set('gain') during a step: the environment changes only before or between steps");
  sim.environment().set<float>("gain", 1.0f);  // unlocked again after the failed step
  EXPECT_EQ(sim.environment().get<float>("gain"), 1.0f);
}

TEST(Environment, DeclarationErrorsNameTheCallAndTheJsonPath) {
  ModelDescription m("m");
  m.environment().newProperty<float>("r", 1.0f);
  try {
    m.environment().newObject("r");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_STREQ(e.what(), "environment: duplicate property 'r'");
  }
  auto jsonError = [](const std::string& environment) {
    std::string text = R"({"model": "m", "agents": [], "environment": )" + environment + "}";
    try {
      loadModelString(text, "m.json", {});
    } catch (const json::InputError& e) {
      return std::string(e.what());
    }
    return std::string("<no error>");
  };
  EXPECT_EQ(jsonError(R"([{"name": "r", "type": "float"}, {"name": "r", "type": "int32"}])"),
            "m.json: environment[1].name: environment: duplicate property 'r'");
  EXPECT_EQ(jsonError(R"([{"name": "scene", "type": "object", "default": 0}])"),
            "m.json: environment[0].default: an environment object has no default (C++ sets it)");
  EXPECT_EQ(jsonError(R"([{"name": "r", "type": "int32", "default": 0.5}])"),
            "m.json: environment[0].default: expected an integer, got 0.5");
  EXPECT_EQ(jsonError(R"([{"name": "r", "type": "float", "value": 1}])"),
            "m.json: environment[0].value: unknown key (nothing reads it; check the spelling)");
}

}  // namespace
}  // namespace framework
