// The guided path tracer (`--integrator ala-path`): its guide is a density (it integrates to one
// and its samples follow it), and every weight it adds keeps the path tracer's estimate: on every
// benchmark scene its mean image agrees with the path tracer's within their noise, its light
// selection follows the agents and still converges, and the same seed gives the same image on
// any thread count. The furnaces and the leak scenes run it with the other integrators
// (furnace_test.cpp, leak_test.cpp).

#include <gtest/gtest.h>

#include <cmath>

#include "lighting/ala/ala_path_integrator.h"
#include "lighting/ala/casting.h"
#include "lighting/ala/guide_field.h"
#include "lighting/ala/swarm.h"
#include "lighting/app/registry.h"
#include "lighting/core/sampling.h"
#include "lighting/photon/photon_tracer.h"
#include "lighting/render/bsdf.h"
#include "tests/lighting/test_util.h"

namespace {

using lighting::GuideField;
using lighting::Vec3;

std::unique_ptr<lighting::Scene> benchmarkScene(const std::string& name) {
  return lighting::loadScene(testutil::sourcePath("scenes/" + name + ".json"));
}

// A guide field of 20,000 agents of the scene (no sensors: the irradiance is their density),
// and of its caustic photons if given.
GuideField agentsGuide(const lighting::Scene& scene, std::uint64_t seed,
                       const std::vector<lighting::Photon>* caustic = nullptr) {
  lighting::AlaSwarmOptions so;
  so.agents = 20000;
  so.seed = seed;
  so.deployOnly = {"irradiance"};
  lighting::AlaSwarm swarm;
  swarm.build(scene, so);
  GuideField guide;
  guide.build(scene, swarm.cast().agents, {}, nullptr, lighting::GuideFieldSettings{}, seed, caustic);
  return guide;
}

// The site of the surface point p (normal n) that has what `has` asks for: a site's voxel may hold
// the surface's point or one just off it, so points up to 0.3 along n are tried. Null if none.
template <typename Has>
const GuideField::Site* siteWith(const GuideField& guide, const Vec3& p, const Vec3& n, Has has) {
  for (float d = 0; d < 0.3f; d += 0.02f)
    if (const GuideField::Site* site = guide.find(p + n * d, n); site && has(*site)) return site;
  return nullptr;
}

TEST(AlaPathGuide, EachSiteDensityIntegratesToOneAndItsSamplesFollowIt) {
  auto scene = benchmarkScene("cornell-box");
  const GuideField guide = agentsGuide(*scene, 3);
  ASSERT_GT(guide.guidedSites(), 20u) << "sites " << guide.sites();
  // A point of the floor, the left wall and the back wall, where the light arrives from
  // everywhere but not evenly.
  int checked = 0;
  for (const auto& [p, n] :
       {std::pair{Vec3(2.0f, 0.0f, 4.8f), Vec3(0, 1, 0)}, std::pair{Vec3(5.56f, 2.7f, 2.8f), Vec3(-1, 0, 0)},
        std::pair{Vec3(2.78f, 2.7f, 5.592f), Vec3(0, 0, -1)}}) {
    const GuideField::Site* site =
        siteWith(guide, p, n, [](const GuideField::Site& s) { return s.guide != GuideField::kNone; });
    if (!site) continue;
    ++checked;
    const lighting::Frame frame(n);
    // Uniform hemisphere sampling: the mean of pdf / (1 / 2 pi) is the integral of the density.
    lighting::Sampler rng(5, lighting::RandomDomain::Bench, static_cast<std::uint64_t>(checked));
    const int samples = 200000;
    double integral = 0, importance = 0;
    for (int i = 0; i < samples; ++i) {
      const lighting::Vec2 u = rng.next2D();
      const float z = u.x, r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 2 * lighting::kPi * u.y;
      const Vec3 w = frame.toWorld(Vec3(r * std::cos(phi), r * std::sin(phi), z));
      integral += guide.pdf(*site, frame, w) * 2 * lighting::kPi;
      // Drawn from the guide: E[g / pdf] is the integral of g, for g = cos / pi (which is 1).
      const Vec3 s = guide.sample(*site, frame, rng.next1D(), rng.next2D());
      const float pdf = guide.pdf(*site, frame, s);
      ASSERT_GT(pdf, 0.0f);
      importance += dot(s, n) * lighting::kInvPi / pdf;
    }
    EXPECT_NEAR(integral / samples, 1.0, 0.01) << "site near " << p.x << " " << p.y << " " << p.z;
    EXPECT_NEAR(importance / samples, 1.0, 0.01) << "site near " << p.x << " " << p.y << " " << p.z;
  }
  EXPECT_GE(checked, 2);
}

// Does the ray from p along w reach a light through mirrors and glass alone?
bool reachesTheLightThroughMirrorsOrGlass(const lighting::Scene& scene, const Vec3& p, const Vec3& n,
                                          const Vec3& w) {
  lighting::SurfaceHit from;
  from.p = p;
  from.ng = from.ns = n;
  lighting::Ray ray = scene.spawnRay(from, w);
  for (int bounce = 0; bounce < 8; ++bounce) {
    lighting::SurfaceHit hit;
    if (!scene.intersect(ray, hit)) return false;
    if (hit.light >= 0) return bounce > 0;
    const lighting::Material& m = scene.materials[static_cast<std::size_t>(hit.material)];
    if (m.isDiffuse()) return false;
    lighting::BsdfSample bs;
    // Glass: the refracted way (the caustic under the ball), or the reflected one at total
    // internal reflection.
    if (!lighting::bsdfSample(m, hit, -ray.direction, lighting::Vec2{0.5f, 0.5f}, 0.9999f,
                              lighting::TransportMode::Radiance, bs))
      return false;
    ray = scene.spawnRay(hit, bs.wi);
  }
  return false;
}

TEST(AlaPathGuide, CausticLobesAreADensityAndFindTheBulbThroughTheMirrorAndTheGlass) {
  auto scene = benchmarkScene("caustics");
  const lighting::TracedPhotons photons =
      lighting::traceCausticPhotons(*scene, 300000, 4, scene->defaults.maxDepth, nullptr, nullptr);
  ASSERT_GT(photons.caustic.size(), 1000u);
  const GuideField guide = agentsGuide(*scene, 4, &photons.caustic);
  ASSERT_GT(guide.causticSites(), 50u) << "sites " << guide.sites();
  // The floor on a grid: where the mirror on the right wall and the glass ball throw the bulb's
  // light.
  lighting::Sampler rng(6, lighting::RandomDomain::Bench, 1);
  const Vec3 up(0, 1, 0);
  int sites = 0, checked = 0;
  double lobeHits = 0, cosineHits = 0, lobeDraws = 0;
  for (float x = 0.1f; x < 4.0f; x += 0.2f)
    for (float z = 0.1f; z < 4.0f; z += 0.2f) {
      const Vec3 p(x, 0.0f, z);
      const GuideField::Site* site =
          siteWith(guide, p, up, [](const GuideField::Site& s) { return s.lobes != GuideField::kNone; });
      if (!site) continue;
      ++sites;
      const lighting::Frame frame(up);
      const int draws = 400;
      for (int i = 0; i < draws; ++i) {
        const Vec3 w = guide.sampleCaustic(*site, p, rng.next1D(), rng.next2D());
        lobeHits += reachesTheLightThroughMirrorsOrGlass(*scene, p, up, w) ? 1 : 0;
        const Vec3 c = frame.toWorld(lighting::sampleCosineHemisphere(rng.next2D()));
        cosineHits += reachesTheLightThroughMirrorsOrGlass(*scene, p, up, c) ? 1 : 0;
      }
      lobeDraws += draws;
      // A density over the sphere whose samples follow it: drawn half uniformly over the sphere,
      // half from the lobes, with q the density of that draw, E[pdf / q] and E[(1 / 4 pi) / q]
      // are both 1 (each ratio is at most 2) only if the lobes' samples follow their density.
      if (checked < 6) {
        ++checked;
        const int samples = 100000;
        double integral = 0, sphere = 0;
        for (int i = 0; i < samples; ++i) {
          Vec3 w;
          if (rng.next1D() < 0.5f) {
            const lighting::Vec2 u = rng.next2D();
            const float zz = 1 - 2 * u.x, r = std::sqrt(std::max(0.0f, 1 - zz * zz)),
                        phi = 2 * lighting::kPi * u.y;
            w = Vec3(r * std::cos(phi), zz, r * std::sin(phi));
          } else {
            w = guide.sampleCaustic(*site, p, rng.next1D(), rng.next2D());
          }
          const double pdf = guide.causticPdf(*site, p, w);
          const double q = 0.5 / (4 * lighting::kPi) + 0.5 * pdf;
          integral += pdf / q;
          sphere += 1 / (4 * lighting::kPi) / q;
        }
        EXPECT_NEAR(integral / samples, 1.0, 0.02) << "site near " << x << " " << z;
        EXPECT_NEAR(sphere / samples, 1.0, 0.02) << "site near " << x << " " << z;
      }
    }
  ASSERT_GT(sites, 10);
  const double lobeShare = lobeHits / lobeDraws, cosineShare = cosineHits / lobeDraws;
  std::cout << "[ ala-path ] " << sites << " floor sites with caustic lobes: " << lobeShare
            << " of the lobes' directions reach the bulb through the mirror or the glass, " << cosineShare
            << " of the cosine's\n";
  EXPECT_GT(lobeShare, 0.1);
  EXPECT_GT(lobeShare, 20 * cosineShare);
}

// The flux the direct agents of a cast bring to the right room's floor (the doorway scene).
double rightFloorFlux(const lighting::Scene& scene, std::uint64_t seed,
                      const lighting::EmissionGuide* guide) {
  lighting::CastOptions co;
  co.agents = 20000;
  co.seed = seed;
  co.guide = guide;
  co.maxBounces = 0;
  double flux = 0;
  for (const lighting::CastAgent& a : lighting::castAgents(scene, co).agents)
    if (a.bounces == 0 && a.position.x > 4.0f && a.position.y < 0.01f) flux += lighting::luminance(a.power);
  return flux;
}

TEST(AlaPathGuide, AGuidedEmissionKeepsTheAgentsFluxDensity) {
  auto scene = benchmarkScene("two-rooms");
  ASSERT_EQ(scene->lights.size(), 1u);
  // Nine tenths of the casts in the first row of cells of the emission's numbers: far from the
  // lamp's own distribution, so that a wrong density would show.
  lighting::EmissionGuide guide;
  guide.cdf.assign(1, std::vector<float>(64));
  double sum = 0;
  for (int k = 0; k < 64; ++k) {
    sum += k < 8 ? 0.9 / 8 : 0.1 / 56;
    guide.cdf[0][static_cast<std::size_t>(k)] = static_cast<float>(sum);
  }
  guide.cdf[0].back() = 1.0f;
  const int runs = 6;
  double plain[runs], guided[runs];
  for (int r = 0; r < runs; ++r) {
    plain[r] = rightFloorFlux(*scene, 100 + r, nullptr);
    guided[r] = rightFloorFlux(*scene, 200 + r, &guide);
  }
  auto meanAndError = [](const double* v, int n, double& mean) {
    mean = 0;
    for (int i = 0; i < n; ++i) mean += v[i] / n;
    double var = 0;
    for (int i = 0; i < n; ++i) var += (v[i] - mean) * (v[i] - mean) / (n - 1);
    return std::sqrt(var / n);
  };
  double mp = 0, mg = 0;
  const double ep = meanAndError(plain, runs, mp), eg = meanAndError(guided, runs, mg);
  std::cout << "[ ala-path ] right floor's direct flux: plain " << mp << " +- " << ep << ", guided " << mg
            << " +- " << eg << "\n";
  ASSERT_GT(mp, 0.0);
  EXPECT_LE(std::fabs(mp - mg), 4.0 * std::sqrt(ep * ep + eg * eg));
  // The map's density integrates to 1 over the unit square and the guided numbers follow it.
  lighting::Sampler rng(8, lighting::RandomDomain::Bench, 1);
  double firstRow = 0, inverse = 0;
  const int samples = 100000;
  for (int i = 0; i < samples; ++i) {
    float density = 0;
    const lighting::Vec2 u = guide.map(0, rng.next2D(), density);
    firstRow += u.x < 0.125f ? 1 : 0;
    inverse += 1.0 / density;  // E[1 / density] over the guided numbers is the square's area, 1
  }
  EXPECT_NEAR(firstRow / samples, 0.9, 0.01);
  EXPECT_NEAR(inverse / samples, 1.0, 0.02);
}

struct Means {
  double value[3] = {0, 0, 0};
  double stderr2[3] = {0, 0, 0};  // the squared standard error of each
};

// The mean of each channel over two renders of different seeds, and its squared standard error
// from their difference (each pixel's noise is independent of the others').
Means meansOf(const lighting::Image& a, const lighting::Image& b) {
  Means m;
  const double n = static_cast<double>(a.pixels.size());
  for (int c = 0; c < 3; ++c) {
    double sum = 0, diff = 0, diff2 = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
      sum += 0.5 * (a.pixels[i][c] + b.pixels[i][c]);
      const double d = a.pixels[i][c] - b.pixels[i][c];
      diff += d;
      diff2 += d * d;
    }
    const double varD = diff2 / n - (diff / n) * (diff / n);
    m.value[c] = sum / n;
    m.stderr2[c] = varD / (4 * n);  // var((a + b) / 2) = var(a - b) / 4 per pixel
  }
  return m;
}

