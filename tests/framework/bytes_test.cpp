// bytes() on the framework's stores and graphs: counted from the containers themselves, so a
// caller never counts by hand. Each figure here is worked out from the sizes that must result.
#include <gtest/gtest.h>

#include "framework/graph/mailbox.h"
#include "framework/graph/message_graph.h"
#include "framework/sim/agent_context.h"
#include "framework/sim/behaviour_setup.h"
#include "framework/sim/simulation.h"

namespace framework {
namespace {

TEST(Bytes, MessageGraphCountsTheEdgeListAndBothCsrDirections) {
  ModelDescription m("m");
  m.newAgent("N").newVariable<Vec3>("position");
  MessageGraphDescription& d = m.newCustomGraph("g", "N").setDirected(false);
  MessageGraph g(d);
  std::vector<AgentId> ids;
  for (std::uint64_t i = 1; i <= 10; ++i) ids.push_back(AgentId(i));
  std::vector<GraphEdge> edges;
  for (std::size_t i = 0; i + 1 < ids.size(); ++i) edges.push_back({ids[i], ids[i + 1], 1.0f});
  g.setEdges(edges);
  g.bind(ids);
  ASSERT_EQ(boost::num_edges(g.csr()), 18u);  // 9 undirected edges, both ways
  const std::size_t V = 10, E = 9, csrEdges = 18;
  const std::size_t expected = E * sizeof(GraphEdge) + V * sizeof(AgentId) +
                               // forward: row starts, targets, weights
                               (V + 1) * 4 + csrEdges * 4 + csrEdges * sizeof(EdgeWeight) +
                               // backward: row starts, sources, forward-edge indices
                               (V + 1) * 4 + csrEdges * 4 + csrEdges * 4;
  EXPECT_EQ(g.bytes(), expected);
  EXPECT_EQ(g.bytes(), 9u * 24 + 80 + 44 + 72 + 72 + 44 + 72 + 72);
}

TEST(Bytes, MailboxCountsTheDeliveredInboxes) {
  BehaviourRegistry r;
  r.add("send", [](BehaviourSetup& s) {
    auto out = s.output("g");
    auto f = s.field<float>(out, "x");
    return AgentFunction([=](AgentContext& a) { a.send(out).set(f, 1.0f); });
  });
  ModelDescription m("m", r);
  m.newAgent("N").newVariable<Vec3>("position").setInitialCount(3);
  m.newCustomGraph("g", "N").newField<float>("x");
  m.agent("N").newBehaviour("send", "send").messageOutput("g");
  Simulation sim(m, {.seed = 1, .threads = 1});
  auto ids = sim.population("N").ids();
  sim.graph("g").addEdge(ids[0], ids[1]);
  sim.graph("g").addEdge(ids[1], ids[2]);
  sim.step();
  const Mailbox& box = sim.mailbox("g");
  ASSERT_EQ(box.delivered(), 2u);
  // 3 messages of 4 bytes, 4 offsets, 2 deliveries of (sender id, message index) = 16 bytes.
  EXPECT_EQ(box.bytes(), 3u * 4 + 4 * 4 + 2 * 16);
}

}  // namespace
}  // namespace framework
