#pragma once
// A named message graph over the agents of one type, on Boost.Graph. The topology is kept as a
// list of edges between agent ids (stable through births and deaths); bind() turns it into a
// compressed_sparse_row_graph whose vertices are population indices, which is what message
// delivery walks. Undirected edges are listed once (from < to) and stored in both directions
// in the CSR graph, so every edge carries each message exactly once each way.

#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "framework/core/agent_id.h"
#include "framework/model/message_graph_description.h"

namespace framework {

struct GraphEdge {
  AgentId from, to;
  float weight = 1.0f;  // the distance for a kNN network, 1 otherwise
  bool operator==(const GraphEdge& o) const { return from == o.from && to == o.to; }
};

struct EdgeWeight {
  float weight = 1.0f;
};

class MessageGraph {
 public:
  using Csr = boost::compressed_sparse_row_graph<boost::bidirectionalS, boost::no_property, EdgeWeight,
                                                 boost::no_property, std::uint32_t, std::uint32_t>;

  explicit MessageGraph(const MessageGraphDescription& description);

  const MessageGraphDescription& description() const { return *description_; }
  const std::string& name() const { return description_->name(); }
  bool directed() const { return description_->directed(); }

  // Topology, by id. Self loops are refused; duplicates keep the first weight.
  void setEdges(std::vector<GraphEdge> edges);
  void addEdge(AgentId from, AgentId to, float weight = 1.0f);
  void clear();
  const std::vector<GraphEdge>& edges() const;  // sorted by (from, to), unique
  std::size_t edgeCount() const { return edges().size(); }
  bool dirty() const { return dirty_; }  // changed since the last bind()

  // Rebuilds the CSR graph over a population (ids ascending); edges touching an id that is
  // not in it are dropped from the topology (the agent died).
  void bind(std::span<const AgentId> populationIds);
  // A graph between two agent types binds to both populations: its vertices are the senders'
  // indices, then the receivers' (receiverBase() + index), and edges go from the first to the
  // second.
  void bind(std::span<const AgentId> senderIds, std::span<const AgentId> receiverIds);
  std::uint32_t receiverBase() const { return receiverBase_; }
  std::size_t senderCount() const { return senderCount_; }
  std::size_t receiverCount() const { return boundIds_.size() - receiverBase_; }
  const Csr& csr() const { return csr_; }
  std::size_t vertexCount() const { return boost::num_vertices(csr_); }

  // Bytes allocated (capacities): the edge list, the ids it was bound to, and the Boost CSR
  // graph's arrays (forward row starts, targets and weights; the backward row starts, sources
  // and forward-edge indices that make it bidirectional).
  std::size_t bytes() const;

  // Agents whose messages reach `id` / that `id`'s messages reach, ascending; needs bind().
  std::vector<AgentId> sendersTo(AgentId id) const;
  std::vector<AgentId> receiversOf(AgentId id) const;

 private:
  void normalise() const;
  void bindVertices(std::span<const AgentId> senderIds, std::span<const AgentId> receiverIds, bool between);

  const MessageGraphDescription* description_;
  mutable std::vector<GraphEdge> edges_;
  mutable bool sorted_ = true;
  bool dirty_ = true;
  std::vector<AgentId> boundIds_;  // per vertex (senders, then receivers, between two types)
  std::size_t senderCount_ = 0;
  std::uint32_t receiverBase_ = 0;
  Csr csr_;
};

}  // namespace framework