void expectSameMeans(const Means& path, const Means& guided, const std::string& what) {
  for (int c = 0; c < 3; ++c) {
    const double sigma = std::sqrt(path.stderr2[c] + guided.stderr2[c]);
    std::cout << "[ ala-path ] " << what << " channel " << c << ": path " << path.value[c] << ", ala-path "
              << guided.value[c] << ", sigma " << sigma << "\n";
    EXPECT_LE(std::fabs(path.value[c] - guided.value[c]), 4.0 * sigma + 1e-7) << what << ", channel " << c;
  }
}

lighting::RenderResult renderGuided(const lighting::Scene& scene, int size, int spp, std::uint64_t seed,
                                    int threads, const nlohmann::json& settings = nlohmann::json::object()) {
  auto integrator = lighting::makeIntegrator("ala-path", scene, nlohmann::json{{"agents", 6000}}, settings);
  return integrator->render(scene,
                            testutil::renderOptions(size, size, spp, seed, threads, scene.defaults.maxDepth));
}

class AlaPathOnEveryScene : public ::testing::TestWithParam<std::string> {};

TEST_P(AlaPathOnEveryScene, MeanImageAgreesWithThePathTracer) {
  auto scene = benchmarkScene(GetParam());
  const int size = 24, spp = 48;
  auto p1 = testutil::render(*scene, "path", size, size, spp, 101),
       p2 = testutil::render(*scene, "path", size, size, spp, 102);
  auto g1 = renderGuided(*scene, size, spp, 201, 0), g2 = renderGuided(*scene, size, spp, 202, 0);
  const Means path = meansOf(p1.image, p2.image), guided = meansOf(g1.image, g2.image);
  expectSameMeans(path, guided, GetParam());
  EXPECT_GT(g1.stats["guide"]["guided_directions"].get<std::uint64_t>(), 0u) << "no direction was guided";
  EXPECT_EQ(g1.rays.nonfiniteSamples, 0u);
}

