#pragma once
// An agent type: typed variables with defaults, the sensor kinds its agents may carry, which
// vec3 variable is its position, and how many agents of it a run starts with.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "framework/model/model_error.h"
#include "framework/model/value_type.h"

namespace framework {

class ModelDescription;
class BehaviourDescription;

struct VariableDescription {
  std::string name;
  ValueType type;
  Value initial;  // holds a value of `type`
};

// A field a sensor kind declares: its name, type and, optionally, the default a new sensor
// takes (else the zero of the type).
struct SensorFieldDeclaration {
  std::string name;
  ValueType type = ValueType::Float;
  std::optional<Value> initial = std::nullopt;
};

// A sensor kind ("irradiance", "penumbra", "temperature"): an agent carries any number of
// sensors of each kind it declares; each sensor has an owner, a position and the kind's typed
// fields (as a message graph's messages do). A kind that declares no field has one, `value`
// (float, default 0), which is what every sensor held before fields existed. Parameters are
// free-form data for the domain (e.g. a median value), kept with the model.
struct SensorKindDescription {
  std::string name;
  std::vector<VariableDescription> fields;  // never empty
  nlohmann::json parameters = nlohmann::json::object();
};

// Checks a sensor kind's field list (names, reserved names, duplicates, default types) and
// returns it with every default filled in; throws ModelError "agent 'A': sensor kind 'k': ...".
std::vector<VariableDescription> checkSensorFields(const std::string& agent, const std::string& kind,
                                                   const std::vector<SensorFieldDeclaration>& fields);

class AgentDescription {
 public:
  AgentDescription(ModelDescription* model, std::string name);

  const std::string& name() const { return name_; }

  template <typename T>
  AgentDescription& newVariable(const std::string& name, T initial = T{}) {
    return newVariable(name, ValueTypeOf<T>::value, Value(initial));
  }
  // `initial` must hold a value of `type`.
  AgentDescription& newVariable(const std::string& name, ValueType type, Value initial);
  // Field names must be identifiers other than the sensor's own `kind`, `position`, `owner`.
  AgentDescription& newSensorKind(const std::string& kind, std::vector<SensorFieldDeclaration> fields = {},
                                  nlohmann::json parameters = nlohmann::json::object());
  AgentDescription& setPositionVariable(const std::string& name);  // a vec3 variable
  AgentDescription& setInitialCount(std::size_t count);

  // Declares a behaviour of this agent type (forwards to the model, see BehaviourDescription).
  BehaviourDescription& newBehaviour(const std::string& name, const std::string& function);

  const std::vector<VariableDescription>& variables() const { return variables_; }
  const VariableDescription* findVariable(const std::string& name) const;
  int variableIndex(const std::string& name) const;  // -1 when absent
  const std::vector<SensorKindDescription>& sensorKinds() const { return sensorKinds_; }
  int sensorKindIndex(const std::string& kind) const;  // -1 when absent
  // The position variable: the one set, else a vec3 variable named "position", else "".
  std::string positionVariable() const;
  std::size_t initialCount() const { return initialCount_; }

 private:
  friend class ModelDescription;
  [[noreturn]] void fail(const std::string& message) const;

  ModelDescription* model_;
  std::string name_;
  std::vector<VariableDescription> variables_;
  std::vector<SensorKindDescription> sensorKinds_;
  std::string position_;
  std::size_t initialCount_ = 0;
};

}  // namespace framework
