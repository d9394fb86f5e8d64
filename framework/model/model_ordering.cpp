// The whole-model checks: execution order (layers or dependencies), cycles, message graphs that
// are received from but never sent on, and conflicting accesses within one layer.
#include <algorithm>
#include <functional>
#include <map>
#include <string>

#include "framework/model/model_description.h"

namespace framework {

std::vector<std::string> ModelDescription::findDependencyCycle() const {
  // Depth-first search with colours; the grey stack is the current path, so meeting a grey
  // behaviour again closes a cycle whose members are on the stack.
  std::map<std::string, int> colour;  // 0 white, 1 grey, 2 black
  std::vector<std::string> stack, cycle;
  std::function<bool(const BehaviourDescription&)> visit = [&](const BehaviourDescription& b) {
    colour[b.name()] = 1;
    stack.push_back(b.name());
    for (const auto& dep : b.dependencies()) {
      const BehaviourDescription* d = findBehaviour(dep);
      if (!d) continue;
      int c = colour[dep];
      if (c == 1) {
        auto from = std::find(stack.begin(), stack.end(), dep);
        cycle.assign(from, stack.end());
        cycle.push_back(dep);
        return true;
      }
      if (c == 0 && visit(*d)) return true;
    }
    stack.pop_back();
    colour[b.name()] = 2;
    return false;
  };
  for (const auto& b : behaviours_)
    if (colour[b.name()] == 0 && visit(b)) {
      // Report the cycle in the direction of execution: "a -> b" means a runs before b.
      std::reverse(cycle.begin(), cycle.end());
      return cycle;
    }
  return {};
}

std::vector<std::vector<std::string>> ModelDescription::executionLayers() const {
  std::vector<std::vector<std::string>> layers;
  if (!layers_.empty()) {
    std::map<std::string, std::size_t> layerOf;
    for (std::size_t i = 0; i < layers_.size(); ++i)
      for (const auto& n : layers_[i]) layerOf[n] = i;
    for (const auto& b : behaviours_) {
      if (b.phase() != BehaviourPhase::Step) continue;
      auto it = layerOf.find(b.name());
      if (it == layerOf.end())
        throw ModelError("behaviour '" + b.name() + "' of agent '" + b.agentType() +
                         "': not in any layer (when layers are declared, every step behaviour "
                         "must be in one)");
      for (const auto& dep : b.dependencies())
        if (layerOf.at(dep) >= it->second)
          throw ModelError("behaviour '" + b.name() + "' of agent '" + b.agentType() + "': depends on '" +
                           dep + "', which is not in an earlier layer");
    }
    return layers_;
  }
  if (auto cycle = findDependencyCycle(); !cycle.empty()) {
    std::string text;
    for (const auto& n : cycle) text += (text.empty() ? "" : " -> ") + n;
    fail("dependency cycle: " + text);
  }
  // Longest-path depth: a behaviour runs one layer after its deepest dependency. Within a layer
  // behaviours keep their declaration order, so the order is a pure function of the model.
  std::map<std::string, std::size_t> depth;
  std::function<std::size_t(const BehaviourDescription&)> depthOf =
      [&](const BehaviourDescription& b) -> std::size_t {
    if (auto it = depth.find(b.name()); it != depth.end()) return it->second;
    std::size_t d = 0;
    for (const auto& dep : b.dependencies()) d = std::max(d, depthOf(*findBehaviour(dep)) + 1);
    depth[b.name()] = d;
    return d;
  };
  for (const auto& b : behaviours_) {
    if (b.phase() != BehaviourPhase::Step) continue;
    std::size_t d = depthOf(b);
    if (layers.size() <= d) layers.resize(d + 1);
    layers[d].push_back(b.name());
  }
  return layers;
}

void ModelDescription::validate() const {
  auto layers = executionLayers();

  for (const auto& g : graphs_) {
    const BehaviourDescription* receiver = nullptr;
    bool sent = false;
    for (const auto& b : behaviours_) {
      for (const auto& in : b.inputs())
        if (in == g.name() && !receiver) receiver = &b;
      for (const auto& out : b.outputs())
        if (out == g.name()) sent = true;
    }
    if (receiver && !sent)
      throw ModelError("behaviour '" + receiver->name() + "' of agent '" + receiver->agentType() +
                       "': receives from message graph '" + g.name() +
                       "', but no behaviour sends on it (unbound message)");
  }

  // Same-step delivery: a graph's messages are delivered once, after the last layer that sends
  // on it, so every step behaviour that receives from it must run in a later layer.
  std::map<std::string, std::size_t> layerOf;
  for (std::size_t i = 0; i < layers.size(); ++i)
    for (const auto& n : layers[i]) layerOf[n] = i;
  auto has = [](const std::vector<std::string>& list, const std::string& x) {
    return std::find(list.begin(), list.end(), x) != list.end();
  };
  for (const auto& g : graphs_) {
    if (g.delivery() != MessageDelivery::SameStep) continue;
    const BehaviourDescription* lastSender = nullptr;
    for (const auto& b : behaviours_)
      if (b.phase() == BehaviourPhase::Step && has(b.outputs(), g.name()) &&
          (!lastSender || layerOf.at(b.name()) > layerOf.at(lastSender->name())))
        lastSender = &b;
    if (!lastSender) continue;
    const std::size_t last = layerOf.at(lastSender->name());
    for (const auto& b : behaviours_)
      if (b.phase() == BehaviourPhase::Step && has(b.inputs(), g.name()) && layerOf.at(b.name()) <= last)
        throw ModelError("behaviour '" + b.name() + "' of agent '" + b.agentType() +
                         "': receives same-step messages on graph '" + g.name() + "' in layer " +
                         std::to_string(layerOf.at(b.name())) + ", not after layer " + std::to_string(last) +
                         " where '" + lastSender->name() + "' sends on it; order it after '" +
                         lastSender->name() + "' with dependsOn or layers");
  }

  // Two behaviours of one layer over the same agent type where one writes what the other
  // touches: their relative order would be a silent choice, so the model must state it.
  for (const auto& layer : layers)
    for (std::size_t i = 0; i < layer.size(); ++i)
      for (std::size_t j = i + 1; j < layer.size(); ++j) {
        const BehaviourDescription& a = *findBehaviour(layer[i]);
        const BehaviourDescription& b = *findBehaviour(layer[j]);
        if (a.agentType() != b.agentType()) continue;
        auto conflict = [&](const BehaviourDescription& w, const BehaviourDescription& r) {
          for (const auto& v : w.writtenVariables())
            if (r.canRead(v)) return "variable '" + v + "'";
          for (const auto& k : w.writtenSensorKinds())
            if (r.canReadSensors(k)) return "sensor kind '" + k + "'";
          return std::string();
        };
        std::string what = conflict(a, b);
        if (what.empty()) what = conflict(b, a);
        if (!what.empty())
          throw ModelError("behaviours '" + a.name() + "' and '" + b.name() +
                           "' run in the same layer over agent '" + a.agentType() + "' and both touch " +
                           what + ", one writing it; order them with dependsOn or layers");
      }
}

}  // namespace framework
