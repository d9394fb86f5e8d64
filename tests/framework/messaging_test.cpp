// Messaging between layers and between agent types: same-step delivery (a message written in
// one layer read by a later layer of the same step), graphs from one agent type to another,
// and neighbour queries from inside a behaviour. Exact small answers, the same bytes on one and
// two threads, and the load-time errors with their JSON paths.
#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <vector>

#include "framework/io/model_json.h"
#include "framework/io/snapshot.h"
#include "framework/sim/simulation.h"

namespace framework {
namespace {

ModelDescription load(const std::string& text) {
  return loadModelString(text, "m.json", BehaviourRegistry{});
}

std::string errorOf(const std::string& text) {
  try {
    load(text);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(loaded)";
}

// Five agents on a chain 0 -> 1 -> 2 -> 3 -> 4 (ordered by id); `tell` sends 10 id + step,
// `hear` (a later layer) records the sum of what it received.
std::string chainModel(const std::string& delivery,
                       const std::string& hearExtra = R"("dependsOn": ["tell"])") {
  return R"j({"model": "t",
    "agents": [{"name": "A", "population": 5,
                "variables": [{"name": "group", "type": "int32"}, {"name": "rank", "type": "float"},
                              {"name": "heard", "type": "double"}, {"name": "count", "type": "int32"}]}],
    "graphs": [{"name": "g", "agent": "A", "topology": "chain", "group": "group", "order": "rank",
                )j" +
         delivery + R"j("fields": [{"name": "x", "type": "double"}]}],
    "behaviours": [
      {"name": "rank", "agent": "A", "phase": "init", "writes": ["rank"], "update": {"rank": "id"}},
      {"name": "tell", "agent": "A", "outputs": ["g"], "send": {"graph": "g", "set": {"x": "10 * id + step"}}},
      {"name": "hear", "agent": "A", "inputs": ["g"], "writes": ["heard", "count"], )j" +
         hearExtra + R"j(,
       "update": {"heard": "sum(g.x)", "count": "count(g)"}}]})j";
}

TEST(SameStepDelivery, ALaterLayerReadsTheMessagesOfThisStep) {
  for (int threads : {1, 2}) {
    Simulation same(load(chainModel(R"("delivery": "same_step", )")), {.seed = 1, .threads = threads});
    Simulation next(load(chainModel("")), {.seed = 1, .threads = threads});
    for (int step = 0; step < 3; ++step) {
      same.step();
      next.step();
      auto heardSame = same.population("A").column<double>("heard");
      auto heardNext = next.population("A").column<double>("heard");
      auto countNext = next.population("A").column<std::int32_t>("count");
      for (std::size_t i = 0; i < 5; ++i) {
        // Agent i hears agent i - 1: this step's message (10 (i - 1) + step) with same-step
        // delivery, the last step's with the default (nothing in the first step).
        double expected = i == 0 ? 0.0 : 10.0 * static_cast<double>(i - 1) + step;
        EXPECT_EQ(heardSame[i], expected) << "agent " << i << " step " << step;
        EXPECT_EQ(heardNext[i], i == 0 || step == 0 ? 0.0 : expected - 1)
            << "agent " << i << " step " << step;
        EXPECT_EQ(countNext[i], i == 0 || step == 0 ? 0 : 1);
      }
    }
  }
}

// framework/examples/crowd.json: a moving crowd on a periodic radius graph rebuilt every step,
// with births and deaths: `tell` and `hear` in consecutive layers of one step, same-step
// delivery between them; one and two threads give the same bytes.
TEST(SameStepDelivery, OneAndTwoThreadsGiveIdenticalSnapshots) {
  std::string snapshots[2];
  for (int threads : {1, 2}) {
    Simulation sim(
        loadModelFile(std::string(ALA_SOURCE_DIR) + "/framework/examples/crowd.json", BehaviourRegistry{}),
        {.seed = 3, .threads = threads});
    sim.run(12);
    EXPECT_GT(sim.mailbox("near").delivered(), 0u);
    snapshots[threads - 1] = snapshotText(sim);
  }
  EXPECT_TRUE(snapshots[0] == snapshots[1]) << "snapshots differ between 1 and 2 threads";
}

TEST(SameStepDelivery, AReceiverThatDoesNotRunAfterTheSendersIsRefused) {
  EXPECT_EQ(errorOf(chainModel(R"("delivery": "same_step", )", R"("reads": [])")),
            "m.json: behaviours: behaviour 'hear' of agent 'A': receives same-step messages on graph 'g' in "
            "layer 0, not after layer 0 where 'tell' sends on it; order it after 'tell' with dependsOn or "
            "layers");
  EXPECT_EQ(errorOf(chainModel(R"("delivery": "today", )")),
            "m.json: graphs[0].delivery: expected one of 'next_step', 'same_step', got 'today'");
}

// Two predators (ids 0, 1) at x = 0 and 10, five prey (ids 2..6) at x = 0, 3, 6, 9, 12. The
// graph `scent` carries messages from predators to prey; each predator sends id + 1.
std::string predatorModel(const std::string& scent,
                          const std::string& preyInputs = R"("inputs": ["scent"])") {
  return R"j({"model": "pp",
    "agents": [{"name": "Predator", "population": 2, "position": "position",
                "variables": [{"name": "position", "type": "vec3"}, {"name": "pack", "type": "int32"}]},
               {"name": "Prey", "population": 5, "position": "position",
                "variables": [{"name": "position", "type": "vec3"}, {"name": "fear", "type": "double"},
                              {"name": "seen", "type": "int32"}]},
               {"name": "Plant", "population": 1}],
    "graphs": [{"name": "scent", "agent": "Predator", )j" +
         scent + R"j(,
                "fields": [{"name": "strength", "type": "double"}]}],
    "behaviours": [
      {"name": "hunt", "agent": "Predator", "phase": "init", "writes": ["position"],
       "update": {"position": ["10 * id", "0", "0"]}},
      {"name": "graze", "agent": "Prey", "phase": "init", "writes": ["position"],
       "update": {"position": ["3 * (id - 2)", "0", "0"]}},
      {"name": "roar", "agent": "Predator", "outputs": ["scent"],
       "send": {"graph": "scent", "set": {"strength": "id + 1"}}},
      {"name": "flee", "agent": "Prey", )j" +
         preyInputs + R"j(, "writes": ["fear", "seen"],
       "update": {"fear": "sum(scent.strength)", "seen": "count(scent)"}}]})j";
}