INSTANTIATE_TEST_SUITE_P(BenchmarkScenes, AlaPathOnEveryScene,
                         ::testing::Values("cornell-box", "diffuse-room", "two-rooms", "caustics"));

TEST(AlaPath, LightSelectionFollowsTheAgentsAndTheImageStaysThePathTracers) {
  auto scene = lighting::loadScene(testutil::sourcePath("tests/lighting/data/two-lights.json"));
  ASSERT_EQ(scene->lights.size(), 2u);
  // The dim lamp is the right room's (index 1): by power the scene gives it a tenth.
  EXPECT_LT(scene->lightPmf(1), 0.15f);
  auto integrator = lighting::makeIntegrator("ala-path", *scene);
  auto r1 = integrator->render(*scene, testutil::renderOptions(24, 24, 48, 301, 0, scene->defaults.maxDepth));
  auto& guided = dynamic_cast<lighting::AlaPathIntegrator&>(*integrator);
  // On the right room's ceiling, which the bright lamp's light through the doorway cannot reach
  // (the doorway is below the lamp), the agents give the dim lamp far more than a tenth.
  const GuideField::Site* site = nullptr;
  for (float d = 0; d < 0.3f && !site; d += 0.02f)
    site = guided.guide().find(Vec3(1.5f, 2.0f - d, 0.5f), Vec3(0, -1, 0));
  ASSERT_NE(site, nullptr);
  const float* pmf = guided.guide().lightPmf(*site);
  ASSERT_NE(pmf, nullptr);
  std::cout << "[ ala-path ] right room ceiling: light probabilities " << pmf[0] << ", " << pmf[1]
            << " (scene " << scene->lightPmf(0) << ", " << scene->lightPmf(1) << ")\n";
  EXPECT_GT(pmf[1], 0.3f);
  EXPECT_NEAR(pmf[0] + pmf[1], 1.0f, 1e-5f);
  auto r2 = integrator->render(*scene, testutil::renderOptions(24, 24, 48, 302, 0, scene->defaults.maxDepth));
  auto p1 = testutil::render(*scene, "path", 24, 24, 48, 303),
       p2 = testutil::render(*scene, "path", 24, 24, 48, 304);
  expectSameMeans(meansOf(p1.image, p2.image), meansOf(r1.image, r2.image), "two lights");
}

