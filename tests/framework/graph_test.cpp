// Spatial queries and graph topologies against brute force, and message delivery along edges:
// exactly once per edge per message, in ascending sender id, one step later.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "framework/core/random.h"
#include "framework/graph/graph_builders.h"
#include "framework/sim/agent_context.h"
#include "framework/sim/behaviour_setup.h"
#include "framework/sim/simulation.h"

namespace framework {
namespace {

std::vector<Vec3> randomPoints(std::size_t n, std::uint64_t seed) {
  std::vector<Vec3> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    CounterRng rng(seed, i);
    p[i] = Vec3(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
  }
  return p;
}

std::vector<AgentId> sequentialIds(std::size_t n) {
  std::vector<AgentId> ids;
  for (std::size_t i = 0; i < n; ++i) ids.emplace_back(i * 3 + 1);  // not equal to indices
  return ids;
}

float dist2(const Vec3& a, const Vec3& b) { return (a - b).dot(a - b); }

// Brute force: all other points by (distance, id), first k.
std::vector<std::uint32_t> bruteKnn(const std::vector<Vec3>& p, std::size_t i, std::size_t k) {
  std::vector<std::uint32_t> order;
  for (std::uint32_t j = 0; j < p.size(); ++j)
    if (j != i) order.push_back(j);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    float da = dist2(p[i], p[a]), db = dist2(p[i], p[b]);
    return da != db ? da < db : a < b;
  });
  order.resize(k);
  return order;
}

TEST(SpatialIndex, KNearestAndRadiusEqualBruteForce) {
  auto p = randomPoints(2000, 11);
  auto ids = sequentialIds(p.size());
  SpatialIndex index;
  index.build(p, ids);
  for (std::size_t q = 0; q < 200; ++q) {
    Vec3 c = randomPoints(1, 1000 + q)[0];
    auto knn = index.kNearest(c, 10);
    std::vector<std::uint32_t> brute(p.size());
    for (std::uint32_t j = 0; j < p.size(); ++j) brute[j] = j;
    std::sort(brute.begin(), brute.end(), [&](std::uint32_t a, std::uint32_t b) {
      float da = dist2(c, p[a]), db = dist2(c, p[b]);
      return da != db ? da < db : a < b;
    });
    ASSERT_EQ(knn.size(), 10u);
    for (std::size_t j = 0; j < 10; ++j) {
      EXPECT_EQ(knn[j].index, brute[j]);
      EXPECT_FLOAT_EQ(knn[j].distance2, dist2(c, p[brute[j]]));
    }
    float r = 0.1f;
    auto within = index.withinRadius(c, r);
    std::size_t expected = 0;
    for (const auto& x : p) expected += dist2(c, x) <= r * r;
    ASSERT_EQ(within.size(), expected);
    for (std::size_t j = 0; j < within.size(); ++j) EXPECT_EQ(within[j].index, brute[j]);
  }
}

TEST(KnnNetwork, EqualsBruteForceOnRandomPoints) {
  auto p = randomPoints(2000, 5);
  auto ids = sequentialIds(p.size());
  SpatialIndex index;
  index.build(p, ids);
  const std::size_t k = 8;
  auto directed = buildKnnEdges(index, ids, k, true);
  ASSERT_EQ(directed.size(), p.size() * k);
  std::map<AgentId, std::vector<AgentId>> out;
  for (const auto& e : directed) out[e.from].push_back(e.to);
  std::set<std::pair<AgentId, AgentId>> mutual;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::vector<AgentId> expect;
    for (auto j : bruteKnn(p, i, k)) {
      expect.push_back(ids[j]);
      mutual.insert(std::minmax(ids[i], ids[j]));
    }
    ASSERT_EQ(out[ids[i]], expect) << "agent " << i;
  }
  auto undirected = buildKnnEdges(index, ids, k, false);
  ASSERT_EQ(undirected.size(), mutual.size());
  for (const auto& e : undirected) EXPECT_TRUE(mutual.count({e.from, e.to}));
  // In (from, to) order, each pair once, weighted by its length.
  std::map<AgentId, std::size_t> indexOf;
  for (std::size_t i = 0; i < ids.size(); ++i) indexOf[ids[i]] = i;
  for (std::size_t e = 0; e < undirected.size(); ++e) {
    if (e > 0) {
      EXPECT_TRUE(undirected[e - 1].from < undirected[e].from ||
                  (undirected[e - 1].from == undirected[e].from && undirected[e - 1].to < undirected[e].to));
    }
    const Vec3 d = p[indexOf[undirected[e].from]] - p[indexOf[undirected[e].to]];
    EXPECT_NEAR(undirected[e].weight, std::sqrt(dot(d, d)), 1e-6f);
  }
}

