// Typed sensor kinds: fields declared in the model (C++ and JSON), read and written through
// handles resolved at bind time, refused unless declared, exported in snapshots, thread-independent.
#include <gtest/gtest.h>

#include "framework/io/model_json.h"
#include "framework/io/snapshot.h"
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

// Each agent places `count` thermometers, each with a reading, a gradient vector, a flag and a
// sample count; then, every step, adds 1 to each reading in place (a field write on its own
// sensors) and, at step 2, clears them and adds one fresh thermometer with defaults only.
BehaviourRegistry thermoRegistry() {
  BehaviourRegistry r;
  r.add("thermo.place", [](BehaviourSetup& s) {
    auto pos = s.write<Vec3>("position");
    auto kind = s.writeSensors("thermo");
    auto reading = s.field<float>(kind, "reading");
    auto gradient = s.field<Vec3>(kind, "gradient");
    auto hot = s.field<bool>(kind, "hot");
    auto samples = s.field<std::int32_t>(kind, "samples");
    int count = static_cast<int>(s.parameters().at("count").integerInRange(1, 8));
    return AgentFunction([=](AgentContext& a) {
      CounterRng rng = a.random();
      Vec3 p(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
      a.set(pos, p);
      for (int i = 0; i < count; ++i) {
        float t = rng.nextFloat();
        a.addSensor(kind, p + Vec3(0.01f * i, 0, 0))
            .set(reading, t)
            .set(gradient, Vec3(t, 2 * t, static_cast<float>(i)))
            .set(hot, t > 0.5f)
            .set(samples, static_cast<std::int32_t>(a.id().value() * 10 + i));
      }
    });
  });
  r.add("thermo.warm", [](BehaviourSetup& s) {
    auto kind = s.writeSensors("thermo");
    auto reading = s.field<float>(kind, "reading");
    return AgentFunction([=](AgentContext& a) {
      for (std::uint32_t j = a.sensorsBegin(); j < a.sensorsEnd(); ++j)
        if (a.sensorKind(j) == kind.kind) a.set(reading, j, a.get(reading, j) + 1.0f);
      if (a.step() == 2) {
        a.clearSensors(kind);
        a.addSensor(kind, Vec3(9, 9, 9));  // every field at its declared default
      }
    });
  });
  return r;
}

const char* kThermoJson = R"({
  "model": "thermo",
  "agents": [{"name": "Room", "population": 40,
              "variables": [{"name": "position", "type": "vec3"}],
              "sensors": [{"kind": "thermo", "fields": [
                             {"name": "reading", "type": "float", "default": -1},
                             {"name": "gradient", "type": "vec3", "default": [0, 0, 1]},
                             {"name": "hot", "type": "bool"},
                             {"name": "samples", "type": "int32", "default": 7}]},
                          {"kind": "plain"}]}],
  "behaviours": [
    {"name": "place", "agent": "Room", "function": "thermo.place", "phase": "init",
     "parameters": {"count": 3}, "writes": ["position"], "writesSensors": ["thermo"]},
    {"name": "warm", "agent": "Room", "function": "thermo.warm", "writesSensors": ["thermo"]}
  ]})";

ModelDescription thermoModelCpp() {
  ModelDescription m("thermo", thermoRegistry());
  m.newAgent("Room")
      .newVariable<Vec3>("position")
      .newSensorKind("thermo", {{"reading", ValueType::Float, Value(-1.0f)},
                                {"gradient", ValueType::Vec3, Value(Vec3(0, 0, 1))},
                                {"hot", ValueType::Bool},
                                {"samples", ValueType::Int32, Value(std::int32_t{7})}})
      .newSensorKind("plain")
      .setInitialCount(40);
  m.agent("Room")
      .newBehaviour("place", "thermo.place")
      .setPhase(BehaviourPhase::Init)
      .setParameters({{"count", 3}})
      .writes("position")
      .writesSensors("thermo");
  m.agent("Room").newBehaviour("warm", "thermo.warm").writesSensors("thermo");
  return m;
}

