// The caustic lobes of the guide field (guide_field.h): each caustic photon's way back to the
// light, and the von Mises-Fisher mixture a vertex near a site draws its directions from.
#include <algorithm>
#include <cmath>

#include "lighting/ala/guide_field.h"
#include "lighting/render/bsdf.h"

namespace lighting {

namespace {
constexpr int kLobeSpecularBounces = 8;  // mirrors and glass a caustic lobe's way back crosses
constexpr float kMaxLobeKappa = 1e5f;    // a lobe no narrower than about 0.2 degrees
// Farther than 1 - this / kappa in cosine from its mean, a lobe adds less than e^-this of its
// peak: its density there is not summed.
constexpr float kLobeCutOff = 30.0f;

// A von Mises-Fisher lobe's normalisation, kappa / (2 pi (1 - e^(-2 kappa))).
float vmfNorm(float kappa) {
  return static_cast<float>(kappa / (2.0 * kPi * -std::expm1(-2.0 * static_cast<double>(kappa))));
}
}  // namespace

// A caustic photon's lobe: its way back from where it landed, along the direction it arrived
// from, through mirrors and glass (refracting where it can, then, failing a light, reflecting
// at glass) to the light. Through mirrors alone the light's mirror image is where every nearby
// point sees that light: the lobe points there, as narrow as the light looks from that far.
// Through glass the lobe points at the first surface the way back meets (where the photon left
// the glass), with the settings' concentration. False when no way back reaches a light.
bool GuideField::causticLobe(const Scene& scene, const Photon& ph, std::uint64_t& rays, Lobe& lobe) const {
  for (const float uLobe : {0.9999f, 0.0f}) {
    SurfaceHit from;
    from.p = ph.position;
    from.ng = from.ns = ph.normal;
    Ray ray = scene.spawnRay(from, ph.wi);
    double travelled = 0;
    bool glass = false;
    Vec3 first;
    for (int bounce = 0; bounce <= kLobeSpecularBounces; ++bounce) {
      SurfaceHit hit;
      ++rays;
      if (!scene.intersect(ray, hit)) break;
      travelled += static_cast<double>(length(hit.p - ray.origin));
      if (bounce == 0) first = hit.p;
      if (hit.light >= 0) {
        if (bounce == 0) break;  // straight from the light: not a caustic photon's way
        const Light& l = scene.lights[static_cast<std::size_t>(hit.light)];
        const float kappa = std::max(1.0f, settings_.causticKappa);
        if (glass) {
          lobe.source = first;
          lobe.kappa = kappa;
        } else {
          lobe.source = ph.position + ph.wi * static_cast<float>(travelled);
          const float radius = l.radius() > 0 ? l.radius() : std::sqrt(l.area() / kPi);
          const float angle = radius / static_cast<float>(std::max(travelled, 1e-6));
          lobe.kappa = std::clamp(2.0f / std::max(angle * angle, 1e-12f), kappa, kMaxLobeKappa);
        }
        lobe.norm = vmfNorm(lobe.kappa);
        lobe.cut = 1.0f - kLobeCutOff / lobe.kappa;
        return true;
      }
      const Material& m = scene.materials[static_cast<std::size_t>(hit.material)];
      if (m.isDiffuse()) break;
      glass = glass || m.type == MaterialType::Glass;
      BsdfSample bs;
      if (!bsdfSample(m, hit, -ray.direction, Vec2{0.5f, 0.5f}, uLobe, TransportMode::Importance, bs)) break;
      ray = scene.spawnRay(hit, bs.wi);
    }
  }
  return false;
}

Vec3 GuideField::sampleCaustic(const Site& site, const Vec3& x, float uLobe, Vec2 u) const {
  const Lobe* lobes = lobes_.data() + site.lobes;
  const Lobe* end = lobes + site.lobeCount;
  const Lobe* l = std::lower_bound(lobes, end, uLobe, [](const Lobe& a, float v) { return a.cdf <= v; });
  if (l == end) l = end - 1;
  const Vec3 mean = normalize(l->source - x);
  // A von Mises-Fisher lobe about `mean`: cos theta = 1 + log(u + (1 - u) e^(-2 kappa)) / kappa.
  const float kappa = l->kappa;
  const float w = std::clamp(
      1.0f + std::log(std::max(1e-30f, u.x + (1.0f - u.x) * std::exp(-2.0f * kappa))) / kappa, -1.0f, 1.0f);
  const float r = std::sqrt(std::max(0.0f, 1.0f - w * w)), phi = 2.0f * kPi * u.y;
  return normalize(Frame(mean).toWorld(Vec3(r * std::cos(phi), r * std::sin(phi), w)));
}

float GuideField::causticPdf(const Site& site, const Vec3& x, const Vec3& wi) const {
  const Lobe* lobes = lobes_.data() + site.lobes;
  float sum = 0, before = 0;
  for (std::uint32_t i = 0; i < site.lobeCount; ++i) {
    const Lobe& l = lobes[i];
    const float share = l.cdf - before;
    before = l.cdf;
    const Vec3 d = l.source - x;
    const float len2 = dot(d, d), along = dot(d, wi);
    // Beyond the lobe's cut-off (in cosine from its mean): skipped, tested without a square root
    // (along / |d| < cut).
    const float cut = l.cut;
    if (!(len2 > 0) || (cut > 0 && (along <= 0 || along * along < cut * cut * len2))) continue;
    const float c = along / std::sqrt(len2);
    sum += share * l.norm * std::exp(l.kappa * (c - 1.0f));
  }
  return sum;
}

}  // namespace lighting
