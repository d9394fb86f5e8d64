#include "framework/sim/behaviour_binding.h"

#include "framework/sim/behaviour_setup.h"

namespace framework {

BoundBehaviour bindBehaviour(const ModelDescription& model, const BehaviourDescription& d) {
  BoundBehaviour b;
  b.description = &d;
  b.agentType = model.agentIndex(d.agentType());
  b.rank = static_cast<std::uint32_t>(model.behaviourIndex(d.name()));
  const AgentDescription& agent = model.agents()[b.agentType];
  for (const auto& v : agent.variables())
    if (d.canRead(v.name))
      b.variables.push_back({v.name, agent.variableIndex(v.name), v.type, d.canWrite(v.name)});
  for (const auto& g : d.inputs()) b.inputs.push_back(model.graphIndex(g));
  for (const auto& g : d.outputs()) b.outputs.push_back(model.graphIndex(g));
  for (const auto& t : d.birthTypes()) b.births.push_back(model.agentIndex(t));
  BehaviourSetup setup(model, d);
  b.function = model.registry().factory(d.function())(setup);
  if (!b.function)
    throw ModelError("behaviour '" + d.name() + "' of agent '" + d.agentType() + "': function '" +
                     d.function() + "' returned no agent function");
  b.block = setup.takeBlockFunction();
  b.prepare = setup.takePrepareFunction();
  setup.requireAllParametersRead();  // an unused parameter is a typo until proven otherwise
  return b;
}

}  // namespace framework
