// The gold miner (Algorithm 1 with our reading): it terminates within its bounds, deploys more
// sensors where readings are interesting, and its model-file parameters are read strictly.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "lighting/app/registry.h"
#include "framework/core/strict_json.h"
#include "lighting/ala/swarm.h"
#include "tests/lighting/test_util.h"

namespace {

const lighting::Scene& cornell() {
  static std::unique_ptr<lighting::Scene> scene =
      lighting::loadScene(testutil::sourcePath("scenes/cornell-box.json"));
  return *scene;
}

std::string modelText() {
  std::ifstream in(std::string(ALA_SOURCE_DIR) + "/lighting/ala/ala_model.json");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AlaGoldMiner, TerminatesWithinItsBoundsOnTheCornellBox) {
  lighting::AlaSwarm swarm;
  lighting::AlaSwarmOptions o;
  o.agents = 3000;
  o.seed = 2;
  o.threads = 2;
  swarm.build(cornell(), o);
  const auto& pop = swarm.agents();
  const auto& sensors = pop.sensors();
  ASSERT_GT(pop.size(), 2000u);  // the box is open at the front: some rays leave it
  auto deployed = pop.column<std::int32_t>("sensors");
  std::size_t total = 0;
  int most = 0;
  std::size_t kindTotals[4] = {0, 0, 0, 0};
  double kindValues[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < pop.size(); ++i) {
    int perKind[4] = {0, 0, 0, 0};
    for (std::uint32_t s = sensors.begin(i); s < sensors.end(i); ++s) {
      ++perKind[sensors.kinds()[s]];
      ++kindTotals[sensors.kinds()[s]];
      kindValues[sensors.kinds()[s]] += sensors.values()[s];
    }
    for (int k = 0; k < 4; ++k) EXPECT_LE(perKind[k], 6);
    EXPECT_LE(sensors.count(i), 20u);
    EXPECT_EQ(static_cast<std::size_t>(deployed[i]), sensors.count(i));
    total += sensors.count(i);
    most = std::max(most, deployed[i]);
  }
  EXPECT_EQ(total, sensors.size());
  // Agents do choose: some deploy many sensors, the mean is well below the bound.
  double mean = static_cast<double>(total) / pop.size();
  EXPECT_GT(mean, 4.0);
  EXPECT_LT(mean, 19.0);
  EXPECT_GE(most, 15);
  // Every sensor value is finite (the guards hold).
  for (float v : sensors.values()) EXPECT_TRUE(std::isfinite(v));
  std::cout << "agents " << pop.size() << ", sensors " << total << ", mean " << mean
            << "; per kind (count, mean value):";
  for (int k = 0; k < 4; ++k)
    std::cout << " " << kindTotals[k] << " " << kindValues[k] / std::max<std::size_t>(1, kindTotals[k]);
  std::cout << "\n";
}

TEST(AlaGoldMiner, ATypoInAParameterIsAnErrorNamingItsPath) {
  std::string text = modelText();
  auto at = text.find("\"cost\"");
  ASSERT_NE(at, std::string::npos);
  std::string typo = text;
  typo.replace(at, 6, "\"cots\"");
  auto dir = testutil::tempDir("ala-gold-miner-typo");
  std::string file = testutil::writeFile(dir / "model.json", typo);
  lighting::AlaSwarm swarm;
  lighting::AlaSwarmOptions o;
  o.agents = 100;
  o.modelFile = file;
  try {
    swarm.build(cornell(), o);
    FAIL() << "expected an error";
  } catch (const framework::json::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("behaviours[0].parameters"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cost"), std::string::npos) << e.what();
  }
}

TEST(AlaGoldMiner, ABadValueIsAnErrorNamingItsPath) {
  std::string text = modelText();
  auto at = text.find("\"gamma0\": ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find(',', at) - at, "\"gamma0\": -1");
  auto dir = testutil::tempDir("ala-gold-miner-bad");
  std::string file = testutil::writeFile(dir / "model.json", text);
  lighting::AlaSwarm swarm;
  lighting::AlaSwarmOptions o;
  o.agents = 100;
  o.modelFile = file;
  try {
    swarm.build(cornell(), o);
    FAIL() << "expected an error";
  } catch (const framework::json::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("behaviours[0].parameters.gamma0"), std::string::npos) << e.what();
  }
}

TEST(AlaGoldMiner, RetunedWithoutRecompilingOneSensorPerKind) {
  std::string text = modelText();
  auto at = text.find("\"max_sensors_per_kind\": 6");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 25, "\"max_sensors_per_kind\": 1");
  auto dir = testutil::tempDir("ala-gold-miner-retune");
  lighting::AlaSwarm swarm;
  lighting::AlaSwarmOptions o;
  o.agents = 500;
  o.modelFile = testutil::writeFile(dir / "model.json", text);
  swarm.build(cornell(), o);
  const auto& sensors = swarm.agents().sensors();
  for (std::size_t i = 0; i < swarm.agents().size(); ++i) EXPECT_LE(sensors.count(i), 4u);
}

}  // namespace