TEST(AlaPath, UnguidedWithThePathTracersRouletteIsThePathTracer) {
  // No guided direction (nor caustic lobe), no shadow ray skipped, the throughput roulette: every
  // random number is drawn as the path tracer draws it, so the image is the path tracer's, bit
  // for bit, and so are its rays (a ray the roulette ends before it is traced is not counted).
  auto scene = benchmarkScene("cornell-box");
  const nlohmann::json off = {
      {"guide_share", 0}, {"caustic_share", 0}, {"roulette", "throughput"}, {"shadow_probability", 1}};
  auto guided = renderGuided(*scene, 32, 4, 17, 0, off);
  auto path = testutil::render(*scene, "path", 32, 32, 4, 17);
  ASSERT_EQ(guided.image.pixels.size(), path.image.pixels.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < path.image.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) differ += guided.image.pixels[i][c] != path.image.pixels[i][c];
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(guided.stats["guide"]["guided_directions"], 0);
  for (const char* kind : {"camera", "indirect", "shadow"})
    EXPECT_EQ(guided.stats["rays"][kind], path.stats["rays"][kind]) << kind;
}

TEST(AlaPath, RouletteAndSplittingKeepTheMean) {
  // The doorway scene with a narrow weight window: many paths are killed and many split.
  auto scene = benchmarkScene("two-rooms");
  const nlohmann::json narrow = {{"roulette_window", 1.5}, {"max_split", 4}, {"shadow_probability", 0.2}};
  auto g1 = renderGuided(*scene, 24, 48, 401, 0, narrow), g2 = renderGuided(*scene, 24, 48, 402, 0, narrow);
  auto p1 = testutil::render(*scene, "path", 24, 24, 48, 403),
       p2 = testutil::render(*scene, "path", 24, 24, 48, 404);
  const auto& roulette = g1.stats["roulette"];
  EXPECT_GT(roulette["killed"].get<std::uint64_t>(), 0u);
  EXPECT_GT(roulette["splits"].get<std::uint64_t>(), 0u);
  EXPECT_GT(g1.stats["guide"]["shadowed_sites"].get<std::uint64_t>(), 0u);
  EXPECT_GT(g1.stats["rays"]["shadow_skipped"].get<std::uint64_t>(), 0u);
  expectSameMeans(meansOf(p1.image, p2.image), meansOf(g1.image, g2.image), "two-rooms, window 1.5");
}