TEST(TypedSensors, DeclaredFieldsAndTheImplicitValue) {
  ModelDescription json = loadModelString(kThermoJson, "thermo.json", thermoRegistry());
  ModelDescription cpp = thermoModelCpp();
  for (const ModelDescription* m : {&json, &cpp}) {
    const auto& kinds = m->agent("Room").sensorKinds();
    ASSERT_EQ(kinds.size(), 2u);
    ASSERT_EQ(kinds[0].fields.size(), 4u);
    EXPECT_EQ(kinds[0].fields[1].name, "gradient");
    EXPECT_EQ(kinds[0].fields[1].type, ValueType::Vec3);
    EXPECT_EQ(std::get<Vec3>(kinds[0].fields[1].initial), Vec3(0, 0, 1));
    EXPECT_EQ(std::get<std::int32_t>(kinds[0].fields[3].initial), 7);
    // A kind that declares nothing has one float `value`, default 0.
    ASSERT_EQ(kinds[1].fields.size(), 1u);
    EXPECT_EQ(kinds[1].fields[0].name, "value");
    EXPECT_EQ(kinds[1].fields[0].type, ValueType::Float);
  }
  // Record layout: float at 0, vec3 at 4, bool at 16, int32 at 20; 24 bytes.
  Simulation sim(cpp, {.seed = 1, .threads = 1});
  const RecordLayout& layout = sim.population("Room").sensors().layout(0);
  EXPECT_EQ(layout.offset(1), 4u);
  EXPECT_EQ(layout.offset(2), 16u);
  EXPECT_EQ(layout.offset(3), 20u);
  EXPECT_EQ(layout.recordSize(), 24u);
}

TEST(TypedSensors, FieldsRoundTripThroughAStepAndInPlaceWrites) {
  for (bool fromJson : {false, true}) {
    ModelDescription m =
        fromJson ? loadModelString(kThermoJson, "thermo.json", thermoRegistry()) : thermoModelCpp();
    Simulation sim(m, {.seed = 5, .threads = 2});
    sim.initialise();
    const SensorStore& s = sim.population("Room").sensors();
    ASSERT_EQ(s.size(), 120u);
    auto reading = s.field<float>("thermo", "reading");
    auto gradient = s.field<Vec3>("thermo", "gradient");
    auto hot = s.field<bool>("thermo", "hot");
    auto samples = s.field<std::int32_t>("thermo", "samples");
    std::vector<float> initial;
    for (std::uint32_t j = 0; j < s.size(); ++j) {
      float t = s.get(reading, j);
      initial.push_back(t);
      std::uint32_t owner = s.owners()[j], i = j - s.begin(owner);
      EXPECT_EQ(s.get(gradient, j), Vec3(t, 2 * t, static_cast<float>(i)));
      EXPECT_EQ(s.get(hot, j), t > 0.5f);
      EXPECT_EQ(s.get(samples, j),
                static_cast<std::int32_t>(sim.population("Room").id(owner).value() * 10 + i));
    }
    sim.run(2);  // two in-place increments
    for (std::uint32_t j = 0; j < s.size(); ++j) EXPECT_EQ(s.get(reading, j), initial[j] + 2.0f);
    sim.step();  // step 2: +1, then cleared, one default sensor each
    ASSERT_EQ(s.size(), 40u);
    for (std::uint32_t j = 0; j < s.size(); ++j) {
      EXPECT_EQ(s.get(reading, j), -1.0f);
      EXPECT_EQ(s.get(gradient, j), Vec3(0, 0, 1));
      EXPECT_FALSE(s.get(hot, j));
      EXPECT_EQ(s.get(samples, j), 7);
      EXPECT_EQ(s.positions()[j], Vec3(9, 9, 9));
    }
    EXPECT_EQ(s.sizeOfKind(0), 40u);
  }
}

