#pragma once
// A second, non-lighting model that proves the runtime general: an SIR epidemic on a kNN
// contact network. People are placed at random (init), infectious people send a message to
// their contacts every step, a susceptible person catches the disease from each message with
// probability beta, and an infectious person recovers after `days` steps or with probability
// gamma per step. The model itself (variables, graph, wiring, parameters) is in
// framework/examples/sir.json; this file only registers the functions it binds by name.

#include "framework/model/behaviour_registry.h"

namespace framework::examples {

enum SirState : std::int32_t { kSusceptible = 0, kInfectious = 1, kRecovered = 2 };

// Registers "sir.place", "sir.shed", "sir.catch" and "sir.recover".
void registerSirBehaviours(BehaviourRegistry& registry);

}  // namespace framework::examples
