#include "framework/examples/sir/sir_behaviours.h"

#include "framework/sim/agent_context.h"
#include "framework/sim/behaviour_setup.h"

namespace framework::examples {

namespace {

// Init: uniform position in a cube of side `extent`; infectious with probability `seed_fraction`.
AgentFunction place(BehaviourSetup& s) {
  json::Node p = s.parameters();
  float extent = static_cast<float>(p.at("extent").positive());
  double seedFraction = p.at("seed_fraction").numberInRange(0, 1, "a fraction");
  auto position = s.write<Vec3>("position");
  auto state = s.write<std::int32_t>("state");
  return [=](AgentContext& a) {
    CounterRng rng = a.random();
    float x = rng.nextFloat() * extent, y = rng.nextFloat() * extent, z = rng.nextFloat() * extent;
    a.set(position, Vec3(x, y, z));
    a.set(state, rng.nextDouble() < seedFraction ? std::int32_t{kInfectious} : std::int32_t{kSusceptible});
  };
}

// Infectious agents tell their contacts; the message carries the dose and who sent it.
AgentFunction shed(BehaviourSetup& s) {
  json::Node p = s.parameters();
  float dose = static_cast<float>(p.at("dose").numberInRange(0, 1, "a dose"));
  std::string graph = p.at("graph").string();
  auto state = s.read<std::int32_t>("state");
  auto out = s.output(graph);
  auto doseField = s.field<float>(out, "dose");
  return [=](AgentContext& a) {
    if (a.get(state) == kInfectious) a.send(out).set(doseField, dose);
  };
}

// A susceptible agent is infected by each message with probability beta * dose.
AgentFunction catchDisease(BehaviourSetup& s) {
  json::Node p = s.parameters();
  double beta = p.at("beta").numberInRange(0, 1, "a probability");
  std::string graph = p.at("graph").string();
  auto state = s.write<std::int32_t>("state");
  auto days = s.write<std::int32_t>("days_infected");
  auto infectedBy = s.write<std::int64_t>("infected_by");
  auto infectedAt = s.write<std::int32_t>("infected_at");
  auto in = s.input(graph);
  auto doseField = s.field<float>(in, "dose");
  return [=](AgentContext& a) {
    if (a.get(state) != kSusceptible) return;
    CounterRng rng = a.random();
    for (const MessageView& m : a.inbox(in)) {
      if (rng.nextDouble() < beta * m.get(doseField)) {
        a.set(state, std::int32_t{kInfectious});
        a.set(days, std::int32_t{0});
        a.set(infectedBy, static_cast<std::int64_t>(m.sender().value()));
        a.set(infectedAt, static_cast<std::int32_t>(a.step()));
        return;
      }
    }
  };
}

// Recovery after `days` steps, or earlier with probability gamma per step.
AgentFunction recover(BehaviourSetup& s) {
  json::Node p = s.parameters();
  auto maxDays = static_cast<std::int32_t>(p.at("days").integerInRange(1, 100000));
  double gamma = p.at("gamma").numberInRange(0, 1, "a probability");
  auto state = s.write<std::int32_t>("state");
  auto days = s.write<std::int32_t>("days_infected");
  return [=](AgentContext& a) {
    if (a.get(state) != kInfectious) return;
    std::int32_t d = a.get(days) + 1;
    a.set(days, d);
    if (d >= maxDays || a.random().nextDouble() < gamma) a.set(state, std::int32_t{kRecovered});
  };
}

}  // namespace

void registerSirBehaviours(BehaviourRegistry& registry) {
  registry.add("sir.place", place);
  registry.add("sir.shed", shed);
  registry.add("sir.catch", catchDisease);
  registry.add("sir.recover", recover);
}

}  // namespace framework::examples
