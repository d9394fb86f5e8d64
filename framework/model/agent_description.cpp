#include "framework/model/agent_description.h"

#include <cctype>

#include "framework/model/model_description.h"

namespace framework {

namespace {
// Names become JSON keys, CSV columns and PLY properties: keep them to identifier characters.
bool isIdentifier(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.')) return false;
  return !std::isdigit(static_cast<unsigned char>(s[0]));
}
}  // namespace

std::vector<VariableDescription> checkSensorFields(const std::string& agent, const std::string& kind,
                                                   const std::vector<SensorFieldDeclaration>& fields) {
  auto fail = [&](const std::string& message) {
    throw ModelError("agent '" + agent + "': sensor kind '" + kind + "': " + message);
  };
  std::vector<VariableDescription> declared;
  for (const auto& f : fields) {
    if (!isIdentifier(f.name)) fail("invalid field name '" + f.name + "'");
    // Snapshots write a sensor as {kind, position, owner, fields...}: these names are taken.
    if (f.name == "kind" || f.name == "position" || f.name == "owner")
      fail("field name '" + f.name + "' is reserved for the sensor's own " + f.name);
    for (const auto& d : declared)
      if (d.name == f.name) fail("duplicate field '" + f.name + "'");
    Value initial = f.initial ? *f.initial : defaultValue(f.type);
    if (typeOf(initial) != f.type)
      fail("field '" + f.name + "' is declared " + std::string(typeName(f.type)) + " but its default is " +
           std::string(typeName(typeOf(initial))));
    declared.push_back({f.name, f.type, initial});
  }
  return declared;
}

AgentDescription::AgentDescription(ModelDescription* model, std::string name)
    : model_(model), name_(std::move(name)) {}

void AgentDescription::fail(const std::string& message) const {
  throw ModelError("agent '" + name_ + "': " + message);
}

AgentDescription& AgentDescription::newVariable(const std::string& name, ValueType type, Value initial) {
  if (!isIdentifier(name)) fail("invalid variable name '" + name + "'");
  if (name == "id") fail("variable name 'id' is reserved for the agent id");
  if (findVariable(name)) fail("duplicate variable '" + name + "'");
  if (typeOf(initial) != type)
    fail("variable '" + name + "' is declared " + std::string(typeName(type)) + " but its default is " +
         std::string(typeName(typeOf(initial))));
  variables_.push_back({name, type, initial});
  return *this;
}

AgentDescription& AgentDescription::newSensorKind(const std::string& kind,
                                                  std::vector<SensorFieldDeclaration> fields,
                                                  nlohmann::json parameters) {
  if (!isIdentifier(kind)) fail("invalid sensor kind name '" + kind + "'");
  if (sensorKindIndex(kind) >= 0) fail("duplicate sensor kind '" + kind + "'");
  if (sensorKinds_.size() >= 65535) fail("too many sensor kinds");
  if (fields.empty()) fields.push_back({"value", ValueType::Float, std::nullopt});
  std::vector<VariableDescription> declared = checkSensorFields(name_, kind, fields);
  sensorKinds_.push_back({kind, std::move(declared), std::move(parameters)});
  return *this;
}

AgentDescription& AgentDescription::setPositionVariable(const std::string& name) {
  const VariableDescription* v = findVariable(name);
  if (!v) fail("position variable '" + name + "' is not a variable of this agent");
  if (v->type != ValueType::Vec3)
    fail("position variable '" + name + "' must be vec3, not " + std::string(typeName(v->type)));
  position_ = name;
  return *this;
}

AgentDescription& AgentDescription::setInitialCount(std::size_t count) {
  initialCount_ = count;
  return *this;
}

BehaviourDescription& AgentDescription::newBehaviour(const std::string& name, const std::string& function) {
  return model_->newBehaviour(name_, name, function);
}

const VariableDescription* AgentDescription::findVariable(const std::string& name) const {
  for (const auto& v : variables_)
    if (v.name == name) return &v;
  return nullptr;
}

int AgentDescription::variableIndex(const std::string& name) const {
  for (std::size_t i = 0; i < variables_.size(); ++i)
    if (variables_[i].name == name) return static_cast<int>(i);
  return -1;
}

int AgentDescription::sensorKindIndex(const std::string& kind) const {
  for (std::size_t i = 0; i < sensorKinds_.size(); ++i)
    if (sensorKinds_[i].name == kind) return static_cast<int>(i);
  return -1;
}

std::string AgentDescription::positionVariable() const {
  if (!position_.empty()) return position_;
  const VariableDescription* v = findVariable("position");
  return v && v->type == ValueType::Vec3 ? "position" : "";
}

}  // namespace framework
