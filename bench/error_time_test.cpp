// error-time's ladders and its rule for points below the reference floor, on synthetic curves.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "bench/error_time.h"
#include "lighting/app/registry.h"

namespace {

using bench::Curves;
using bench::LadderPoint;

// A point of `integrator` at `seconds` with corrected relMSE `relmse`, judged against `floor`.
LadderPoint point(const std::string& integrator, double seconds, double relmse, double floor) {
  LadderPoint p;
  p.integrator = integrator;
  p.run.seconds = seconds;
  p.run.budget = {{"spp", 1}};
  p.score.relmse = relmse;
  p.score.relmseRaw = relmse + floor;
  p.score.judgement = bench::judgeAgainstFloor(relmse, floor, 1024, integrator);
  return p;
}

// Power law c / t at the given times.
void addCurve(Curves& c, const std::string& name, double coefficient, std::vector<double> times,
              double floor) {
  for (double t : times) c.points.push_back(point(name, t, coefficient / t, floor));
}

// The methods take turns rung by rung and seed by seed, so a slow stretch of the machine falls
// on every method's runs of a rung alike; every (method, rung, seed) runs exactly once, and a
// shorter ladder drops out when it ends.
TEST(ErrorTime, MethodsTakeTurnsRungByRungAndSeedBySeed) {
  const std::vector<bench::RunOrder> order = bench::runOrder({3, 2, 3}, 2);
  ASSERT_EQ(order.size(), (3u + 2u + 3u) * 2u);
  std::set<std::tuple<std::size_t, std::size_t, int>> seen;
  for (const auto& o : order) EXPECT_TRUE(seen.insert({o.integrator, o.rung, o.seed}).second);
  // The first six runs: rung 0, seed 0 then seed 1, each with the three methods in turn.
  const std::size_t firstMethods[] = {0, 1, 2, 0, 1, 2};
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(order[k].rung, 0u) << k;
    EXPECT_EQ(order[k].seed, k < 3 ? 0 : 1) << k;
    EXPECT_EQ(order[k].integrator, firstMethods[k]) << k;
  }
  // The rungs never go down, and method 1's two rungs are done before anyone's third.
  for (std::size_t k = 1; k < order.size(); ++k) EXPECT_LE(order[k - 1].rung, order[k].rung) << k;
  for (const auto& o : order) {
    if (o.integrator == 1) {
      EXPECT_LT(o.rung, 2u);
    }
  }
  EXPECT_EQ(bench::runOrder({4}, 1).size(), 4u);  // one method, one seed: its ladder in order
  EXPECT_TRUE(bench::runOrder({}, 3).empty());
}

TEST(ErrorTime, LaddersDoubleFromTheSceneDefaults) {
  auto scene = lighting::loadScene(std::string(ALA_SOURCE_DIR) + "/scenes/cornell-box.json");
  auto path = bench::ladder(*scene, "path", false), pm = bench::ladder(*scene, "pm", false),
       ala = bench::ladder(*scene, "ala", false), quickPm = bench::ladder(*scene, "pm", true);
  ASSERT_EQ(path.size(), 7u);
  ASSERT_EQ(pm.size(), 7u);
  ASSERT_EQ(quickPm.size(), 6u);
  EXPECT_EQ(path.front().spp, 16);
  EXPECT_EQ(path.back().spp, 1024);
  EXPECT_EQ(pm.front().photons, 62500);
  EXPECT_EQ(pm.back().photons, 4000000);
  EXPECT_EQ(pm.back().spp, 64);
  EXPECT_EQ(ala.front().agents, 1563);  // the scene's 12,500 / 8, rounded
  EXPECT_EQ(ala.back().agents, 100000);
  EXPECT_EQ(ala.front().photons, 62500);  // the caustic map's, as pm's photons
  EXPECT_EQ(ala.back().photons, 4000000);
  EXPECT_EQ(quickPm.front().photons, 31250);
  EXPECT_EQ(quickPm.back().spp, 32);
  for (std::size_t k = 1; k < pm.size(); ++k) {
    EXPECT_EQ(pm[k].photons, 2 * pm[k - 1].photons);
    EXPECT_EQ(ala[k].spp, 2 * ala[k - 1].spp);
  }
  EXPECT_THROW(bench::ladder(*scene, "bidir", false), std::invalid_argument);
}