TEST(AlaPath, AGuidedSecondCastKeepsTheImageAndCastsAsMany) {
  auto scene = benchmarkScene("two-rooms");
  const nlohmann::json guidedCast = {{"guided_cast", 0.5}};
  auto g1 = renderGuided(*scene, 24, 48, 501, 0, guidedCast),
       g2 = renderGuided(*scene, 24, 48, 502, 0, guidedCast);
  auto p1 = testutil::render(*scene, "path", 24, 24, 48, 503),
       p2 = testutil::render(*scene, "path", 24, 24, 48, 504);
  EXPECT_EQ(g1.stats["ala"]["agents_cast"].get<std::uint64_t>(), 6000u);
  expectSameMeans(meansOf(p1.image, p2.image), meansOf(g1.image, g2.image), "two-rooms, guided cast");
  auto one = renderGuided(*scene, 24, 8, 505, 1, guidedCast),
       two = renderGuided(*scene, 24, 8, 505, 2, guidedCast);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < one.image.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) differ += one.image.pixels[i][c] != two.image.pixels[i][c];
  EXPECT_EQ(differ, 0u);
}

TEST(AlaPath, SameSeedSameImageOnOneAndTwoThreads) {
  auto scene = benchmarkScene("cornell-box");
  auto one = renderGuided(*scene, 32, 8, 7, 1), two = renderGuided(*scene, 32, 8, 7, 2);
  ASSERT_EQ(one.image.pixels.size(), two.image.pixels.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < one.image.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) differ += one.image.pixels[i][c] != two.image.pixels[i][c];
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(one.stats["guide"], two.stats["guide"]);
  EXPECT_EQ(one.stats["roulette"], two.stats["roulette"]);
}

