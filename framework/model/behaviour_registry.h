#pragma once
// Behaviour functions are C++ code; models (C++ or JSON) bind them by name. A registry entry is
// a factory: given the behaviour's declaration and parameters (a BehaviourSetup), it checks and
// reads the parameters, resolves typed handles to the variables, sensors and messages it
// declared, and returns the per-agent function the scheduler runs. So one compiled function
// serves many behaviours wired differently in a model file.

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace framework {

class AgentContext;
class BehaviourSetup;

using AgentFunction = std::function<void(AgentContext&)>;
using BehaviourFactory = std::function<AgentFunction(BehaviourSetup&)>;

class BehaviourRegistry {
 public:
  // Registers a factory; registering a name twice is an error (ModelError).
  BehaviourRegistry& add(const std::string& name, BehaviourFactory factory);
  // Registers a function that takes no parameters and needs no setup.
  BehaviourRegistry& addSimple(const std::string& name, AgentFunction function);
  // Adds every entry of `other` (names must not clash).
  BehaviourRegistry& merge(const BehaviourRegistry& other);

  bool contains(const std::string& name) const { return factories_.count(name) != 0; }
  const BehaviourFactory& factory(const std::string& name) const;  // throws ModelError
  std::vector<std::string> names() const;                          // sorted
  std::string namesText() const;                                   // "a, b, c"

 private:
  std::map<std::string, BehaviourFactory> factories_;
};

}  // namespace framework
