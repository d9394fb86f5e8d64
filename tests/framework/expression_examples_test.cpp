// The examples written with expression behaviours only: the SIR epidemic beside its C++ version
// (framework/examples/sir.json), and a flock (framework/examples/flocking.json).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "framework/examples/sir/sir_behaviours.h"
#include "framework/io/model_json.h"
#include "framework/io/snapshot.h"
#include "framework/sim/simulation.h"

namespace framework {
namespace {

// An example model file, with the catch behaviour's beta changed when `beta` >= 0.
ModelDescription example(const std::string& file, double beta = -1) {
  BehaviourRegistry r;
  examples::registerSirBehaviours(r);
  std::ifstream in(std::string(ALA_SOURCE_DIR) + "/framework/examples/" + file);
  nlohmann::json model = nlohmann::json::parse(in);
  if (beta >= 0)
    for (auto& b : model.at("behaviours"))
      if (b.at("name") == "catch") b.at("parameters").at("beta") = beta;
  return loadModelString(model.dump(), file, r);
}

struct Epidemic {
  double attackRate = 0;  // fraction ever infected
  double peak = 0;        // largest fraction infectious at once
  double duration = 0;    // steps until nobody is infectious
};

Epidemic runSir(const ModelDescription& model, std::uint64_t seed) {
  Simulation sim(model, {.seed = seed, .threads = 2});
  Epidemic e;
  std::size_t infectious = 1;
  sim.addObserver([&](const Simulation& s) {
    auto state = s.population("Person").column<std::int32_t>("state");
    infectious = static_cast<std::size_t>(std::count(state.begin(), state.end(), examples::kInfectious));
    e.peak = std::max(e.peak, static_cast<double>(infectious) / static_cast<double>(state.size()));
  });
  sim.runUntil([&](const Simulation&) { return infectious == 0; }, 2000);
  auto state = sim.population("Person").column<std::int32_t>("state");
  e.attackRate = static_cast<double>(std::count(state.begin(), state.end(), examples::kRecovered)) /
                 static_cast<double>(state.size());
  e.duration = static_cast<double>(sim.stepCount());
  return e;
}

struct Summary {
  double mean = 0, standardError = 0;
};
template <typename F>
Summary summarise(const std::vector<Epidemic>& runs, F&& f) {
  double s = 0, s2 = 0, n = static_cast<double>(runs.size());
  for (const Epidemic& e : runs) s += f(e), s2 += f(e) * f(e);
  double mean = s / n, variance = (s2 - n * mean * mean) / (n - 1);
  return {mean, std::sqrt(std::max(variance, 0.0) / n)};
}

// The C++ catch draws one number per message (infected by the first that succeeds); the
// expression draws one number against 1 - (1 - beta dose)^count, the same probability when all
// doses are equal (they are: 1). Place and recover draw differently too. So the two agree in
// distribution, not in bytes: over 12 seeds, the mean attack rate, peak and duration of each
// lie within 4 standard errors of the other's. At beta = 0.12 nearly everyone is infected; at
// beta = 0.05 about 89% are, over 200 steps, where the outcome still depends on beta.
void compareSir(double beta) {
  ModelDescription cxx = example("sir.json", beta), expr = example("sir_expressions.json", beta);
  std::vector<Epidemic> a, b;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    a.push_back(runSir(cxx, seed));
    b.push_back(runSir(expr, seed));
  }
  auto compare = [&](const char* what, auto f) {
    Summary x = summarise(a, f), y = summarise(b, f);
    double se = std::sqrt(x.standardError * x.standardError + y.standardError * y.standardError);
    std::printf("beta %.2f, %s: c++ %.4f +- %.4f, expressions %.4f +- %.4f\n", beta, what, x.mean,
                x.standardError, y.mean, y.standardError);
    EXPECT_LT(std::abs(x.mean - y.mean), 4 * se + 1e-9) << what << " at beta " << beta;
  };
  compare("attack rate", [](const Epidemic& e) { return e.attackRate; });
  compare("peak", [](const Epidemic& e) { return e.peak; });
  compare("duration", [](const Epidemic& e) { return e.duration; });
}

TEST(ExpressionExamples, SirInExpressionsMatchesTheCxxSirInDistribution) {
  compareSir(0.12);
  compareSir(0.05);
}

TEST(ExpressionExamples, SirInExpressionsGivesTheSameBytesOnOneAndTwoThreads) {
  ModelDescription m = example("sir_expressions.json");
  Simulation one(m, {.seed = 5, .threads = 1}), two(m, {.seed = 5, .threads = 2});
  one.run(40);
  two.run(40);
  EXPECT_TRUE(snapshotText(one) == snapshotText(two));
}

Vec3 heading(const Vec3& v) { return v * (1.0f / std::sqrt(v.dot(v))); }

// Polarisation: the length of the mean heading, 0 for random headings, 1 for a flock flying
// one way.
double polarisation(const Simulation& sim) {
  Vec3 sum;
  for (const Vec3& u : sim.population("Bird").column<Vec3>("velocity")) sum = sum + heading(u);
  return std::sqrt(static_cast<double>(sum.dot(sum))) / static_cast<double>(sim.population("Bird").size());
}

// Local alignment: the mean cosine between the headings of two birds joined by a flock edge.
double localAlignment(const Simulation& sim) {
  auto v = sim.population("Bird").column<Vec3>("velocity");
  double sum = 0;
  const auto& edges = sim.graph("flock").edges();
  for (const GraphEdge& e : edges)  // no births or deaths: the id is the index
    sum += heading(v[e.from.value()]).dot(heading(v[e.to.value()]));
  return sum / static_cast<double>(edges.size());
}

TEST(ExpressionExamples, FlockingAlignsNeighbours) {
  Simulation sim(example("flocking.json"), {.seed = 11, .threads = 2});
  sim.initialise();
  double localBefore = localAlignment(sim), globalBefore = polarisation(sim);
  sim.run(150);
  double localAfter = localAlignment(sim), globalAfter = polarisation(sim);
  std::printf("local alignment %.3f -> %.3f, polarisation %.3f -> %.3f\n", localBefore, localAfter,
              globalBefore, globalAfter);
  EXPECT_LT(localBefore, 0.1);
  EXPECT_GT(localAfter, 0.9);
  EXPECT_GT(globalAfter, 3 * globalBefore);
  for (const Vec3& u : sim.population("Bird").column<Vec3>("velocity"))
    EXPECT_NEAR(std::sqrt(u.dot(u)), 1.0f, 1e-4f);  // speed kept at 1
}

}  // namespace
}  // namespace framework
