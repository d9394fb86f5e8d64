// The rays a site of the guide field traces while it is built (guide_field.h): its guide rays,
// which read the sites where they land, and its shadow probes.
#include "lighting/ala/guide_field.h"

#include <algorithm>
#include <cmath>

#include "lighting/core/sampler.h"
#include "lighting/render/bsdf.h"

namespace lighting {

namespace {
// Mirrors and glass a guide ray is followed through.
constexpr int kGuideSpecularBounces = 6;
}  // namespace

std::vector<double> GuideField::tracedRadiance(const Scene& scene, const Vec3& p, const Vec3& n,
                                               std::uint64_t seed, std::size_t site, bool throughSpecular,
                                               std::uint64_t& rays) const {
  const int cellCount = cells();
  std::vector<double> radiance(static_cast<std::size_t>(cellCount), 0.0);
  const Frame frame(n);
  SurfaceHit from;
  from.p = p;
  from.ng = from.ns = n;
  Sampler rng(seed, RandomDomain::Guide, site);
  for (int c = 0; c < cellCount; ++c) {
    const int j = c / settings_.phiCells, k = c % settings_.phiCells;
    for (int r = 0; r < settings_.raysPerCell; ++r) {
      // Uniform in (sin^2 theta, phi) within the cell: cosine-distributed, so each cell's mean
      // radiance is in proportion to its share of the cosine-weighted irradiance.
      const Vec2 u = rng.next2D();
      const float sin2 = (static_cast<float>(j) + u.x) / static_cast<float>(settings_.thetaCells);
      const float sinTheta = std::sqrt(sin2), cosTheta = std::sqrt(std::max(0.0f, 1.0f - sin2));
      const float phi = 2.0f * kPi * (static_cast<float>(k) + u.y) / static_cast<float>(settings_.phiCells);
      Ray ray = scene.spawnRay(
          from, frame.toWorld(Vec3(sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta)));
      Rgb throughput(1.0f);
      double L = 0;
      for (int bounce = 0; bounce <= kGuideSpecularBounces; ++bounce) {
        SurfaceHit hit;
        ++rays;
        if (!scene.intersect(ray, hit)) break;
        const Vec3 wo = -ray.direction;
        if (hit.light >= 0) {
          // Straight from the light: next-event estimation finds it; through mirrors and glass
          // it does not, and the guide points there.
          if (bounce > 0 && throughSpecular)
            L = luminance(throughput * scene.lights[static_cast<std::size_t>(hit.light)].emitted(hit.ng, wo));
          break;
        }
        const Material& m = scene.materials[static_cast<std::size_t>(hit.material)];
        if (m.isDiffuse()) {
          const Vec3 hn = dot(hit.ns, wo) < 0 ? -hit.ns : hit.ns;
          const std::uint32_t index = lookup(key(hit.p, hn));  // the build's table: slots_ comes after
          const Site* at = index == kNone ? nullptr : &sites_[index];
          if (at && at->irradiance > 0) L = luminance(throughput * m.albedo) * kInvPi * at->irradiance;
          break;
        }
        BsdfSample bs;
        if (!bsdfSample(m, hit, wo, rng.next2D(), rng.next1D(), TransportMode::Radiance, bs)) break;
        throughput *= bs.weight;
        ray = scene.spawnRay(hit, bs.wi);
      }
      radiance[static_cast<std::size_t>(c)] += L;
    }
  }
  return radiance;
}

bool GuideField::inShadow(const Scene& scene, const Vec3& p, const Vec3& n, float cellWorld,
                          std::uint64_t seed, std::size_t site) const {
  const Frame frame(n);
  Sampler rng(seed, RandomDomain::Guide, (std::uint64_t{1} << 48) + site);
  SurfaceHit from;
  from.ng = from.ns = n;
  for (int i = 0; i < settings_.shadowProbes; ++i) {
    const Vec2 j = rng.next2D();
    from.p = p + frame.s * ((j.x - 0.5f) * cellWorld) + frame.t * ((j.y - 0.5f) * cellWorld);
    float pmf = 0;
    const int light = scene.sampleLight(rng.next1D(), pmf);
    const Vec2 u = rng.next2D();
    if (light < 0) return true;
    LightSample ls;
    if (!scene.lights[static_cast<std::size_t>(light)].sampleLi(from.p, u, ls) || !(ls.pdf > 0)) continue;
    if (dot(ls.wi, n) <= 0) continue;  // behind the surface: no light from there
    if (!scene.occluded(scene.spawnRayTo(from, ls.point))) return false;
  }
  return true;
}

}  // namespace lighting
