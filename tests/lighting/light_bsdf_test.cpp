// Unit tests of light sampling densities and the BSDFs: the estimators' building blocks.

#include "lighting/core/sampler.h"
#include "lighting/render/bsdf.h"
#include "lighting/scene/light.h"
#include "tests/lighting/test_util.h"

namespace {

using namespace lighting;

TEST(LightSampling, SphereLightSolidAngleFromInverseDensity) {
  // E[1 / pdf] over sampled directions equals the solid angle the sphere subtends.
  Light l = Light::sphere("s", Vec3(0, 0, 5), 1.0f, Rgb(1.0f));
  Vec3 p(0, 0, 0);
  double sum = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    Sampler s(1, RandomDomain::Bench, static_cast<std::uint64_t>(i));
    LightSample ls;
    ASSERT_TRUE(l.sampleLi(p, s.next2D(), ls));
    sum += 1.0 / ls.pdf;
    // The sampled point lies on the sphere and the density agrees with pdfLi.
    EXPECT_NEAR(length(ls.point - l.center()), 1.0f, 1e-4f);
    EXPECT_NEAR(l.pdfLi(p, ls.wi, ls.distance, ls.normal), ls.pdf, 1e-3f * ls.pdf);
  }
  double expected = 2.0 * kPi * (1.0 - std::sqrt(1.0 - 1.0 / 25.0));
  EXPECT_NEAR(sum / n, expected, 1e-4 * expected);
}

TEST(LightSampling, TinyDistantSphereKeepsItsPrecision) {
  // cos(thetaMax) rounds to 1 in float here; the 1 - cos form must not.
  Light l = Light::sphere("s", Vec3(0, 0, 1e4f), 1e-2f, Rgb(1.0f));
  Sampler s(1, RandomDomain::Bench, 0);
  LightSample ls;
  ASSERT_TRUE(l.sampleLi(Vec3(0.0f), s.next2D(), ls));
  double expected = 1.0 / (kPi * 1e-12);  // 1 / (pi (r/d)^2) for a small cone
  EXPECT_NEAR(ls.pdf / expected, 1.0, 1e-3);
  EXPECT_TRUE(std::isfinite(ls.pdf));
}

TEST(LightSampling, QuadLightIrradianceMatchesFormFactor) {
  // A unit square light straight above at height 1: the irradiance at the centre below is
  // L * (the form-factor integral) = L * 4 * atan-based closed form for a square.
  Light l = Light::quad("q", Vec3(-0.5f, 1, -0.5f), Vec3(1, 0, 0), Vec3(0, 0, 1), Rgb(1.0f), false);
  // The quad's normal is cross(u, v) = (0, -1, 0): facing down, towards the receiver.
  Vec3 p(0, 0, 0), n(0, 1, 0);
  double sum = 0;
  const int count = 200000;
  for (int i = 0; i < count; ++i) {
    Sampler s(2, RandomDomain::Bench, static_cast<std::uint64_t>(i));
    LightSample ls;
    if (l.sampleLi(p, s.next2D(), ls)) sum += ls.radiance.x * std::max(0.0f, dot(ls.wi, n)) / ls.pdf;
  }
  // Closed form for a square of side a at height h, centred: E = 4 L [ a/(2 sqrt(a^2/4+h^2)) *
  // atan(a / (2 sqrt(a^2/4+h^2))) ] with a = 1, h = 1 (from the rectangle form factor).
  double q = std::sqrt(0.25 + 1.0);
  double expected = 4.0 * (0.5 / q) * std::atan(0.5 / q);
  EXPECT_NEAR(sum / count, expected, 0.005 * expected);
}

TEST(LightSampling, EmittedFluxMatchesAreaTimesPiTimesRadiance) {
  Light s = Light::sphere("s", Vec3(0.0f), 2.0f, Rgb(3.0f));
  EXPECT_NEAR(s.flux().x, 3.0 * kPi * 4.0 * kPi * 4.0, 1e-3);
  Light p = Light::point("p", Vec3(0.0f), Rgb(2.0f));
  EXPECT_NEAR(p.flux().x, 8.0 * kPi, 1e-4);
}

SurfaceHit flatHit() {
  SurfaceHit h;
  h.p = Vec3(0.0f);
  h.ng = h.ns = Vec3(0, 0, 1);
  return h;
}

