#pragma once
// The model's environment (FLAME GPU 2's): model-wide values every behaviour may read, declared
// before the run. Properties are typed values with defaults (radii, counts, seeds of a domain
// computation), set from C++ on the Simulation before or between steps. Objects are opaque
// domain data (a scene, a spatial index) that only C++ can set and that behaviours read with
// a checked type; the model declares their names so that a behaviour can be bound to them
// before they exist.

#include <string>
#include <vector>

#include "framework/model/agent_description.h"

namespace framework {

class EnvironmentDescription {
 public:
  template <typename T>
  EnvironmentDescription& newProperty(const std::string& name, T initial = T{}) {
    return newProperty(name, ValueTypeOf<T>::value, Value(initial));
  }
  EnvironmentDescription& newProperty(const std::string& name, ValueType type, Value initial);
  EnvironmentDescription& newObject(const std::string& name);

  const std::vector<VariableDescription>& properties() const { return properties_; }
  const std::vector<std::string>& objects() const { return objects_; }
  int propertyIndex(const std::string& name) const;  // -1 when absent
  int objectIndex(const std::string& name) const;    // -1 when absent

 private:
  [[noreturn]] void fail(const std::string& message) const;
  void requireNewName(const std::string& name) const;

  std::vector<VariableDescription> properties_;
  std::vector<std::string> objects_;
};

}  // namespace framework
