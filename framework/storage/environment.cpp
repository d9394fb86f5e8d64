#include "framework/storage/environment.h"

namespace framework {

Environment::Environment(const EnvironmentDescription& description)
    : description_(&description), objects_(description.objects().size()) {
  for (const auto& p : description.properties()) values_.push_back(p.initial);
}

int Environment::objectSlot(const std::string& name, const char* call) const {
  int i = description_->objectIndex(name);
  if (i < 0) failUndeclared("object", name, call);
  return i;
}

const Environment::Slot& Environment::checked(int index, const std::type_info& asked) const {
  const Slot& s = objects_[index];
  const std::string& name = description_->objects()[index];
  if (!s.pointer)
    throw std::logic_error("environment object '" + name +
                           "' is not set (set it with Simulation::environment().setObject before the step)");
  if (s.type != std::type_index(asked))
    throw std::invalid_argument("environment object '" + name + "' holds a " + s.typeName + ", not a " +
                                asked.name());
  return s;
}

void Environment::requireUnlocked(const char* call, const std::string& name) const {
  if (locked_)
    throw std::logic_error(std::string("Environment::") + call + "('" + name +
                           "') during a step: the environment changes only before or between steps");
}

void Environment::failUndeclared(const char* what, const std::string& name, const char* call) const {
  throw std::out_of_range(std::string("Environment::") + call + ": the model declares no environment " +
                          what + " '" + name + "'");
}

void Environment::failType(const std::string& name, ValueType declared, ValueType asked,
                           const char* call) const {
  throw std::invalid_argument(std::string("Environment::") + call + ": environment property '" + name +
                              "' is " + std::string(typeName(declared)) + ", not " +
                              std::string(typeName(asked)));
}

}  // namespace framework
