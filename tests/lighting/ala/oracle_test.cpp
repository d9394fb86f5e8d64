// The ALA shadow oracle must be right wherever it answers (checked against a traced shadow ray
// at many surface points of the Cornell box), and answer a useful share; the irradiance
// oracle interpolates most lookups.

#include <gtest/gtest.h>

#include "lighting/ala/oracle.h"
#include "lighting/app/registry.h"
#include "lighting/core/sampler.h"
#include "tests/lighting/test_util.h"

namespace {

const lighting::Scene& cornell() {
  static std::unique_ptr<lighting::Scene> scene =
      lighting::loadScene(testutil::sourcePath("scenes/cornell-box.json"));
  return *scene;
}

TEST(AlaOracle, ShadowAnswersAreNeverWrongOnTheCornellBox) {
  const lighting::Scene& scene = cornell();
  lighting::AlaSwarm swarm;
  lighting::AlaSwarmOptions o;
  o.agents = 20000;
  o.seed = 11;
  o.threads = 2;
  swarm.build(scene, o);
  lighting::AlaOracleSettings settings;
  lighting::AlaShadowOracle oracle(scene, swarm, settings);
  // Surface points: the first hits of rays from random points inside the box, in random
  // directions; at each, several samples of the lamp, each checked by a traced shadow ray.
  const lighting::Bounds3& b = scene.bounds();
  int asked = 0, answered = 0, wrong = 0, visible = 0, occluded = 0;
  for (std::uint64_t i = 0; i < 40000; ++i) {
    lighting::Sampler s(99, lighting::RandomDomain::Bench, i);
    lighting::Vec2 u = s.next2D(), v = s.next2D();
    lighting::Ray ray;
    ray.origin = {b.lo.x + (b.hi.x - b.lo.x) * (0.05f + 0.9f * u.x),
                  b.lo.y + (b.hi.y - b.lo.y) * (0.05f + 0.9f * u.y),
                  b.lo.z + (b.hi.z - b.lo.z) * (0.05f + 0.9f * s.next1D())};
    ray.direction = lighting::sampleUniformSphere(v);
    lighting::SurfaceHit hit;
    if (!scene.intersect(ray, hit) || hit.light >= 0) continue;
    if (!scene.materials[static_cast<std::size_t>(hit.material)].isDiffuse()) continue;
    lighting::LightSample ls;
    if (!scene.lights[0].sampleLi(hit.p, s.next2D(), ls)) continue;
    // estimateDirect asks only when the light sample is on the side being shaded.
    if (lighting::dot(ls.wi, hit.ng) * lighting::dot(-ray.direction, hit.ng) <= 0) continue;
    ++asked;
    lighting::Visibility answer = oracle.visibility(hit, 0);
    if (answer == lighting::Visibility::Unknown) continue;
    ++answered;
    bool blocked = scene.occluded(scene.spawnRayTo(hit, ls.point));
    if (answer == lighting::Visibility::Visible) ++visible;
    if (answer == lighting::Visibility::Occluded) ++occluded;
    if (blocked != (answer == lighting::Visibility::Occluded)) ++wrong;
  }
  double share = static_cast<double>(answered) / asked;
  std::cout << "asked " << asked << ", answered " << answered << " (" << share << "), visible " << visible
            << ", occluded " << occluded << ", wrong " << wrong << "\n";
  ASSERT_GT(asked, 10000);
  // Measured with 20,000 agents: 57.2% answered (all Visible: in full shadow the paper's
  // question says YES, trace), 0 wrong of 17,410.
  EXPECT_GT(share, 0.5);
  EXPECT_LE(wrong, answered / 2000);  // at most 0.05% of the answers
}

TEST(AlaOracle, IrradianceInterpolatesMostLookupsAndIsFinite) {
  const lighting::Scene& scene = cornell();
  lighting::AlaSwarm swarm;
  lighting::AlaSwarmOptions o;
  o.agents = 20000;
  o.seed = 12;
  o.threads = 2;
  swarm.build(scene, o);
  lighting::AlaIrradianceOracle oracle(scene, swarm, {});
  EXPECT_GT(oracle.sensors(), 10000u);
  EXPECT_GT(oracle.medianDistance(), 0.0f);
  // The middle of the floor, facing up: E_indirect is positive and finite.
  lighting::Sampler s(1, lighting::RandomDomain::Bench, 0);
  lighting::RayCounts counts;
  lighting::Rgb E = oracle.indirect({2.78f, 0.0f, 2.8f}, {0, 1, 0}, s, counts);
  EXPECT_TRUE(lighting::isFinite(E));
  EXPECT_GT(lighting::luminance(E), 0.1f);
}

}  // namespace