TEST(GraphBetweenTypes, PredatorsMessageThePreyNearThem) {
  struct Case {
    std::string scent;
    std::vector<double> fear;
  };
  const Case cases[] = {
      // Within 3.5: predator 0 reaches prey 2 and 3, predator 1 prey 5 and 6; prey 4 is alone.
      {R"("to": "Prey", "topology": "radius", "radius": 3.5)", {1, 1, 0, 2, 2}},
      // In a periodic box 20 long, within 8.5: predator 0 (x = 0) reaches prey 2, 3, 4 and 6
      // (x = 12, through its image at -8), predator 1 (x = 10) every prey but prey 2 (10 away).
      {R"("to": "Prey", "topology": "radius", "radius": 8.5, "period": [20, 0, 0])", {1, 3, 3, 2, 3}},
      // Each predator's nearest prey: prey 2 (x = 0) and prey 5 (x = 9).
      {R"("to": "Prey", "topology": "knn", "k": 1)", {1, 0, 0, 2, 0}},
      {R"("to": "Prey", "topology": "knn", "k": 2, "rebuild": "every_step")", {1, 1, 0, 2, 2}}};
  for (const Case& c : cases)
    for (int threads : {1, 2}) {
      Simulation sim(load(predatorModel(c.scent)), {.seed = 1, .threads = threads});
      sim.run(2);  // messages of the first step are read in the second
      auto fear = sim.population("Prey").column<double>("fear");
      auto seen = sim.population("Prey").column<std::int32_t>("seen");
      for (std::size_t i = 0; i < 5; ++i) {
        EXPECT_EQ(fear[i], c.fear[i]) << c.scent << ", prey " << i;
        EXPECT_EQ(seen[i], c.fear[i] == 3 ? 2 : c.fear[i] > 0 ? 1 : 0) << c.scent << ", prey " << i;
      }
      EXPECT_EQ(sim.graph("scent").sendersTo(AgentId(2)).size(), 1u);
      EXPECT_TRUE(sim.graph("scent").receiversOf(AgentId(2)).empty());  // prey send nothing
    }
}

TEST(GraphBetweenTypes, SameStepDelivery) {
  std::string model =
      predatorModel(R"("to": "Prey", "topology": "radius", "radius": 3.5, "delivery": "same_step")",
                    R"("inputs": ["scent"], "dependsOn": ["roar"])");
  Simulation sim(load(model), {.seed = 1, .threads = 2});
  sim.step();  // same-step: read in the step they were sent
  EXPECT_EQ(sim.population("Prey").column<double>("fear")[3], 2.0);
  sim.step();
  EXPECT_EQ(sim.graph("scent").edgeCount(), 4u);
}