// Ids that do not ascend with the index give the same undirected network as ascending ones.
TEST(KnnNetwork, UndirectedEdgesDoNotDependOnTheIdsOrder) {
  auto p = randomPoints(1500, 9);
  std::vector<AgentId> up = sequentialIds(p.size()), down(up.rbegin(), up.rend());
  SpatialIndex a, b;
  a.build(p, up);
  b.build(p, down);
  auto byIds = [](std::vector<GraphEdge> edges, const std::vector<AgentId>& from,
                  const std::vector<AgentId>& to) {
    std::map<AgentId, AgentId> rename;
    for (std::size_t i = 0; i < from.size(); ++i) rename[from[i]] = to[i];
    for (GraphEdge& e : edges) {
      e.from = rename[e.from];
      e.to = rename[e.to];
      if (e.to < e.from) std::swap(e.from, e.to);
    }
    std::sort(edges.begin(), edges.end(), [](const GraphEdge& x, const GraphEdge& y) {
      return x.from != y.from ? x.from < y.from : x.to < y.to;
    });
    return edges;
  };
  const auto ascending = buildKnnEdges(a, up, 6, false);
  const auto descending = byIds(buildKnnEdges(b, down, 6, false), down, up);
  ASSERT_EQ(ascending.size(), descending.size());
  for (std::size_t e = 0; e < ascending.size(); ++e) {
    EXPECT_EQ(ascending[e].from, descending[e].from);
    EXPECT_EQ(ascending[e].to, descending[e].to);
    EXPECT_EQ(ascending[e].weight, descending[e].weight);
  }
}

TEST(KnnNetwork, DuplicatePointsStillGiveKOthers) {
  std::vector<Vec3> p(20, Vec3(1, 1, 1));
  auto ids = sequentialIds(p.size());
  SpatialIndex index;
  index.build(p, ids);
  auto edges = buildKnnEdges(index, ids, 4, true);
  ASSERT_EQ(edges.size(), 80u);
  for (const auto& e : edges) EXPECT_NE(e.from, e.to);
}

TEST(ChainGraph, LinksEachGroupInOrder) {
  std::vector<AgentId> ids = sequentialIds(6);
  std::vector<std::int64_t> group{1, 0, 1, 0, 1, 2};
  std::vector<double> order{2, 1, 0, 0, 1, 0};
  auto edges = buildChainEdges(ids, group, order);
  // group 0: 3 -> 1; group 1: 2 -> 4 -> 0; group 2: alone.
  std::vector<std::pair<AgentId, AgentId>> got;
  for (const auto& e : edges) got.emplace_back(e.from, e.to);
  std::vector<std::pair<AgentId, AgentId>> want{{ids[3], ids[1]}, {ids[2], ids[4]}, {ids[4], ids[0]}};
  EXPECT_EQ(got, want);
}

// Every agent sends two messages per step carrying (its id, step, ordinal); the receiver checks
// what arrived against the graph: every in-neighbour's two messages, once each, in order.
struct DeliveryLog {
  std::vector<std::int64_t> errors;  // per agent index, written by that agent only
};

BehaviourRegistry deliveryRegistry() {
  BehaviourRegistry r;
  r.add("d.send", [](BehaviourSetup& s) {
    auto out = s.output(s.parameters().at("graph").string());
    auto from = s.field<std::int64_t>(out, "from");
    auto step = s.field<std::int64_t>(out, "step");
    auto ordinal = s.field<std::int32_t>(out, "ordinal");
    return AgentFunction([=](AgentContext& a) {
      for (std::int32_t k = 0; k < 2; ++k)
        a.send(out)
            .set(from, static_cast<std::int64_t>(a.id().value()))
            .set(step, static_cast<std::int64_t>(a.step()))
            .set(ordinal, k);
    });
  });
  r.add("d.receive", [](BehaviourSetup& s) {
    auto in = s.input(s.parameters().at("graph").string());
    auto from = s.field<std::int64_t>(in, "from");
    auto step = s.field<std::int64_t>(in, "step");
    auto ordinal = s.field<std::int32_t>(in, "ordinal");
    auto count = s.write<std::int32_t>("received");
    auto senders = s.write<std::int64_t>("sender_sum");
    auto bad = s.write<std::int32_t>("bad");
    return AgentFunction([=](AgentContext& a) {
      std::int32_t n = 0, wrong = 0;
      std::int64_t sum = 0, last = -1;
      for (const MessageView& m : a.inbox(in)) {
        std::int64_t f = m.get(from);
        if (f != static_cast<std::int64_t>(m.sender().value())) ++wrong;
        if (m.get(step) + 1 != static_cast<std::int64_t>(a.step())) ++wrong;  // one step late
        if (m.get(ordinal) != (n % 2)) ++wrong;                               // in send order
        if (n % 2 == 1 && f != last) ++wrong;  // the two messages of a sender are adjacent
        if (n % 2 == 0 && f <= last) ++wrong;  // senders ascending, each once
        last = f;
        sum += f;
        ++n;
      }
      a.set(count, n);
      a.set(senders, sum);
      a.set(bad, wrong);
    });
  });
  return r;
}