TEST(AlaPath, StatsAndTheGuideLayer) {
  auto scene = benchmarkScene("cornell-box");
  auto integrator = lighting::makeIntegrator("ala-path", *scene, nlohmann::json{{"agents", 6000}});
  lighting::RenderOptions o = testutil::renderOptions(16, 16, 4, 9, 0, scene->defaults.maxDepth);
  o.aovs = lighting::AovSelection::parse("oracle");
  auto r = integrator->render(*scene, o);
  const auto& g = r.stats["guide"];
  EXPECT_GT(g["sites"].get<std::uint64_t>(), 0u);
  EXPECT_GT(g["guided_share"].get<double>(), 0.1);
  EXPECT_LT(g["guided_share"].get<double>(), 0.6);  // at most the selection probability, 0.5, and noise
  EXPECT_EQ(g["selection_probability"].get<double>(), 0.5);
  EXPECT_GT(r.stats["memory"]["guide_bytes"].get<std::uint64_t>(), 0u);
  for (const char* key : {"cast_s", "network_s", "deploy_s", "irradiance_refine_s", "guide_s"})
    EXPECT_TRUE(r.stats["time"].contains(key)) << key;
  // The glass ball: caustic photons landed, and their lobes drew some of the directions.
  EXPECT_GT(g["caustic_sites"].get<std::uint64_t>(), 0u);
  EXPECT_GE(g["caustic_lobes"].get<std::uint64_t>(), g["caustic_sites"].get<std::uint64_t>());
  EXPECT_GT(g["caustic_directions"].get<std::uint64_t>(), 0u);
  EXPECT_FLOAT_EQ(g["caustic_share"].get<float>(), 0.3f);
  for (const char* channel : {"guide_from_guide", "guide_from_caustic"}) {
    bool found = false;
    for (const auto& layer : r.aovs)
      if (layer.name == "oracle")
        found = std::find(layer.channels.begin(), layer.channels.end(), channel) != layer.channels.end();
    EXPECT_TRUE(found) << "the oracle layer has no " << channel << " channel";
  }
}

TEST(AlaPath, BadSettingsNameTheirKey) {
  auto scene = benchmarkScene("cornell-box");
  for (const auto& [key, value] : {std::pair<std::string, nlohmann::json>{"guide_share", 1.5},
                                   std::pair<std::string, nlohmann::json>{"roulette", "sometimes"},
                                   std::pair<std::string, nlohmann::json>{"caustic_share", 0.99},
                                   std::pair<std::string, nlohmann::json>{"caustic_lobes", -1},
                                   std::pair<std::string, nlohmann::json>{"caustic_kappa", 0.5},
                                   std::pair<std::string, nlohmann::json>{"guide_filter", 2},
                                   std::pair<std::string, nlohmann::json>{"roulette_min_survival", 0}}) {
    try {
      lighting::makeIntegrator("ala-path", *scene, nlohmann::json::object(), nlohmann::json{{key, value}});
      ADD_FAILURE() << key << " = " << value.dump() << " was accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("render.ala-path." + key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