// A checkpoint of a model with a graph between types (messages in flight from predators to
// prey) loads into a simulation on the other thread count and continues to the same bytes.
TEST(GraphBetweenTypes, ResumedFromACheckpointContinuesToTheUninterruptedBytes) {
  std::string model = predatorModel(R"("to": "Prey", "topology": "knn", "k": 2, "rebuild": "every_step")");
  Simulation whole(load(model), {.seed = 4, .threads = 1});
  whole.run(4);
  Simulation first(load(model), {.seed = 4, .threads = 1});
  first.run(2);
  std::vector<std::byte> state = first.saveState();
  Simulation second(load(model), {.seed = 9, .threads = 2});
  second.loadState(state);
  EXPECT_EQ(second.mailbox("scent").delivered(), 4u);  // two predators, two prey each
  second.run(2);
  EXPECT_TRUE(snapshotText(second) == snapshotText(whole));
  EXPECT_TRUE(second.saveState() == whole.saveState());
}

TEST(GraphBetweenTypes, DeclarationErrorsNameTheirPath) {
  EXPECT_EQ(errorOf(predatorModel(R"("to": "Wolf", "topology": "radius", "radius": 1)")),
            "m.json: graphs[0].to: model 'pp': message graph 'scent' connects unknown agent type 'Wolf'");
  EXPECT_EQ(
      errorOf(predatorModel(R"("to": "Predator", "topology": "radius", "radius": 1)")),
      "m.json: graphs[0].to: model 'pp': message graph 'scent': 'to' names its own agent type 'Predator' "
      "(leave it out for a graph over one type)");
  EXPECT_EQ(
      errorOf(predatorModel(R"("to": "Plant", "topology": "knn", "k": 1)")),
      "m.json: graphs[0].to: model 'pp': message graph 'scent': agent 'Plant' has no vec3 position variable");
  EXPECT_EQ(
      errorOf(predatorModel(R"("to": "Prey", "topology": "chain", "group": "pack", "order": "pack")")),
      "m.json: graphs[0].to: model 'pp': message graph 'scent': a chain links agents of one type (a graph "
      "between types is knn, radius or custom)");
  EXPECT_EQ(
      errorOf(predatorModel(R"("to": "Prey", "topology": "radius", "radius": 1, "directed": false)")),
      "m.json: graphs[0].directed: message graph 'scent': a graph from agent 'Predator' to agent 'Prey' "
      "carries messages one way (declare the other way as a second graph)");
  // The receiving end is the prey: a predator that reads the graph is refused.
  std::string model = predatorModel(R"("to": "Prey", "topology": "radius", "radius": 1)");
  const std::string outputs = R"("outputs": ["scent"])";
  model.replace(model.find(outputs), outputs.size(), R"("inputs": ["scent"])");
  EXPECT_EQ(
      errorOf(model),
      "m.json: behaviours[2].inputs[0]: behaviour 'roar' of agent 'Predator': receives from message graph "
      "'scent', which carries messages from agents of type 'Predator' to agents of type 'Prey'");
}

