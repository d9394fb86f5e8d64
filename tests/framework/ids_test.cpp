// Agent identity: immutable, hashable, ordered, unique, never reused, assigned in a
// deterministic order also for agents born during a step.
#include <gtest/gtest.h>

#include <set>
#include <unordered_set>

#include "framework/core/agent_id.h"
#include "framework/sim/simulation.h"
#include "tests/framework/test_models.h"

namespace framework {
namespace {

TEST(AgentId, ValueSemanticsAndHash) {
  AgentId a(3), b(3), c(4), invalid;
  EXPECT_EQ(a, b);
  EXPECT_LT(a, c);
  EXPECT_FALSE(invalid.valid());
  EXPECT_EQ(std::hash<AgentId>{}(a), std::hash<AgentId>{}(b));
  std::unordered_set<AgentId> set{a, b, c};
  EXPECT_EQ(set.size(), 2u);
  static_assert(std::is_trivially_copyable_v<AgentId>);
  AgentIdAllocator alloc;
  EXPECT_EQ(alloc.next(), AgentId(0));
  EXPECT_EQ(alloc.next(), AgentId(1));
  EXPECT_EQ(alloc.issued(), 2u);
}

TEST(AgentId, UniqueThroughBirthsAndDeathsAndNeverReused) {
  Simulation sim(testing::cellModel(400), {.seed = 7, .threads = 2});
  std::set<AgentId> everSeen, dead;
  std::set<AgentId> alive(sim.population("Cell").ids().begin(), sim.population("Cell").ids().end());
  everSeen = alive;
  std::size_t births = 0, deaths = 0;
  for (int s = 0; s < 60; ++s) {
    std::uint64_t before = sim.idsIssued();
    sim.step();
    auto ids = sim.population("Cell").ids();
    ASSERT_TRUE(std::is_sorted(ids.begin(), ids.end()));
    std::set<AgentId> now(ids.begin(), ids.end());
    ASSERT_EQ(now.size(), ids.size()) << "duplicate id at step " << s;
    for (AgentId id : alive)
      if (!now.count(id)) {
        dead.insert(id);
        ++deaths;
      }
    for (AgentId id : now) {
      ASSERT_FALSE(dead.count(id)) << "id " << id.value() << " reused";
      if (!alive.count(id)) {
        ++births;
        ASSERT_GE(id.value(), before) << "a newborn got an old id";
        ASSERT_LT(id.value(), sim.idsIssued());
        ASSERT_TRUE(everSeen.insert(id).second);
      }
    }
    alive = std::move(now);
  }
  EXPECT_GT(births, 100u);
  EXPECT_GT(deaths, 100u);
  EXPECT_EQ(sim.idsIssued(), 400u + births);
}

TEST(AgentId, BirthsAreNumberedByParentThenBirthIndex) {
  BehaviourRegistry r;
  // Every agent has two children, the first tagged 0, the second 1, both tagged with the parent.
  r.add("twins", [](BehaviourSetup& s) {
    auto child = s.birth("A");
    auto parent = s.read<std::int64_t>("parent");
    return AgentFunction([=](AgentContext& a) {
      if (a.get(parent) >= 0) return;  // only the founders
      for (int k = 0; k < 2; ++k)
        a.spawn(child).set("parent", static_cast<std::int64_t>(a.id().value())).set("rank", k);
    });
  });
  ModelDescription m("m", r);
  m.newAgent("A")
      .newVariable<std::int64_t>("parent", -1)
      .newVariable<std::int32_t>("rank", -1)
      .setInitialCount(1000);
  m.agent("A").newBehaviour("twins", "twins").reads("parent").births("A");
  Simulation sim(m, {.seed = 1, .threads = 2});
  sim.step();
  const auto& pop = sim.population("A");
  ASSERT_EQ(pop.size(), 3000u);
  auto parent = pop.column<std::int64_t>("parent");
  auto rank = pop.column<std::int32_t>("rank");
  for (std::size_t i = 1000; i < 3000; ++i) {
    std::size_t k = i - 1000;
    EXPECT_EQ(pop.id(i).value(), i);
    EXPECT_EQ(parent[i], static_cast<std::int64_t>(k / 2));
    EXPECT_EQ(rank[i], static_cast<std::int32_t>(k % 2));
  }
}

}  // namespace
}  // namespace framework
