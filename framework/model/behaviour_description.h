#pragma once
// A behaviour: a named C++ function (looked up in the model's BehaviourRegistry) bound to one
// agent type with its parameters, and the declaration of everything it touches: the variables
// it reads and writes, the sensor kinds it reads and writes, the message graphs it receives
// from and sends on, the agent types it gives birth to, whether its agents may die, and the
// behaviours that must run before it. The runtime enforces the declaration: an undeclared
// access is refused when the function is bound, so the declaration is the truth.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace framework {

class ModelDescription;

// Init behaviours run once over the initial population, before the first step (placing agents,
// drawing initial states); step behaviours run every step, in layer order.
enum class BehaviourPhase { Init, Step };

// Where a behaviour's parameters came from, so that a bad parameter names its JSON path.
struct ParameterOrigin {
  std::string file;  // model file, or "<c++>" for the builder API
  std::string path;  // JSON path of the parameters object, e.g. "behaviours[2].parameters"
};

class BehaviourDescription {
 public:
  BehaviourDescription(ModelDescription* model, std::string agentType, std::string name,
                       std::string function);

  const std::string& name() const { return name_; }
  const std::string& agentType() const { return agentType_; }
  const std::string& function() const { return function_; }

  BehaviourDescription& setParameters(nlohmann::json parameters, ParameterOrigin origin = {});
  BehaviourDescription& setPhase(BehaviourPhase phase);
  BehaviourDescription& reads(const std::string& variable);
  BehaviourDescription& writes(const std::string& variable);  // a written variable is also read
  BehaviourDescription& readsSensors(const std::string& kind);
  BehaviourDescription& writesSensors(const std::string& kind);
  BehaviourDescription& messageInput(const std::string& graph);
  BehaviourDescription& messageOutput(const std::string& graph);
  BehaviourDescription& births(const std::string& agentType);
  BehaviourDescription& allowDeath(bool allow = true);
  BehaviourDescription& dependsOn(const std::string& behaviour);

  const nlohmann::json& parameters() const { return parameters_; }
  const ParameterOrigin& parameterOrigin() const { return origin_; }
  BehaviourPhase phase() const { return phase_; }
  const std::vector<std::string>& readVariables() const { return reads_; }
  const std::vector<std::string>& writtenVariables() const { return writes_; }
  const std::vector<std::string>& readSensorKinds() const { return readsSensors_; }
  const std::vector<std::string>& writtenSensorKinds() const { return writesSensors_; }
  const std::vector<std::string>& inputs() const { return inputs_; }
  const std::vector<std::string>& outputs() const { return outputs_; }
  const std::vector<std::string>& birthTypes() const { return births_; }
  bool deathAllowed() const { return allowDeath_; }
  const std::vector<std::string>& dependencies() const { return dependsOn_; }

  bool canRead(const std::string& variable) const;
  bool canWrite(const std::string& variable) const;
  bool canReadSensors(const std::string& kind) const;
  bool canWriteSensors(const std::string& kind) const;

 private:
  friend class ModelDescription;
  [[noreturn]] void fail(const std::string& message) const;
  void requireVariable(const std::string& variable, const char* verb) const;
  void requireSensorKind(const std::string& kind, const char* verb) const;
  void requireGraph(const std::string& graph, const char* verb) const;

  ModelDescription* model_;
  std::string agentType_, name_, function_;
  nlohmann::json parameters_ = nlohmann::json::object();
  ParameterOrigin origin_{"<c++>", ""};
  BehaviourPhase phase_ = BehaviourPhase::Step;
  std::vector<std::string> reads_, writes_, readsSensors_, writesSensors_, inputs_, outputs_, births_,
      dependsOn_;
  bool allowDeath_ = false;
};

}  // namespace framework
