#pragma once
// Binding one declared behaviour to its registered function: resolve what it may touch, call
// the factory (which reads and checks the parameters and issues handles) and reject unread
// parameters. Used by Simulation and by the model file loader (to report errors at load time).

#include "framework/model/model_description.h"
#include "framework/sim/step_scratch.h"

namespace framework {

// Throws ModelError (or json::InputError for a bad parameter) naming the behaviour.
BoundBehaviour bindBehaviour(const ModelDescription& model, const BehaviourDescription& d);

}  // namespace framework