TEST(Bsdf, FresnelAtNormalIncidenceAndTotalInternalReflection) {
  EXPECT_NEAR(fresnelDielectric(1.0f, 1.0f / 1.5f), 0.04f, 1e-5f);
  EXPECT_NEAR(fresnelDielectric(1.0f, 1.5f), 0.04f, 1e-5f);
  EXPECT_EQ(fresnelDielectric(0.2f, 1.5f), 1.0f);  // beyond the critical angle from inside
}

TEST(Bsdf, GlassRefractionObeysSnellAndRadianceScaling) {
  Material glass;
  glass.type = MaterialType::Glass;
  glass.ior = 1.5f;
  SurfaceHit h = flatHit();
  Vec3 wo = normalize(Vec3(0.5f, 0, 1));
  BsdfSample bs;
  ASSERT_TRUE(bsdfSample(glass, h, wo, {0.5f, 0.5f}, 0.99f, TransportMode::Radiance, bs));  // refract
  ASSERT_TRUE(bs.transmitted);
  float sinO = std::sqrt(1 - wo.z * wo.z), sinT = std::sqrt(1 - bs.wi.z * bs.wi.z);
  EXPECT_NEAR(sinO, 1.5f * sinT, 1e-5f);
  EXPECT_LT(bs.wi.z, 0);
  EXPECT_NEAR(bs.weight.x, 1.0f / 2.25f, 1e-6f);  // radiance compresses entering glass
  ASSERT_TRUE(bsdfSample(glass, h, wo, {0.5f, 0.5f}, 0.99f, TransportMode::Importance, bs));
  EXPECT_NEAR(bs.weight.x, 1.0f, 1e-6f);  // flux does not
}

TEST(Bsdf, DiffuseSamplingMatchesEvaluation) {
  Material m;
  m.albedo = Rgb(0.6f);
  SurfaceHit h = flatHit();
  Vec3 wo = normalize(Vec3(0.2f, 0.1f, 1));
  double mean = 0;
  for (int i = 0; i < 1000; ++i) {
    Sampler s(3, RandomDomain::Bench, static_cast<std::uint64_t>(i));
    BsdfSample bs;
    ASSERT_TRUE(bsdfSample(m, h, wo, s.next2D(), s.next1D(), TransportMode::Radiance, bs));
    Rgb f = bsdfEvalCos(m, h, wo, bs.wi);
    float pdf = bsdfPdf(m, h, wo, bs.wi);
    EXPECT_NEAR(f.x / pdf, bs.weight.x, 1e-4f);
    mean += bs.weight.x;
  }
  EXPECT_NEAR(mean / 1000, 0.6, 1e-5);
  // No reflection through the surface.
  EXPECT_EQ(bsdfEvalCos(m, h, wo, Vec3(0, 0, -1)).x, 0.0f);
}

}  // namespace

// The pixel positions (lighting/core/sampler.h: sobol2D): each power-of-two prefix of a pixel's
// samples puts one point in every elementary interval of its size, whatever the scramble.
TEST(PixelSamples, EveryPowerOfTwoPrefixIsStratified) {
  for (std::uint64_t scramble : {std::uint64_t{0}, std::uint64_t{0x9e3779b97f4a7c15ull}, ~std::uint64_t{0}}) {
    for (int log2n = 0; log2n <= 8; ++log2n) {
      const int n = 1 << log2n;
      for (int lx = 0; lx <= log2n; ++lx) {  // intervals of 2^lx x 2^(log2n - lx) cells
        const int cx = 1 << lx, cy = n / cx;
        std::vector<int> hits(static_cast<std::size_t>(n), 0);
        for (int i = 0; i < n; ++i) {
          const lighting::Vec2 p = lighting::sobol2D(static_cast<std::uint32_t>(i), scramble);
          ASSERT_GE(p.x, 0.0f);
          ASSERT_LT(p.x, 1.0f);
          ASSERT_GE(p.y, 0.0f);
          ASSERT_LT(p.y, 1.0f);
          ++hits[static_cast<std::size_t>(static_cast<int>(p.y * cy) * cx + static_cast<int>(p.x * cx))];
        }
        for (int h : hits) ASSERT_EQ(h, 1) << n << " points, " << cx << " x " << cy << " cells";
      }
    }
  }
  // Two scrambles give two different point sets.
  EXPECT_NE(lighting::sobol2D(1, 0).x, lighting::sobol2D(1, 0x12345678ull).x);
}