ModelDescription deliveryModel(GraphTopology topology, bool directed) {
  ModelDescription m("delivery", deliveryRegistry());
  m.newAgent("N")
      .newVariable<Vec3>("position")
      .newVariable<std::int32_t>("received", 0)
      .newVariable<std::int64_t>("sender_sum", 0)
      .newVariable<std::int32_t>("bad", 0)
      .setInitialCount(1500);
  MessageGraphDescription& g =
      topology == GraphTopology::Knn ? m.newKnnGraph("g", "N", 6) : m.newCustomGraph("g", "N");
  g.setDirected(directed)
      .newField<std::int64_t>("from")
      .newField<std::int64_t>("step")
      .newField<std::int32_t>("ordinal");
  m.agent("N").newBehaviour("send", "d.send").setParameters({{"graph", "g"}}).messageOutput("g");
  m.agent("N")
      .newBehaviour("receive", "d.receive")
      .setParameters({{"graph", "g"}})
      .writes("received")
      .writes("sender_sum")
      .writes("bad")
      .messageInput("g");
  return m;
}

void checkDelivery(Simulation& sim, int steps) {
  std::size_t checkedSteps = 0;
  sim.addObserver([&](const Simulation& s) {
    const auto& pop = s.population("N");
    const MessageGraph& g = s.graph("g");
    auto received = pop.column<std::int32_t>("received");
    auto sum = pop.column<std::int64_t>("sender_sum");
    auto bad = pop.column<std::int32_t>("bad");
    std::size_t expectedTotal = 0;
    for (std::size_t i = 0; i < pop.size(); ++i) {
      auto senders = s.graph("g").sendersTo(pop.id(i));
      std::int64_t want = 0;
      for (AgentId id : senders) want += 2 * static_cast<std::int64_t>(id.value());
      std::size_t expect = s.stepCount() == 1 ? 0 : 2 * senders.size();  // nothing sent yet
      ASSERT_EQ(received[i], static_cast<std::int32_t>(expect)) << "agent " << i;
      ASSERT_EQ(sum[i], s.stepCount() == 1 ? 0 : want);
      ASSERT_EQ(bad[i], 0);
      expectedTotal += 2 * senders.size();
    }
    // The messages sent in this step, delivered at its end: one copy per edge and direction.
    std::size_t copies = g.directed() ? g.edgeCount() : 2 * g.edgeCount();
    ASSERT_EQ(s.mailbox("g").delivered(), 2 * copies);
    ASSERT_EQ(s.mailbox("g").delivered(), expectedTotal);
    ++checkedSteps;
  });
  sim.run(steps);
  EXPECT_EQ(checkedSteps, static_cast<std::size_t>(steps));
}

TEST(Messages, ArriveExactlyOncePerEdgePerStepOnACustomDirectedGraph) {
  Simulation sim(deliveryModel(GraphTopology::Custom, true), {.seed = 3, .threads = 2});
  auto ids = sim.population("N").ids();
  for (std::size_t i = 0; i < ids.size(); ++i) {
    CounterRng rng(99, i);
    std::size_t degree = rng.nextBelow(5);
    for (std::size_t d = 0; d < degree; ++d) {
      std::size_t j = rng.nextBelow(ids.size());
      if (j != i) sim.graph("g").addEdge(ids[i], ids[j]);
    }
  }
  checkDelivery(sim, 5);
}

TEST(Messages, ArriveExactlyOncePerEdgePerStepOnAnUndirectedKnnNetwork) {
  Simulation sim(deliveryModel(GraphTopology::Knn, false), {.seed = 4, .threads = 2});
  auto pos = sim.population("N").column<Vec3>("position");
  auto p = randomPoints(pos.size(), 17);
  std::copy(p.begin(), p.end(), pos.begin());
  checkDelivery(sim, 5);
  EXPECT_GE(sim.graph("g").edgeCount(), 1500u * 6 / 2);
}

}  // namespace
}  // namespace framework
