#include "lighting/ala/casting.h"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "lighting/core/interrupt.h"
#include "lighting/core/sampler.h"
#include "lighting/core/sampling.h"
#include "lighting/photon/camera_path.h"
#include "lighting/photon/emission.h"

namespace lighting {

namespace {
constexpr std::int64_t kBlock = 1024;

struct Part {
  std::vector<CastAgent> agents;
  std::uint64_t rays = 0;
  std::vector<std::uint64_t> perLight;
};

// The agent stored at `hit` reflected as a photon (casting.h): Russian roulette on the
// albedo, a cosine direction on the arriving side, stored at the next diffuse surface it lands
// on, for up to maxBounces reflections.
void reflect(const Scene& scene, const CastOptions& o, std::int64_t index, int light, SurfaceHit hit, Vec3 n,
             float travelled, Rgb power, Sampler& sampler, Part& out) {
  const std::int64_t casts = o.agents;
  for (int bounce = 1; bounce <= o.maxBounces; ++bounce) {
    const Material& m = scene.materials[static_cast<std::size_t>(hit.material)];
    const float survive = std::min(1.0f, maxComponent(m.albedo));
    const Vec2 u = sampler.next2D();
    if (!(sampler.next1D() < survive)) return;
    power = power * m.albedo / survive;
    const Vec3 dir = normalize(Frame(n).toWorld(sampleCosineHemisphere(u)));
    // Through mirrors and glass as a photon would go; an emitter or the outside ends it.
    SpecularWalk walk;
    const bool diffuse = walkToDiffuse(scene, scene.spawnRay(hit, dir), sampler, o.maxCrossings + 1, walk);
    out.rays += static_cast<std::uint64_t>(walk.segments);
    if (!diffuse) return;
    travelled += walk.distance;
    n = walk.n;
    const SurfaceHit next = walk.hit;
    power = power * walk.weight;
    out.agents.push_back({next.p, n, light, index + bounce * casts, 0, travelled, bounce, walk.wo, power});
    hit = next;
  }
}

// The first numbers a cast draws, in this order: its light, then its emission's position and
// direction (the sampler goes on from there).
struct EmissionNumbers {
  float uLight;
  Vec2 uPos, uDir;
};
EmissionNumbers drawEmission(Sampler& sampler) {
  EmissionNumbers e;
  e.uLight = sampler.next1D();
  e.uPos = sampler.next2D();
  e.uDir = sampler.next2D();
  return e;
}

void castOne(const Scene& scene, const CastOptions& o, std::int64_t index, Part& out) {
  Sampler sampler(o.seed, RandomDomain::Agent, static_cast<std::uint64_t>(index));
  const EmissionNumbers numbers = drawEmission(sampler);
  float pmf = 0;
  int light = scene.sampleLight(numbers.uLight, pmf);
  const Vec2 uPos = numbers.uPos;
  Vec2 uDir = numbers.uDir;
  if (light < 0 || !(pmf > 0)) return;
  float density = 1.0f;
  if (o.guide) uDir = o.guide->map(light, uDir, density);
  if (!(density > 0)) return;
  ++out.perLight[static_cast<std::size_t>(light)];
  LightEmission e = leaveLight(scene, light, uPos, uDir);
  Ray ray = e.ray;
  const Vec3 direction = ray.direction;
  const Rgb power = e.flux / (pmf * density * static_cast<float>(o.agents));
  float travelled = 0;
  int crossings = 0;
  // The first surface's agent, reflected once the straight clones are stored, so that the
  // agents stay in (path, crossings) order with the reflected ones after them.
  bool reflectFirst = false;
  SurfaceHit first;
  Vec3 firstNormal;
  float firstDistance = 0;
  while (crossings < o.maxCrossings) {
    SurfaceHit hit;
    ++out.rays;
    if (!scene.intersect(ray, hit) || hit.light >= 0) break;  // left the scene, or an emitter
    travelled += length(hit.p - ray.origin);
    const Material& m = scene.materials[static_cast<std::size_t>(hit.material)];
    if (m.isDiffuse()) {
      Vec3 n = dot(hit.ns, direction) < 0 ? hit.ns : -hit.ns;
      if (crossings > 0) {
        out.agents.push_back({hit.p, n, light, index, crossings, travelled, 0});  // a clone: no light
      } else {
        out.agents.push_back({hit.p, n, light, index, 0, travelled, 0, -direction, power});
        reflectFirst = true;
        first = hit;
        firstNormal = n;
        firstDistance = travelled;
      }
    }
    ++crossings;
    // The clone passes through the surface (paper 4.2: "like shadow photon").
    ray = scene.spawnRay(hit, direction);
    travelled += scene.offsetFor(hit.p);
  }
  if (reflectFirst && o.maxBounces > 0)
    reflect(scene, o, index, light, first, firstNormal, firstDistance, power, sampler, out);
}
}  // namespace

Vec2 castDirectionNumbers(std::uint64_t seed, std::int64_t index) {
  Sampler sampler(seed, RandomDomain::Agent, static_cast<std::uint64_t>(index));
  return drawEmission(sampler).uDir;
}

Vec2 EmissionGuide::map(int light, Vec2 u, float& density) const {
  density = 1.0f;
  if (light < 0 || static_cast<std::size_t>(light) >= cdf.size()) return u;
  const std::vector<float>& c = cdf[static_cast<std::size_t>(light)];
  if (c.empty()) return u;
  // u.x picks the cell (and, rescaled within it, the point's first coordinate), u.y the second.
  const auto it = std::upper_bound(c.begin(), c.end(), u.x);
  const std::size_t k = std::min(c.size() - 1, static_cast<std::size_t>(it - c.begin()));
  const float lo = k > 0 ? c[k - 1] : 0.0f, p = c[k] - lo;
  if (!(p > 0)) {
    density = 0.0f;
    return u;
  }
  density = p * static_cast<float>(c.size());
  const float rx = std::clamp((u.x - lo) / p, 0.0f, 0.99999994f);
  const int i = static_cast<int>(k) / cells, j = static_cast<int>(k) % cells;
  return {(static_cast<float>(i) + rx) / static_cast<float>(cells),
          (static_cast<float>(j) + u.y) / static_cast<float>(cells)};
}

CastResult castAgents(const Scene& scene, const CastOptions& o) {
  CastResult all;
  all.castPerLight.assign(scene.lights.size(), 0);
  if (o.agents <= 0 || scene.lights.empty()) return all;
  const std::int64_t first = std::clamp<std::int64_t>(o.first, 0, o.agents);
  const std::int64_t last = o.end < 0 ? o.agents : std::clamp<std::int64_t>(o.end, first, o.agents);
  all.cast = static_cast<std::uint64_t>(last - first);
  // Blocks of kBlock casts from `first` (a range's blocks; the join is in cast order anyway).
  const std::int64_t blocks = (last - first + kBlock - 1) / kBlock;
  std::vector<Part> parts(static_cast<std::size_t>(blocks));
  tbb::parallel_for(std::int64_t{0}, blocks, [&](std::int64_t b) {
    throwIfStopped(o.stop, "casting the agents");
    Part& part = parts[static_cast<std::size_t>(b)];
    part.perLight.assign(scene.lights.size(), 0);
    std::int64_t end = std::min(last, first + (b + 1) * kBlock);
    for (std::int64_t i = first + b * kBlock; i < end; ++i) castOne(scene, o, i, part);
  });
  std::size_t n = 0;
  for (const Part& p : parts) n += p.agents.size();
  all.agents.reserve(n);
  for (Part& p : parts) {
    all.agents.insert(all.agents.end(), p.agents.begin(), p.agents.end());
    all.rays += p.rays;
    for (std::size_t l = 0; l < p.perLight.size(); ++l) all.castPerLight[l] += p.perLight[l];
    p = Part();
  }
  return all;
}

void appendCasts(CastResult& all, CastResult&& part) {
  all.agents.insert(all.agents.end(), part.agents.begin(), part.agents.end());
  all.cast += part.cast;
  all.rays += part.rays;
  all.castPerLight.resize(std::max(all.castPerLight.size(), part.castPerLight.size()), 0);
  for (std::size_t l = 0; l < part.castPerLight.size(); ++l) all.castPerLight[l] += part.castPerLight[l];
  part = CastResult();
}

}  // namespace lighting
