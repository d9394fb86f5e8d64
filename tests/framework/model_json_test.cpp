// The JSON model file: the same declarations as the builder, and every error names its path.
#include "framework/io/model_json.h"

#include <gtest/gtest.h>

#include "framework/examples/sir/sir_behaviours.h"
#include "framework/sim/agent_context.h"

namespace framework {
namespace {

BehaviourRegistry registry() {
  BehaviourRegistry r;
  examples::registerSirBehaviours(r);
  r.addSimple("noop", [](AgentContext&) {});
  return r;
}

// A small valid model; tests break one thing in it at a time.
nlohmann::json baseModel() {
  return nlohmann::json::parse(R"({
    "model": "t",
    "agents": [{"name": "P", "population": 10,
                "variables": [{"name": "position", "type": "vec3"},
                              {"name": "state", "type": "int32", "default": 0},
                              {"name": "days_infected", "type": "int32"},
                              {"name": "infected_by", "type": "int64", "default": -1},
                              {"name": "infected_at", "type": "int32"}],
                "sensors": [{"kind": "probe", "parameters": {"median": 1.0}}]}],
    "graphs": [{"name": "g", "agent": "P", "topology": "knn", "k": 3,
                "fields": [{"name": "dose", "type": "float", "default": 1}]}],
    "behaviours": [
      {"name": "shed", "agent": "P", "function": "sir.shed",
       "parameters": {"graph": "g", "dose": 1}, "reads": ["state"], "outputs": ["g"]},
      {"name": "catch", "agent": "P", "function": "sir.catch",
       "parameters": {"graph": "g", "beta": 0.5},
       "writes": ["state", "days_infected", "infected_by", "infected_at"],
       "inputs": ["g"], "dependsOn": ["shed"]}
    ]})");
}

std::string errorOf(const nlohmann::json& model) {
  try {
    loadModelString(model.dump(), "m.json", registry());
  } catch (const json::InputError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(ModelJson, LoadsTheBaseModel) {
  ModelDescription m = loadModelString(baseModel().dump(), "m.json", registry());
  EXPECT_EQ(m.name(), "t");
  EXPECT_EQ(m.agent("P").variables().size(), 5u);
  EXPECT_EQ(m.agent("P").initialCount(), 10u);
  EXPECT_EQ(m.agent("P").sensorKinds()[0].parameters.at("median"), 1.0);
  EXPECT_EQ(m.findGraph("g")->k(), 3u);
  EXPECT_FALSE(m.findGraph("g")->directed());  // kNN networks are mutual by default
  EXPECT_EQ(m.executionLayers(), (std::vector<std::vector<std::string>>{{"shed"}, {"catch"}}));
  EXPECT_EQ(std::get<std::int64_t>(m.agent("P").findVariable("infected_by")->initial), -1);
}

TEST(ModelJson, DuplicateVariable) {
  auto j = baseModel();
  j["agents"][0]["variables"][2]["name"] = "state";
  EXPECT_EQ(errorOf(j), "m.json: agents[0].variables[2].name: agent 'P': duplicate variable 'state'");
}

TEST(ModelJson, WrongTypeOfDefault) {
  auto j = baseModel();
  j["agents"][0]["variables"][1]["default"] = "zero";
  EXPECT_EQ(errorOf(j), "m.json: agents[0].variables[1].default: expected an integer, got a string");
  j = baseModel();
  j["agents"][0]["variables"][0]["default"] = {1, 2};
  EXPECT_EQ(errorOf(j),
            "m.json: agents[0].variables[0].default: expected an array of 3 numbers, got 2 "
            "elements");
  j = baseModel();
  j["agents"][0]["variables"][1]["type"] = "int";
  EXPECT_EQ(errorOf(j),
            "m.json: agents[0].variables[1].type: expected one of 'float', 'double', 'int32', "
            "'int64', 'uint8', 'bool', 'vec3', got 'int'");
  j = baseModel();
  j["graphs"][0]["k"] = "eight";
  EXPECT_EQ(errorOf(j), "m.json: graphs[0].k: expected an integer, got a string");
}

TEST(ModelJson, UnknownBehaviourFunction) {
  auto j = baseModel();
  j["behaviours"][0]["function"] = "sir.sneeze";
  EXPECT_EQ(errorOf(j),
            "m.json: behaviours[0].function: behaviour 'shed' of agent 'P': unknown behaviour "
            "function 'sir.sneeze' (registered: noop, sir.catch, sir.place, sir.recover, "
            "sir.shed)");
}

TEST(ModelJson, UnboundMessage) {
  auto j = baseModel();
  j["behaviours"][1]["inputs"][0] = "h";
  EXPECT_EQ(errorOf(j),
            "m.json: behaviours[1].inputs[0]: behaviour 'catch' of agent 'P': receives from "
            "unbound message graph 'h' (no such graph)");
  j = baseModel();
  j["behaviours"][0].erase("outputs");
  j["behaviours"][0]["function"] = "noop";
  j["behaviours"][0].erase("parameters");
  EXPECT_EQ(errorOf(j),
            "m.json: behaviours: behaviour 'catch' of agent 'P': receives from message graph "
            "'g', but no behaviour sends on it (unbound message)");
}

TEST(ModelJson, CycleInDependencies) {
  auto j = baseModel();
  j["behaviours"][0]["dependsOn"] = {"catch"};
  EXPECT_EQ(errorOf(j),
            "m.json: behaviours[1].dependsOn[0]: behaviour 'catch' of agent 'P': dependency "
            "cycle: shed -> catch -> shed");
}

TEST(ModelJson, UnknownKeyIsATypo) {
  auto j = baseModel();
  j["graphs"][0]["directd"] = true;
  EXPECT_EQ(errorOf(j), "m.json: graphs[0].directd: unknown key (nothing reads it; check the spelling)");
}

TEST(ModelJson, BadAndUnknownParametersNameTheirPath) {
  auto j = baseModel();
  j["behaviours"][1]["parameters"]["beta"] = 2.0;
  EXPECT_EQ(errorOf(j), "m.json: behaviours[1].parameters.beta: expected a probability in [0, 1], got 2");
  j = baseModel();
  j["behaviours"][1]["parameters"]["gamma"] = 0.1;
  EXPECT_EQ(errorOf(j),
            "m.json: behaviours[1].parameters.gamma: unknown key (nothing reads it; check the "
            "spelling)");
  j = baseModel();
  j["behaviours"][1]["parameters"].erase("beta");
  EXPECT_EQ(errorOf(j), "m.json: behaviours[1].parameters: missing required key 'beta'");
}

TEST(ModelJson, RewiringWithoutRecompiling) {
  // A second catch behaviour bound to the same C++ function, with its own wiring and
  // parameters, declared only in the file.
  auto j = baseModel();
  j["graphs"].push_back({{"name", "chain"},
                         {"agent", "P"},
                         {"topology", "chain"},
                         {"group", "infected_at"},
                         {"order", "state"},
                         {"fields", {{{"name", "dose"}, {"type", "float"}}}}});
  j["behaviours"].push_back({{"name", "shed2"},
                             {"agent", "P"},
                             {"function", "sir.shed"},
                             {"parameters", {{"graph", "chain"}, {"dose", 0.5}}},
                             {"reads", {"state"}},
                             {"outputs", {"chain"}}});
  j["behaviours"].push_back({{"name", "catch2"},
                             {"agent", "P"},
                             {"function", "sir.catch"},
                             {"parameters", {{"graph", "chain"}, {"beta", 0.25}}},
                             {"writes", {"state", "days_infected", "infected_by", "infected_at"}},
                             {"inputs", {"chain"}},
                             {"dependsOn", {"catch", "shed2"}}});
  ModelDescription m = loadModelString(j.dump(), "m.json", registry());
  EXPECT_EQ(m.executionLayers(),
            (std::vector<std::vector<std::string>>{{"shed", "shed2"}, {"catch"}, {"catch2"}}));
  // Wiring a function to a graph it did not declare is refused, with the path.
  j["behaviours"][2]["parameters"]["graph"] = "g";
  EXPECT_EQ(errorOf(j),
            "m.json: behaviours[2]: behaviour 'shed2' of agent 'P': sends on message graph 'g' "
            "without declaring it as an output");
}

TEST(ModelJson, MissingFileAndMalformedJson) {
  try {
    loadModelFile("/nonexistent/model.json", registry());
    FAIL();
  } catch (const json::InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/model.json: <root>: cannot open file for reading");
  }
  try {
    loadModelString("{\"model\": }", "bad.json", registry());
    FAIL();
  } catch (const json::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: <root>: malformed JSON at line 1"), std::string::npos);
  }
}

TEST(ModelJson, TheSirExampleFileLoads) {
  ModelDescription m =
      loadModelFile(std::string(ALA_SOURCE_DIR) + "/framework/examples/sir.json", registry());
  EXPECT_EQ(m.name(), "sir_epidemic");
  EXPECT_EQ(m.initBehaviours(), std::vector<std::string>{"place"});
  EXPECT_EQ(m.executionLayers().size(), 3u);
}

}  // namespace
}  // namespace framework
