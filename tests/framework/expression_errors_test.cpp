// Every kind of error in an expression behaviour, reported when the model file is loaded, with
// the JSON path of the expression and, where there is one, the column in it.
#include <gtest/gtest.h>

#include "framework/io/model_json.h"

namespace framework {
namespace {

std::string errorOf(const std::string& behaviour) {
  std::string text = R"j({"model": "t",
    "agents": [{"name": "A", "population": 4, "position": "position",
                "variables": [{"name": "position", "type": "vec3"},
                              {"name": "velocity", "type": "vec3"},
                              {"name": "energy", "type": "float", "default": 1},
                              {"name": "n", "type": "int32"}]}],
    "environment": [{"name": "dt", "type": "float", "default": 0.5}],
    "graphs": [{"name": "g", "agent": "A", "topology": "knn", "k": 2,
                "fields": [{"name": "e", "type": "float"}, {"name": "v", "type": "vec3"}]},
               {"name": "h", "agent": "A", "topology": "knn", "k": 2}],
    "behaviours": [{"name": "tell", "agent": "A", "outputs": ["g", "h"], "send": [{"graph": "g"}, {"graph": "h"}]},
                   {"name": "b", "agent": "A", )j" +
                     behaviour + "]}";
  try {
    loadModelString(text, "m.json", BehaviourRegistry{});
  } catch (const json::InputError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(ExpressionErrors, UnknownVariableNamesPathAndColumn) {
  EXPECT_EQ(errorOf(R"j("writes": ["velocity"], "update": {"velocity": "velocity + velocty * dt"}})j"),
            "m.json: behaviours[1].update.velocity: unknown variable 'velocty' at column 12");
}

TEST(ExpressionErrors, UnknownFunction) {
  EXPECT_EQ(errorOf(R"j("writes": ["energy"], "update": {"energy": "2 * gauss(energy)"}})j"),
            "m.json: behaviours[1].update.energy: unknown function 'gauss' at column 5");
}

TEST(ExpressionErrors, Syntax) {
  EXPECT_EQ(errorOf(R"j("writes": ["energy"], "update": {"energy": "(energy + 1"}})j"),
            "m.json: behaviours[1].update.energy: missing parenthesis at the end");
  EXPECT_EQ(errorOf(R"j("writes": ["energy"], "update": {"energy": "  "}})j"),
            "m.json: behaviours[1].update.energy: empty expression");
}

TEST(ExpressionErrors, WritingAnUndeclaredVariableIsRefused) {
  EXPECT_EQ(
      errorOf(R"j("writes": ["energy"], "update": {"n": "n + 1"}})j"),
      "m.json: behaviours[1].update.n: behaviour 'b' of agent 'A': writes variable 'n' without declaring it "
      "(add it to writes)");
  EXPECT_EQ(
      errorOf(R"j("writes": ["energy"], "update": {"mass": "1"}})j"),
      "m.json: behaviours[1].update.mass: behaviour 'b' of agent 'A': agent 'A' has no variable 'mass'");
}

TEST(ExpressionErrors, ReadingAnUndeclaredVariableIsRefused) {
  EXPECT_EQ(
      errorOf(R"j("writes": ["energy"], "update": {"energy": "energy + n"}})j"),
      "m.json: behaviours[1].update.energy: behaviour 'b' of agent 'A': reads variable 'n' without declaring "
      "it (add it to reads or writes) at column 10");
}

TEST(ExpressionErrors, AssignmentIsRefused) {
  EXPECT_EQ(errorOf(R"j("writes": ["energy"], "update": {"energy": "n = 3"}})j"),
            "m.json: behaviours[1].update.energy: '=' assigns, which an expression may not (write through "
            "\"update\"; compare with ==) at column 3");
}

TEST(ExpressionErrors, AVec3ReadWholeInAScalarExpression) {
  EXPECT_EQ(
      errorOf(R"j("writes": ["energy"], "reads": ["velocity"], "update": {"energy": "1 + velocity"}})j"),
      "m.json: behaviours[1].update.energy: 'velocity' is a vec3: read velocity.x, .y or .z here at column "
      "5");
  EXPECT_EQ(
      errorOf(R"j("writes": ["velocity"], "update": {"velocity": ["1", "2"]}})j"),
      "m.json: behaviours[1].update.velocity: expected three expressions (x, y, z) or one for all three");
}

TEST(ExpressionErrors, Aggregates) {
  EXPECT_EQ(
      errorOf(R"j("writes": ["energy"], "update": {"energy": "1 + mean(g.e)"}})j"),
      "m.json: behaviours[1].update.energy: behaviour 'b' of agent 'A': receives from message graph 'g' "
      "without declaring it as an input at column 5");
  EXPECT_EQ(errorOf(R"j("writes": ["energy"], "inputs": ["g"], "update": {"energy": "sum(g.mass)"}})j"),
            "m.json: behaviours[1].update.energy: message graph 'g' has no field 'mass' at column 1");
  EXPECT_EQ(errorOf(R"j("writes": ["energy"], "inputs": ["g"], "update": {"energy": "mean(g)"}})j"),
            "m.json: behaviours[1].update.energy: mean needs a message field: mean(g.<field>) at column 1");
  EXPECT_EQ(errorOf(R"j("writes": ["energy"], "inputs": ["g"], "update": {"energy": "count(g.e)"}})j"),
            "m.json: behaviours[1].update.energy: count takes a graph, not a field: count(g) at column 1");
  EXPECT_EQ(errorOf(R"j("writes": ["energy"], "inputs": ["g"], "update": {"energy": "max(g.e.x)"}})j"),
            "m.json: behaviours[1].update.energy: message field 'e' is float, which has no component 'x' at "
            "column 1");
  EXPECT_EQ(errorOf(R"j("writes": ["energy"], "inputs": ["g"], "update": {"energy": "max(g.v)"}})j"),
            "m.json: behaviours[1].update.energy: 'max(g.v)' is a vec3: read max(g.v.x), .y or .z here at "
            "column 1");
}

TEST(ExpressionErrors, DeathBirthsAndMessagesMustBeDeclared) {
  EXPECT_EQ(
      errorOf(R"j("die": "energy < 0"})j"),
      "m.json: behaviours[1].die: behaviour 'b' of agent 'A': dies without declaring it (add \"allowDeath\": "
      "true)");
  EXPECT_EQ(
      errorOf(R"j("birth": {"agent": "A"}})j"),
      "m.json: behaviours[1].birth.agent: behaviour 'b' of agent 'A': gives birth to agent type 'A' without "
      "declaring it");
  EXPECT_EQ(errorOf(R"j("births": ["A"], "birth": {"agent": "A", "set": {"mass": "1"}}})j"),
            "m.json: behaviours[1].birth.set.mass: agent 'A' has no variable 'mass'");
  EXPECT_EQ(
      errorOf(R"j("send": {"graph": "g"}})j"),
      "m.json: behaviours[1].send.graph: behaviour 'b' of agent 'A': sends on message graph 'g' without "
      "declaring it as an output");
  EXPECT_EQ(errorOf(R"j("outputs": ["g"], "send": {"graph": "g", "set": {"mass": "1"}}})j"),
            "m.json: behaviours[1].send.set.mass: message graph 'g' has no field 'mass'");
}

TEST(ExpressionErrors, TheBodyItself) {
  EXPECT_EQ(
      errorOf(R"j("function": "x", "die": "1"})j"),
      "m.json: behaviours[1].die: a behaviour has a \"function\" or an expression body (let, update, die, "
      "birth, send), not both");
  EXPECT_EQ(errorOf(R"j("writes": ["energy"], "update": {"energy": "1"}, "udpate": {}})j"),
            "m.json: behaviours[1].udpate: unknown key (nothing reads it; check the spelling)");
  EXPECT_EQ(errorOf(R"j("parameters": {"n": 1}, "writes": ["energy"], "update": {"energy": "1"}})j"),
            "m.json: behaviours[1].parameters.n: 'n' is a variable of agent 'A'");
  EXPECT_EQ(errorOf(R"j("writes": ["energy"], "let": [{"a": "1", "b": "2"}], "update": {"energy": "1"}})j"),
            "m.json: behaviours[1].let[0]: expected one name and its expression, e.g. {\"p\": \"beta * "
            "count(contacts)\"}");
  EXPECT_EQ(errorOf(R"j("writes": ["energy"], "let": [{"a": "b"}, {"b": "1"}], "update": {"energy": "a"}})j"),
            "m.json: behaviours[1].let[0].a: unknown variable 'b' at column 1");
}

TEST(ExpressionErrors, RadiusGraphs) {
  auto graphError = [](const std::string& graph) {
    std::string text = R"j({"model": "t", "agents": [{"name": "A", "position": "p",
        "variables": [{"name": "p", "type": "vec3"}]}], "graphs": [)j" +
                       graph + "]}";
    try {
      loadModelString(text, "m.json", BehaviourRegistry{});
    } catch (const json::InputError& e) {
      return std::string(e.what());
    }
    return std::string("<no error>");
  };
  EXPECT_EQ(graphError(R"j({"name": "r", "agent": "A", "topology": "radius", "radius": 0})j"),
            "m.json: graphs[0].radius: expected a number > 0, got 0");
  EXPECT_EQ(
      graphError(R"j({"name": "r", "agent": "A", "topology": "radius", "radius": 1, "period": [1, 0, 0]})j"),
      "m.json: graphs[0]: model 't': message graph 'r': a period must be at least twice the radius");
}

}  // namespace
}  // namespace framework