// Five agents on a line at x = id, energy = id^2 (ids 0..4), and a chain 0 -> 1 -> ... -> 4.
// `look` aggregates over the agents within 1.5 (its two neighbours on the line, itself
// excluded) and over the chain's senders, and writes energy: every agent reads the energies as
// they were when the behaviour started.
std::string lineModel(const std::string& neighbours, const std::string& update,
                      const std::string& evaluation) {
  return R"j({"model": "line",
    "agents": [{"name": "A", "population": 5, "position": "position",
                "variables": [{"name": "position", "type": "vec3"}, {"name": "energy", "type": "double"},
                              {"name": "n", "type": "int32"}, {"name": "s", "type": "double"},
                              {"name": "lo", "type": "double"}, {"name": "hi", "type": "double"},
                              {"name": "m", "type": "double"}, {"name": "up", "type": "double"}]},
               {"name": "B", "population": 2, "position": "position",
                "variables": [{"name": "position", "type": "vec3"}, {"name": "energy", "type": "double"}]}],
    "graphs": [{"name": "g", "agent": "A", "topology": "chain", "group": "n", "order": "energy"}],
    "behaviours": [
      {"name": "placeA", "agent": "A", "phase": "init", "writes": ["position", "energy"],
       "update": {"position": ["id", "0", "0"], "energy": "id * id"}},
      {"name": "placeB", "agent": "B", "phase": "init", "writes": ["position", "energy"],
       "update": {"position": ["2 * (id - 5)", "1", "0"], "energy": "100 * id"}},
      {"name": "look", "agent": "A", "writes": ["energy", "n", "s", "lo", "hi", "m", "up"], )j" +
         evaluation + R"j("neighbours": )j" + neighbours + R"j(, "update": )j" + update + "}]}";
}

TEST(NeighbourQueries, AggregatesOverAgentsWithinARadiusAndGraphNeighbours) {
  const std::string neighbours =
      R"j({"near": {"agent": "A", "radius": 1.5}, "prey": {"graph": "g"}, "far": {"agent": "B", "radius": 2.5}})j";
  const std::string update = R"j({"n": "count(near)", "s": "sum(near.energy)", "lo": "min(near.energy)",
      "hi": "max(near.energy)", "m": "mean(near.position.x) + 10 * count(far) + sum(far.energy) / 100",
      "up": "sum(prey.energy)", "energy": "energy + sum(near.energy)"})j";
  for (std::string evaluation : {"", R"j("evaluation": "per_agent", )j"})
    for (int threads : {1, 2}) {
      Simulation sim(load(lineModel(neighbours, update, evaluation)), {.seed = 1, .threads = threads});
      sim.step();
      const AgentPopulation& a = sim.population("A");
      const double e[5] = {0, 1, 4, 9, 16};
      for (std::size_t i = 0; i < 5; ++i) {
        const bool left = i > 0, right = i < 4;
        double sum = (left ? e[i - 1] : 0) + (right ? e[i + 1] : 0);
        EXPECT_EQ(a.column<std::int32_t>("n")[i], int(left) + int(right)) << i;
        EXPECT_EQ(a.column<double>("s")[i], sum) << i;
        EXPECT_EQ(a.column<double>("lo")[i], left ? e[i - 1] : e[i + 1]) << i;
        EXPECT_EQ(a.column<double>("hi")[i], right ? e[i + 1] : e[i - 1]) << i;
        // Agents of B (ids 5, 6) at (0, 1, 0) and (2, 1, 0): within 2.5 of agents 0..2 (B 5)
        // and of 0..4 (B 6: agents 0 and 4 are sqrt(5) away).
        double mean = ((left ? i - 1.0 : 0.0) + (right ? i + 1.0 : 0.0)) / (int(left) + int(right));
        int farCount = (i <= 2 ? 1 : 0) + 1;
        double farEnergy = (i <= 2 ? 500.0 : 0.0) + 600.0;
        EXPECT_EQ(a.column<double>("m")[i], mean + 10 * farCount + farEnergy / 100) << i;
        EXPECT_EQ(a.column<double>("up")[i], left ? e[i - 1] : 0.0) << i;
        EXPECT_EQ(a.column<double>("energy")[i], e[i] + sum) << i;  // read before anyone wrote
      }
    }
}

TEST(NeighbourQueries, DeclarationErrorsNameTheirPath) {
  auto err = [](const std::string& neighbours, const std::string& update = R"j({"n": "count(near)"})j") {
    return errorOf(lineModel(neighbours, update, ""));
  };
  EXPECT_EQ(err(R"j({"near": {"agent": "C", "radius": 1}})j"),
            "m.json: behaviours[2].neighbours.near.agent: unknown agent type 'C'");
  EXPECT_EQ(err(R"j({"near": {"agent": "A", "radius": -1}})j"),
            "m.json: behaviours[2].neighbours.near.radius: expected a number > 0, got -1");
  EXPECT_EQ(
      err(R"j({"near": {"agent": "A", "radius": 1, "period": [1, 0, 0]}})j"),
      "m.json: behaviours[2].neighbours.near.period: a period is 0 (open) or at least twice the radius");
  EXPECT_EQ(
      err(R"j({"near": {"agent": "A", "radius": 1, "radus": 2}})j"),
      "m.json: behaviours[2].neighbours.near.radus: unknown key (nothing reads it; check the spelling)");
  EXPECT_EQ(
      err(R"j({"g": {"agent": "A", "radius": 1}})j"),
      "m.json: behaviours[2].neighbours.g: 'g' is already a name (a message graph, variable or parameter)");
  EXPECT_EQ(err(R"j({"near": {"graph": "h"}})j"),
            "m.json: behaviours[2].neighbours.near.graph: unknown message graph 'h'");
  std::string init =
      lineModel(R"j({"near": {"graph": "g"}})j", R"j({"n": "count(near)"})j", R"j("phase": "init", )j");
  EXPECT_EQ(
      errorOf(init),
      "m.json: behaviours[2].neighbours.near.graph: behaviour 'look' of agent 'A': an init behaviour cannot "
      "take its neighbours on a graph (graphs are built after the init behaviours)");
  EXPECT_EQ(
      err(R"j({"near": {"agent": "A", "radius": 1}})j", R"j({"s": "sum(near.enrgy)"})j"),
      "m.json: behaviours[2].update.s: neighbours 'near' are agents of type 'A', which have no variable "
      "'enrgy' at column 1");
  EXPECT_EQ(
      err(R"j({"near": {"agent": "A", "radius": 1}})j", R"j({"s": "count(near.energy)"})j"),
      "m.json: behaviours[2].update.s: count takes a neighbour set, not a variable: count(near) at column 1");
}

}  // namespace
}  // namespace framework
