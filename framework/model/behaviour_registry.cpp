#include "framework/model/behaviour_registry.h"

#include "framework/model/model_error.h"

namespace framework {

BehaviourRegistry& BehaviourRegistry::add(const std::string& name, BehaviourFactory factory) {
  if (name.empty()) throw ModelError("behaviour registry: empty function name");
  if (!factory) throw ModelError("behaviour registry: function '" + name + "' is empty");
  if (!factories_.emplace(name, std::move(factory)).second)
    throw ModelError("behaviour registry: function '" + name + "' is registered twice");
  return *this;
}

BehaviourRegistry& BehaviourRegistry::addSimple(const std::string& name, AgentFunction function) {
  if (!function) throw ModelError("behaviour registry: function '" + name + "' is empty");
  return add(name, [function](BehaviourSetup&) { return function; });
}

BehaviourRegistry& BehaviourRegistry::merge(const BehaviourRegistry& other) {
  for (const auto& [name, factory] : other.factories_) add(name, factory);
  return *this;
}

const BehaviourFactory& BehaviourRegistry::factory(const std::string& name) const {
  auto it = factories_.find(name);
  if (it == factories_.end())
    throw ModelError("unknown behaviour function '" + name + "' (registered: " + namesText() + ")");
  return it->second;
}

std::vector<std::string> BehaviourRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& entry : factories_) out.push_back(entry.first);
  return out;
}

std::string BehaviourRegistry::namesText() const {
  std::string text;
  for (const auto& entry : factories_) text += (text.empty() ? "" : ", ") + entry.first;
  return text.empty() ? "none" : text;
}

}  // namespace framework