TEST(TypedSensors, UndeclaredOrMistypedAccessIsRefusedAtBindTime) {
  auto bind = [](std::function<void(BehaviourSetup&)> body, bool declare) {
    BehaviourRegistry r = thermoRegistry();
    r.add("probe", [body](BehaviourSetup& s) {
      body(s);
      return AgentFunction([](AgentContext&) {});
    });
    ModelDescription m = thermoModelCpp();
    m.registry() = r;
    auto& b = m.agent("Room").newBehaviour("probe", "probe").dependsOn("warm");
    if (declare) b.readsSensors("thermo");
    Simulation sim(m);
  };
  EXPECT_EQ(errorOf([&] { bind([](BehaviourSetup& s) { s.readSensors("thermo"); }, false); }),
            "behaviour 'probe' of agent 'Room': reads sensor kind 'thermo' without declaring it");
  EXPECT_EQ(errorOf([&] {
              bind([](BehaviourSetup& s) { s.field<float>(s.readSensors("thermo"), "readin"); }, true);
            }),
            "behaviour 'probe' of agent 'Room': sensor kind 'thermo' has no field 'readin'");
  EXPECT_EQ(errorOf([&] {
              bind([](BehaviourSetup& s) { s.field<float>(s.readSensors("thermo"), "gradient"); }, true);
            }),
            "behaviour 'probe' of agent 'Room': sensor field 'gradient' of kind 'thermo' is vec3, not float");
  EXPECT_EQ(
      errorOf([&] {
        bind([](BehaviourSetup& s) { s.field<double>(s.readSensors("thermo"), "reading"); }, true);
      }),
      "behaviour 'probe' of agent 'Room': sensor field 'reading' of kind 'thermo' is float, not double");
  // A read-only kind gives read-only fields: writing one is refused when it runs.
  ModelDescription m = thermoModelCpp();
  m.registry().add("scribble", [](BehaviourSetup& s) {
    auto reading = s.field<float>(s.readSensors("thermo"), "reading");
    return AgentFunction([=](AgentContext& a) {
      if (a.sensorsBegin() < a.sensorsEnd()) a.set(reading, a.sensorsBegin(), 0.0f);
    });
  });
  m.agent("Room").newBehaviour("scribble", "scribble").readsSensors("thermo").dependsOn("warm");
  Simulation sim(m, {.seed = 1, .threads = 1});
  EXPECT_EQ(errorOf([&] { sim.step(); }), "behaviour 'scribble': sets a field of a sensor it may not write");
  // Between steps, the store refuses a field of another kind and names both kinds.
  const SensorStore& s = sim.population("Room").sensors();
  EXPECT_EQ(errorOf([&] { s.field<float>("thermo", "value"); }), "sensor kind 'thermo': no field 'value'");
  EXPECT_EQ(errorOf([&] { s.field<Vec3>("thermo", "reading"); }),
            "sensor kind 'thermo': field 'reading' is float, not vec3");
  auto plain = s.field<float>("plain", "value");
  EXPECT_EQ(errorOf([&] { s.get(plain, 0); }),
            "SensorStore: sensor 0 is of sensor kind 'thermo', not of sensor kind 'plain'");
}

TEST(TypedSensors, DeclarationErrorsNameTheFieldAndTheJsonPath) {
  ModelDescription m("m");
  auto& a = m.newAgent("A");
  auto err = [&](std::vector<SensorFieldDeclaration> f) {
    try {
      a.newSensorKind("k", f);
    } catch (const ModelError& e) {
      return std::string(e.what());
    }
    return std::string("<no error>");
  };
  EXPECT_EQ(err({{"v", ValueType::Float}, {"v", ValueType::Vec3}}),
            "agent 'A': sensor kind 'k': duplicate field 'v'");
  EXPECT_EQ(err({{"position", ValueType::Vec3}}),
            "agent 'A': sensor kind 'k': field name 'position' is reserved for the sensor's own position");
  EXPECT_EQ(err({{"v", ValueType::Vec3, Value(1.0f)}}),
            "agent 'A': sensor kind 'k': field 'v' is declared vec3 but its default is float");

  auto jsonError = [](const std::string& fields) {
    std::string text =
        R"({"model": "m", "agents": [{"name": "A", "sensors": [{"kind": "k", "fields": )" + fields + "}]}]}";
    try {
      loadModelString(text, "m.json", {});
    } catch (const json::InputError& e) {
      return std::string(e.what());
    }
    return std::string("<no error>");
  };
  EXPECT_EQ(jsonError(R"([{"name": "a", "type": "float"}, {"name": "a", "type": "int32"}])"),
            "m.json: agents[0].sensors[0].fields[1].name: agent 'A': sensor kind 'k': duplicate field 'a'");
  EXPECT_EQ(jsonError(R"([{"name": "a", "type": "vec3", "default": 1}])"),
            "m.json: agents[0].sensors[0].fields[0].default: expected an array, got a number");
  EXPECT_EQ(
      jsonError(R"([{"name": "a", "type": "float", "defualt": 1}])"),
      "m.json: agents[0].sensors[0].fields[0].defualt: unknown key (nothing reads it; check the spelling)");
  EXPECT_EQ(jsonError(R"([{"name": "a", "type": "float3"}])").substr(0, 52),
            "m.json: agents[0].sensors[0].fields[0].type: expecte");
  EXPECT_EQ(jsonError("[]"),
            "m.json: agents[0].sensors[0].fields: expected at least one field (or no \"fields\" key: one "
            "float 'value')");
}

