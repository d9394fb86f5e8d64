// The non-lighting example: an SIR epidemic on a kNN contact network, declared in
// framework/examples/sir.json. Real properties: people are conserved, the disease only travels
// along contact edges, and the epidemic curve rises and then falls.
#include <gtest/gtest.h>

#include "framework/examples/sir/sir_behaviours.h"
#include "framework/io/model_json.h"
#include "framework/io/snapshot.h"
#include "framework/sim/simulation.h"

namespace framework {
namespace {

using examples::kInfectious;
using examples::kRecovered;
using examples::kSusceptible;

ModelDescription sirModel() {
  BehaviourRegistry r;
  examples::registerSirBehaviours(r);
  return loadModelFile(std::string(ALA_SOURCE_DIR) + "/framework/examples/sir.json", r);
}

TEST(SirExample, EpidemicSpreadsAlongContactsAndBurnsOut) {
  Simulation sim(sirModel(), {.seed = 42, .threads = 2});
  const std::size_t n = sim.population("Person").size();
  ASSERT_EQ(n, 3000u);
  std::vector<std::size_t> infectious;
  sim.addObserver([&](const Simulation& s) {
    auto state = s.population("Person").column<std::int32_t>("state");
    std::size_t c[3] = {0, 0, 0};
    for (auto x : state) ++c[x];
    ASSERT_EQ(c[0] + c[1] + c[2], n);  // S + I + R conserved
    infectious.push_back(c[kInfectious]);
  });
  sim.runUntil([&](const Simulation&) { return infectious.back() == 0; }, 1000);

  const auto& pop = sim.population("Person");
  auto state = pop.column<std::int32_t>("state");
  auto by = pop.column<std::int64_t>("infected_by");
  auto at = pop.column<std::int32_t>("infected_at");
  const MessageGraph& contacts = sim.graph("contacts");
  std::size_t recovered = 0, seeds = 0, transmitted = 0;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NE(state[i], kInfectious);
    if (state[i] == kRecovered) ++recovered;
    if (state[i] == kSusceptible) {
      EXPECT_EQ(by[i], -1);
      continue;
    }
    if (by[i] < 0) {
      ++seeds;  // infectious from the start
      continue;
    }
    ++transmitted;
    // The infector is a contact, and was itself infected before.
    auto senders = contacts.sendersTo(pop.id(i));
    EXPECT_TRUE(
        std::binary_search(senders.begin(), senders.end(), AgentId(static_cast<std::uint64_t>(by[i]))));
    auto infector = pop.indexOf(AgentId(static_cast<std::uint64_t>(by[i])));
    ASSERT_TRUE(infector.has_value());
    EXPECT_LT(at[*infector], at[i]);
  }
  EXPECT_GT(seeds, 0u);
  EXPECT_GT(transmitted, 10 * seeds);  // it spread
  EXPECT_GT(recovered, n / 5);
  EXPECT_LT(recovered, n);  // and burnt out before reaching everyone
  // The curve rises to a peak well above its start and falls back to zero.
  auto peak = std::max_element(infectious.begin(), infectious.end());
  EXPECT_GT(*peak, 3 * infectious.front());
  EXPECT_GT(peak - infectious.begin(), 3);
  EXPECT_LT(peak - infectious.begin(), static_cast<long>(infectious.size()) - 3);
  EXPECT_EQ(infectious.back(), 0u);
}

TEST(SirExample, SameSeedSameEpidemicWhateverTheThreads) {
  Simulation a(sirModel(), {.seed = 7, .threads = 1});
  Simulation b(sirModel(), {.seed = 7, .threads = 2});
  a.run(40);
  b.run(40);
  EXPECT_EQ(snapshotText(a), snapshotText(b));
}

}  // namespace
}  // namespace framework
