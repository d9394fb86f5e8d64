// Named phases run once each, in order; stepping past the end runs nothing.

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "framework/sim/phase_sequence.h"

namespace {

TEST(PhaseSequence, RunsEachPhaseOnceInOrderAndStepsPastTheEndAsANoOp) {
  std::vector<std::string> ran, observed;
  framework::PhaseSequence p;
  p.add("a", [&] { ran.push_back("a"); }).add("b", [&] { ran.push_back("b"); }).add("c", [&] {
    ran.push_back("c");
  });
  p.addObserver([&](const std::string& name, std::size_t i, double s) {
    observed.push_back(name + std::to_string(i));
    EXPECT_GE(s, 0.0);
  });
  EXPECT_EQ(p.next(), "a");
  EXPECT_TRUE(p.runNext());
  EXPECT_EQ(p.runUntil("c"), 2u);
  EXPECT_TRUE(p.done());
  EXPECT_FALSE(p.runNext());
  EXPECT_EQ(p.runUntil("b"), 0u);
  EXPECT_EQ(p.runAll(), 0u);
  EXPECT_EQ(ran, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(observed, (std::vector<std::string>{"a0", "b1", "c2"}));
  EXPECT_THROW(p.next(), std::logic_error);
}

TEST(PhaseSequence, BadNamesAreErrorsNamingThePhases) {
  framework::PhaseSequence p;
  p.add("cast", [] {}).add("deploy", [] {});
  EXPECT_THROW(p.add("cast", [] {}), std::invalid_argument);
  EXPECT_THROW(p.add("", [] {}), std::invalid_argument);
  try {
    p.runUntil("deploi");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "no phase 'deploi' (phases: cast, deploy)");
  }
  p.runNext();
  EXPECT_THROW(p.add("late", [] {}), std::logic_error);
}

TEST(PhaseSequence, AFailedPhaseCountsAsNotRun) {
  int tries = 0;
  framework::PhaseSequence p;
  p.add("flaky", [&] {
    if (++tries == 1) throw std::runtime_error("first try");
  });
  EXPECT_THROW(p.runNext(), std::runtime_error);
  EXPECT_EQ(p.completed(), 0u);
  EXPECT_TRUE(p.runNext());
  EXPECT_TRUE(p.done());
}

}  // namespace
