#include "framework/sim/behaviour_setup.h"

#include <algorithm>

namespace framework {

BehaviourSetup::BehaviourSetup(const ModelDescription& model, const BehaviourDescription& behaviour)
    : model_(&model),
      behaviour_(&behaviour),
      agent_(&model.agent(behaviour.agentType())),
      parameters_(json::Document::fromValue(behaviour.parameters(), behaviour.parameterOrigin().file,
                                            behaviour.parameterOrigin().path.empty()
                                                ? "behaviour '" + behaviour.name() + "'.parameters"
                                                : behaviour.parameterOrigin().path)) {}

void BehaviourSetup::fail(const std::string& message) const {
  throw ModelError("behaviour '" + behaviour_->name() + "' of agent '" + agent_->name() + "': " + message);
}

SensorKindRef BehaviourSetup::readSensors(const std::string& kind) const {
  if (!behaviour_->canReadSensors(kind)) fail("reads sensor kind '" + kind + "' without declaring it");
  return {static_cast<std::uint16_t>(agent_->sensorKindIndex(kind)), false};
}

SensorKindRef BehaviourSetup::writeSensors(const std::string& kind) const {
  if (!behaviour_->canWriteSensors(kind)) fail("writes sensor kind '" + kind + "' without declaring it");
  return {static_cast<std::uint16_t>(agent_->sensorKindIndex(kind)), true};
}

MessageInput BehaviourSetup::input(const std::string& graph) const {
  const auto& in = behaviour_->inputs();
  if (std::find(in.begin(), in.end(), graph) == in.end())
    fail("receives from message graph '" + graph + "' without declaring it as an input");
  return {model_->graphIndex(graph)};
}

MessageOutput BehaviourSetup::output(const std::string& graph) const {
  const auto& out = behaviour_->outputs();
  if (std::find(out.begin(), out.end(), graph) == out.end())
    fail("sends on message graph '" + graph + "' without declaring it as an output");
  return {model_->graphIndex(graph)};
}

BirthType BehaviourSetup::birth(const std::string& agentType) const {
  const auto& b = behaviour_->birthTypes();
  if (std::find(b.begin(), b.end(), agentType) == b.end())
    fail("gives birth to agent type '" + agentType + "' without declaring it");
  return {model_->agentIndex(agentType)};
}

}  // namespace framework