TEST(ErrorTime, PointsBelowTheFloorAreLeftOutOfTheRatios) {
  // Floor 0.01: errors below 0.05 are not judged. pm = 1/t at t = 1 .. 64 loses t = 32, 64
  // (0.031, 0.016); ala = 2/t keeps all of t = 1 .. 32 (the last is 0.0625). Best error both
  // reach among judged points: pm's 1/16 = 0.0625, which ala reaches at t = 32: ratio 2.
  Curves c;
  c.integrators = {"pm", "ala"};
  c.reference.floor = 0.01;
  addCurve(c, "pm", 1, {1, 2, 4, 8, 16, 32, 64}, 0.01);
  addCurve(c, "ala", 2, {1, 2, 4, 8, 16, 32}, 0.01);
  EXPECT_TRUE(c.hasExcluded("pm"));
  EXPECT_FALSE(c.hasExcluded("ala"));
  EXPECT_EQ(c.curve("pm").size(), 5u);
  std::vector<std::string> refusals;
  nlohmann::json r = bench::equalErrorTimeRatios(c, refusals);
  EXPECT_NEAR(r["ala_over_pm"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(r["read_at"]["ala_over_pm"]["relmse"].get<double>(), 1.0 / 16, 1e-12);
  EXPECT_TRUE(r["ala_over_path"].is_null());
  EXPECT_EQ(r["read_at"]["ala_over_path"]["reason"], "not run: path");
  EXPECT_TRUE(refusals.empty());  // the missing path is not a refusal, and ala_over_pm was read
}

// The memory ratio is read where the time ratio is: pm = 1/t, ala = 2/t meet at pm's best
// judged error 1/16 (pm at t = 16, ala at t = 32). pm's memory is 1000 bytes at every rung;
// ala's is 100 * t, so at t = 32 it keeps 3200 bytes: 3.2 of pm's.
TEST(ErrorTime, MemoryRatioIsReadAtTheEqualErrorLevel) {
  Curves c;
  c.integrators = {"pm", "ala"};
  c.reference.floor = 0.01;
  addCurve(c, "pm", 1, {1, 2, 4, 8, 16, 32, 64}, 0.01);
  addCurve(c, "ala", 2, {1, 2, 4, 8, 16, 32}, 0.01);
  for (LadderPoint& p : c.points)
    p.run.memoryBytes = p.integrator == "pm" ? 1000 : static_cast<std::uint64_t>(100 * p.run.seconds);
  nlohmann::json m = bench::equalErrorMemoryRatios(c);
  EXPECT_NEAR(m["ala_over_pm"].get<double>(), 3.2, 1e-3);
  EXPECT_TRUE(m["ala_over_path"].is_null());
  nlohmann::json ala = bench::figuresAtError(c, "ala", 1.0 / 16);
  EXPECT_NEAR(ala["seconds"].get<double>(), 32.0, 1e-9);
  EXPECT_TRUE(bench::figuresAtError(c, "ala", 1e-6).is_null());  // below ala's curve
}

TEST(ErrorTime, ARatioLostToTheFloorIsARefusal) {
  // Every ala point is below 5 x floor: no ala curve, so ala_over_pm cannot be judged.
  Curves c;
  c.integrators = {"pm", "ala"};
  c.reference.floor = 0.1;
  addCurve(c, "pm", 4, {1, 2, 4, 8}, 0.1);     // 4 .. 0.5: judged
  addCurve(c, "ala", 0.4, {1, 2, 4, 8}, 0.1);  // 0.4 .. 0.05: all below 0.5
  std::vector<std::string> refusals;
  nlohmann::json r = bench::equalErrorTimeRatios(c, refusals);
  EXPECT_TRUE(r["ala_over_pm"].is_null());
  ASSERT_EQ(refusals.size(), 1u);
  EXPECT_NE(refusals[0].find("ala_over_pm"), std::string::npos);
  EXPECT_NE(refusals[0].find("ala lost points below 5 x the reference floor"), std::string::npos)
      << refusals[0];
}

TEST(ErrorTime, CurvesThatDoNotOverlapAboveTheFloorAreAResultNotARefusal) {
  // path never gets near pm's errors within its ladder: null ratio with a reason, no refusal.
  Curves c;
  c.integrators = {"path", "pm"};
  c.reference.floor = 1e-4;
  addCurve(c, "path", 100, {1, 2, 4}, 1e-4);  // 100 .. 25
  addCurve(c, "pm", 1, {1, 2, 4}, 1e-4);      // 1 .. 0.25
  std::vector<std::string> refusals;
  nlohmann::json r = bench::equalErrorTimeRatios(c, refusals);
  EXPECT_TRUE(r["pm_over_path"].is_null());
  EXPECT_NE(r["read_at"]["pm_over_path"]["reason"].get<std::string>().find("do not overlap"),
            std::string::npos);
  nlohmann::json t = bench::equalTimeErrorRatios(c, refusals);
  EXPECT_NEAR(t["pm_over_path"].get<double>(), 0.01, 1e-12);  // at t = 4: 0.25 / 25
  EXPECT_TRUE(refusals.empty());
}

}  // namespace

// --seeds: a point is the mean of its seeds' scores, judged as one error. Two seeds at 0.004 and
// 0.0055 against a floor of 0.001 (judged from 0.005): each alone would be judged differently,
// their mean 0.00475 is not judged; the non-finite pixels add up.
TEST(ErrorTime, SeveralSeedsAreAveragedAndJudgedAsOne) {
  bench::Reference ref;
  ref.floor = 0.001;
  ref.spp = 4096;
  bench::Score a, b;
  a.relmse = 0.004;
  a.relmseRaw = 0.005;
  a.rmse = 0.1;
  a.meanBias = -0.01;
  a.nonfinitePixels = 1;
  b.relmse = 0.0055;
  b.relmseRaw = 0.0065;
  b.rmse = 0.3;
  b.meanBias = 0.03;
  b.nonfinitePixels = 2;
  const bench::Score m = bench::averageScores({a, b}, ref, "ala 4 spp");
  EXPECT_DOUBLE_EQ(m.relmse, 0.00475);
  EXPECT_DOUBLE_EQ(m.relmseRaw, 0.00575);
  EXPECT_DOUBLE_EQ(m.rmse, 0.2);
  EXPECT_DOUBLE_EQ(m.meanBias, 0.01);
  EXPECT_EQ(m.nonfinitePixels, 3);
  EXPECT_FALSE(m.judgement.judgeable);
  EXPECT_DOUBLE_EQ(bench::averageScores({b}, ref, "ala 4 spp").relmse, b.relmse);  // one seed: as it was
  EXPECT_THROW(bench::averageScores({}, ref, "ala"), std::invalid_argument);
}

// --seeds: the runs of one rung become one, every figure the mean of the seeds' (the phase times
// too, which `paper` sums into its cast time); a phase only one run reports is that run's.
TEST(ErrorTime, SeveralSeedsRunsAreAveragedPhaseByPhase) {
  bench::RunResult a, b;
  a.seconds = 2.0;
  a.prepareSeconds = 1.0;
  a.renderSeconds = 0.5;
  a.memoryBytes = 1000;
  a.budget = {{"spp", 4}};
  a.stats = {{"time", {{"cast_s", 0.25}, {"deploy_s", 0.5}, {"only_a_s", 3.0}, {"label", "x"}}}};
  b.seconds = 4.0;
  b.prepareSeconds = 3.0;
  b.renderSeconds = 1.5;
  b.memoryBytes = 2001;
  b.budget = {{"spp", 8}};
  b.stats = {{"time", {{"cast_s", 0.75}, {"deploy_s", 1.5}}}};
  const bench::RunResult m = bench::averageRuns({a, b});
  EXPECT_DOUBLE_EQ(m.seconds, 3.0);
  EXPECT_DOUBLE_EQ(m.prepareSeconds, 2.0);
  EXPECT_DOUBLE_EQ(m.renderSeconds, 1.0);
  EXPECT_EQ(m.memoryBytes, 1501u);  // 1500.5, rounded half away from zero
  EXPECT_DOUBLE_EQ(m.stats["time"]["cast_s"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(m.stats["time"]["deploy_s"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(m.stats["time"]["only_a_s"].get<double>(), 3.0);
  EXPECT_EQ(m.stats["time"]["label"], "x");
  EXPECT_EQ(m.budget["spp"], 4);  // the first seed's budget and statistics
  const bench::RunResult one = bench::averageRuns({b});
  EXPECT_DOUBLE_EQ(one.stats["time"]["cast_s"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(one.seconds, 4.0);
  EXPECT_THROW(bench::averageRuns({}), std::invalid_argument);
}