TEST(TypedSensors, SnapshotsWriteEveryField) {
  Simulation sim(thermoModelCpp(), {.seed = 5, .threads = 1});
  sim.initialise();
  const SensorStore& s = sim.population("Room").sensors();
  auto j = snapshotJson(sim);
  const auto& first = j["agents"]["Room"][0]["sensors"][1];
  EXPECT_EQ(first["kind"], "thermo");
  EXPECT_EQ(first["reading"].get<float>(), s.get(s.field<float>("thermo", "reading"), 1));
  EXPECT_EQ(first["gradient"][1].get<float>(), s.get(s.field<Vec3>("thermo", "gradient"), 1).y);
  EXPECT_EQ(first["samples"], s.get(s.field<std::int32_t>("thermo", "samples"), 1));
  EXPECT_EQ(first["hot"], s.get(s.field<bool>("thermo", "hot"), 1));

  std::string ply = sensorsPly(sim, "Room");
  EXPECT_NE(ply.find("property float thermo_reading\nproperty float thermo_gradient_x\nproperty float "
                     "thermo_gradient_y\nproperty float thermo_gradient_z\nproperty uchar thermo_hot\n"
                     "property int thermo_samples\nproperty float plain_value\nend_header\n"),
            std::string::npos);
  // Sensor 0: x y z kind owner reading gx gy gz hot samples plain_value.
  std::istringstream in(ply.substr(ply.find("end_header\n") + 11));
  float x, y, z, reading, gx, gy, gz, plainValue;
  unsigned kind, hot;
  double owner;
  std::int32_t samples;
  in >> x >> y >> z >> kind >> owner >> reading >> gx >> gy >> gz >> hot >> samples >> plainValue;
  EXPECT_EQ(kind, 0u);
  EXPECT_EQ(reading, s.get(s.field<float>("thermo", "reading"), 0));
  EXPECT_EQ(gy, 2 * reading);
  EXPECT_EQ(samples, s.get(s.field<std::int32_t>("thermo", "samples"), 0));
  EXPECT_EQ(plainValue, 0.0f);
}

TEST(TypedSensors, OneAndTwoThreadsWriteIdenticalFields) {
  std::string one, two;
  for (int threads : {1, 2}) {
    Simulation sim(thermoModelCpp(), {.seed = 9, .threads = threads});
    sim.run(2);
    (threads == 1 ? one : two) = snapshotText(sim) + sensorsPly(sim, "Room");
  }
  EXPECT_EQ(one, two);
  EXPECT_NE(one.find("\"gradient\""), std::string::npos);
}

TEST(TypedSensors, BytesCountTheContainers) {
  Simulation sim(thermoModelCpp(), {.seed = 5, .threads = 1});
  sim.initialise();
  const SensorStore& s = sim.population("Room").sensors();
  // 120 sensors: kind 2 + owner 4 + position 12 + slot 4 = 22 B each, 24 B records, 41 offsets;
  // a step of additions reserves exactly what it adds.
  EXPECT_EQ(s.bytes(), 120u * 22 + 120u * 24 + 41 * 4);
  const AgentPopulation& pop = sim.population("Room");
  EXPECT_EQ(pop.variableBytes(), 40u * (8 + 12));  // ids + position, reserved for the initial count
  EXPECT_EQ(pop.bytes(), pop.variableBytes() + s.bytes());
}

// A step split over two simulations (as over two ranks: Simulation::stepSlice), their slices
// exchanged as bytes and loaded in agent order, is the whole step, byte for byte, for steps that
// write fields in place, clear sensors and add them (step 2 of thermo.warm).
TEST(TypedSensors, SlicedStepsJoinedInOrderAreTheWholeStep) {
  const ModelDescription m = loadModelString(kThermoJson, "thermo.json", thermoRegistry());
  Simulation whole(m, {5, 2}), a(m, {5, 1}), b(m, {5, 2});
  const std::size_t cut = 15;  // of 40 agents
  for (int step = 0; step < 3; ++step) {
    whole.step();
    a.stepSlice("Room", 0, cut);
    b.stepSlice("Room", cut, 40);
    ByteWriter first, second;
    a.population("Room").saveRange(first, 0, cut);
    b.population("Room").saveRange(second, cut, 40);
    for (Simulation* sim : {&a, &b}) {
      sim->population("Room").sensors().clear();
      for (const ByteWriter* w : {&first, &second}) {
        ByteReader in(w->bytes());
        sim->population("Room").loadRange(in);
        EXPECT_TRUE(in.done());
      }
    }
  }
  const std::vector<std::byte> expected = whole.saveState();
  EXPECT_TRUE(a.saveState() == expected);
  EXPECT_TRUE(b.saveState() == expected);
  // The slices alone are not the whole step (the check can fail): one more step of a slice only.
  a.stepSlice("Room", 0, cut);
  whole.step();
  EXPECT_FALSE(a.saveState() == whole.saveState());
  // Loading a range over agents that already carry sensors is refused, naming why.
  ByteWriter again;
  b.population("Room").saveRange(again, 0, cut);
  ByteReader in(again.bytes(), "rank 0's agents");
  try {
    b.population("Room").loadRange(in);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "rank 0's agents: agents from 0 on already carry sensors");
  }
}

}  // namespace
}  // namespace framework
