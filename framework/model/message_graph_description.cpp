#include "framework/model/message_graph_description.h"

#include "framework/model/model_error.h"

namespace framework {

MessageGraphDescription::MessageGraphDescription(std::string name, std::string agentType,
                                                 GraphTopology topology)
    : name_(std::move(name)), agentType_(std::move(agentType)), topology_(topology) {
  // A chain (light path, supply chain) runs one way by default; a proximity network is mutual.
  directed_ = topology != GraphTopology::Knn && topology != GraphTopology::Radius;
}

void MessageGraphDescription::fail(const std::string& message) const {
  throw ModelError("message graph '" + name_ + "': " + message);
}

MessageGraphDescription& MessageGraphDescription::setDirected(bool directed) {
  if (!directed && betweenTypes())
    fail("a graph from agent '" + agentType_ + "' to agent '" + receiverType_ +
         "' carries messages one way (declare the other way as a second graph)");
  directed_ = directed;
  return *this;
}

MessageGraphDescription& MessageGraphDescription::setRebuild(GraphRebuild rebuild) {
  if (topology_ == GraphTopology::Custom && rebuild == GraphRebuild::EveryStep)
    fail("a custom graph cannot be rebuilt every step (its edges come from the user)");
  rebuild_ = rebuild;
  return *this;
}

MessageGraphDescription& MessageGraphDescription::setDelivery(MessageDelivery delivery) {
  delivery_ = delivery;
  return *this;
}

MessageGraphDescription& MessageGraphDescription::newField(const std::string& name, ValueType type,
                                                           Value initial) {
  if (name.empty()) fail("empty field name");
  if (fieldIndex(name) >= 0) fail("duplicate message field '" + name + "'");
  if (typeOf(initial) != type)
    fail("field '" + name + "' is declared " + std::string(typeName(type)) + " but its default is " +
         std::string(typeName(typeOf(initial))));
  fields_.push_back({name, type, initial});
  return *this;
}

int MessageGraphDescription::fieldIndex(const std::string& name) const {
  for (std::size_t i = 0; i < fields_.size(); ++i)
    if (fields_[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string_view topologyName(GraphTopology t) {
  switch (t) {
    case GraphTopology::Knn:
      return "knn";
    case GraphTopology::Chain:
      return "chain";
    case GraphTopology::Custom:
      return "custom";
    case GraphTopology::Radius:
      return "radius";
  }
  return "?";
}

}  // namespace framework
