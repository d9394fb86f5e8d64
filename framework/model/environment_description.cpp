#include "framework/model/environment_description.h"

#include <cctype>

namespace framework {

void EnvironmentDescription::fail(const std::string& message) const {
  throw ModelError("environment: " + message);
}

void EnvironmentDescription::requireNewName(const std::string& name) const {
  bool identifier = !name.empty() && !std::isdigit(static_cast<unsigned char>(name[0]));
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.')) identifier = false;
  if (!identifier) fail("invalid name '" + name + "'");
  if (propertyIndex(name) >= 0) fail("duplicate property '" + name + "'");
  if (objectIndex(name) >= 0) fail("duplicate object '" + name + "'");
}

EnvironmentDescription& EnvironmentDescription::newProperty(const std::string& name, ValueType type,
                                                            Value initial) {
  requireNewName(name);
  if (typeOf(initial) != type)
    fail("property '" + name + "' is declared " + std::string(typeName(type)) + " but its default is " +
         std::string(typeName(typeOf(initial))));
  properties_.push_back({name, type, initial});
  return *this;
}

EnvironmentDescription& EnvironmentDescription::newObject(const std::string& name) {
  requireNewName(name);
  objects_.push_back(name);
  return *this;
}

int EnvironmentDescription::propertyIndex(const std::string& name) const {
  for (std::size_t i = 0; i < properties_.size(); ++i)
    if (properties_[i].name == name) return static_cast<int>(i);
  return -1;
}

int EnvironmentDescription::objectIndex(const std::string& name) const {
  for (std::size_t i = 0; i < objects_.size(); ++i)
    if (objects_[i] == name) return static_cast<int>(i);
  return -1;
}

}  // namespace framework
