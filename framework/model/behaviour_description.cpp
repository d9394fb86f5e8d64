#include "framework/model/behaviour_description.h"

#include <algorithm>
#include <string_view>

#include "framework/model/model_description.h"

namespace framework {

namespace {
bool contains(const std::vector<std::string>& list, const std::string& s) {
  return std::find(list.begin(), list.end(), s) != list.end();
}
}  // namespace

BehaviourDescription::BehaviourDescription(ModelDescription* model, std::string agentType, std::string name,
                                           std::string function)
    : model_(model),
      agentType_(std::move(agentType)),
      name_(std::move(name)),
      function_(std::move(function)) {}

void BehaviourDescription::fail(const std::string& message) const {
  throw ModelError("behaviour '" + name_ + "' of agent '" + agentType_ + "': " + message);
}

void BehaviourDescription::requireVariable(const std::string& variable, const char* verb) const {
  if (!model_->agent(agentType_).findVariable(variable))
    fail(std::string(verb) + " unknown variable '" + variable + "'");
}

void BehaviourDescription::requireSensorKind(const std::string& kind, const char* verb) const {
  if (model_->agent(agentType_).sensorKindIndex(kind) < 0)
    fail(std::string(verb) + " unknown sensor kind '" + kind + "'");
}

void BehaviourDescription::requireGraph(const std::string& graph, const char* verb) const {
  const MessageGraphDescription* g = model_->findGraph(graph);
  if (!g) fail(std::string(verb) + " unbound message graph '" + graph + "' (no such graph)");
  // Senders are of the graph's agent type, receivers of its receiver type (the same type unless
  // the graph connects two).
  const std::string& end = std::string_view(verb) == "sends on" ? g->agentType() : g->receiverType();
  if (end != agentType_) {
    if (!g->betweenTypes())
      fail(std::string(verb) + " message graph '" + graph + "', which connects agents of type '" +
           g->agentType() + "'");
    fail(std::string(verb) + " message graph '" + graph + "', which carries messages from agents of type '" +
         g->agentType() + "' to agents of type '" + g->receiverType() + "'");
  }
}

BehaviourDescription& BehaviourDescription::setParameters(nlohmann::json parameters, ParameterOrigin origin) {
  if (!parameters.is_object()) fail("parameters must be a JSON object");
  parameters_ = std::move(parameters);
  if (origin.file.empty()) origin.file = "<c++>";
  origin_ = std::move(origin);
  return *this;
}

BehaviourDescription& BehaviourDescription::setPhase(BehaviourPhase phase) {
  if (phase == BehaviourPhase::Init && (!dependsOn_.empty() || !inputs_.empty() || !outputs_.empty()))
    fail("an init behaviour cannot have dependencies or messages");
  phase_ = phase;
  return *this;
}

BehaviourDescription& BehaviourDescription::reads(const std::string& variable) {
  requireVariable(variable, "reads");
  if (contains(reads_, variable)) fail("reads variable '" + variable + "' twice");
  reads_.push_back(variable);
  return *this;
}

BehaviourDescription& BehaviourDescription::writes(const std::string& variable) {
  requireVariable(variable, "writes");
  if (contains(writes_, variable)) fail("writes variable '" + variable + "' twice");
  writes_.push_back(variable);
  return *this;
}

BehaviourDescription& BehaviourDescription::readsSensors(const std::string& kind) {
  requireSensorKind(kind, "reads");
  if (contains(readsSensors_, kind)) fail("reads sensor kind '" + kind + "' twice");
  readsSensors_.push_back(kind);
  return *this;
}

BehaviourDescription& BehaviourDescription::writesSensors(const std::string& kind) {
  requireSensorKind(kind, "writes");
  if (contains(writesSensors_, kind)) fail("writes sensor kind '" + kind + "' twice");
  writesSensors_.push_back(kind);
  return *this;
}

BehaviourDescription& BehaviourDescription::messageInput(const std::string& graph) {
  if (phase_ == BehaviourPhase::Init) fail("an init behaviour cannot receive messages");
  requireGraph(graph, "receives from");
  if (contains(inputs_, graph)) fail("receives from message graph '" + graph + "' twice");
  inputs_.push_back(graph);
  return *this;
}

BehaviourDescription& BehaviourDescription::messageOutput(const std::string& graph) {
  if (phase_ == BehaviourPhase::Init) fail("an init behaviour cannot send messages");
  requireGraph(graph, "sends on");
  if (contains(outputs_, graph)) fail("sends on message graph '" + graph + "' twice");
  outputs_.push_back(graph);
  return *this;
}

BehaviourDescription& BehaviourDescription::births(const std::string& agentType) {
  if (!model_->findAgent(agentType)) fail("gives birth to unknown agent type '" + agentType + "'");
  if (!contains(births_, agentType)) births_.push_back(agentType);
  return *this;
}

BehaviourDescription& BehaviourDescription::allowDeath(bool allow) {
  allowDeath_ = allow;
  return *this;
}

BehaviourDescription& BehaviourDescription::dependsOn(const std::string& behaviour) {
  if (phase_ == BehaviourPhase::Init) fail("an init behaviour cannot have dependencies");
  if (behaviour == name_) fail("depends on itself");
  const BehaviourDescription* other = model_->findBehaviour(behaviour);
  if (!other) fail("depends on unknown behaviour '" + behaviour + "'");
  if (other->phase() != BehaviourPhase::Step)
    fail("depends on init behaviour '" + behaviour + "' (init behaviours always run first)");
  if (contains(dependsOn_, behaviour)) return *this;
  dependsOn_.push_back(behaviour);
  // A cycle can only close when an edge is added, so checking here catches it at once.
  std::vector<std::string> cycle = model_->findDependencyCycle();
  if (!cycle.empty()) {
    dependsOn_.pop_back();
    std::string text;
    for (const auto& n : cycle) text += (text.empty() ? "" : " -> ") + n;
    fail("dependency cycle: " + text);
  }
  return *this;
}

bool BehaviourDescription::canRead(const std::string& v) const {
  return contains(reads_, v) || contains(writes_, v);
}
bool BehaviourDescription::canWrite(const std::string& v) const { return contains(writes_, v); }
bool BehaviourDescription::canReadSensors(const std::string& k) const {
  return contains(readsSensors_, k) || contains(writesSensors_, k);
}
bool BehaviourDescription::canWriteSensors(const std::string& k) const { return contains(writesSensors_, k); }

}  // namespace framework
