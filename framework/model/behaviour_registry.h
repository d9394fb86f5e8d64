#pragma once
// Behaviour functions are C++ code; models (C++ or JSON) bind them by name. A registry entry is
// a factory: given the behaviour's declaration and parameters (a BehaviourSetup), it checks and
// reads the parameters, resolves typed handles to the variables, sensors and messages it
// declared, and returns the per-agent function the scheduler runs. So one compiled function
// serves many behaviours wired differently in a model file.

#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace framework {

class AgentContext;
class BehaviourSetup;

using AgentFunction = std::function<void(AgentContext&)>;
using BehaviourFactory = std::function<AgentFunction(BehaviourSetup&)>;
// Optional, beside the per-agent function: the same behaviour over many agents at once. The
// context is unbound; `agents` are the live agents' indices, ascending. A factory offers one
// through BehaviourSetup::setBlockFunction; the scheduler then calls it instead of the
// per-agent function, and it must have the same effects (the expression behaviours use it to
// evaluate each expression over a column of agents).
using BlockFunction = std::function<void(AgentContext&, std::span<const std::uint32_t> agents)>;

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
