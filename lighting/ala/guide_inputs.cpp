#include "lighting/ala/guide_inputs.h"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "lighting/ala/distributed_cast.h"
#include "lighting/core/sampler.h"
#include "lighting/render/bsdf.h"

namespace lighting {

namespace {
constexpr int kCameraSpecularBounces = 8;  // mirrors and glass a camera point's path goes through
constexpr int kEmissionCells = 8;          // the guided cast's cells per emission number
constexpr std::uint64_t kGuidedCastSeed = 0x5851f42d4c957f2dull;  // the second cast's seed: seed ^ this

// The emission guide of a second cast: each light's emission-direction cells (castDirectionNumbers)
// weighted by the flux of the first cast's agents (direct and reflected) that landed in a voxel
// (edge `cellWorld`) holding one of the camera's points, mixed half and half with the even share;
// a light none of whose agents landed there keeps its own emission.
EmissionGuide emissionGuide(const Scene& scene, const std::vector<CastAgent>& agents, std::int64_t casts,
                            std::uint64_t seed, const std::vector<GuideField::SurfacePoint>& points,
                            float cellWorld, int cells) {
  const Vec3 lo = scene.bounds().lo - Vec3(cellWorld);
  auto voxel = [&](const Vec3& p) {
    const Vec3 q = (p - lo) * (1.0f / cellWorld);
    auto axis = [](float v) { return static_cast<std::uint64_t>(std::clamp(v, 0.0f, 2097151.0f)); };
    return axis(q.x) << 42 | axis(q.y) << 21 | axis(q.z);
  };
  std::vector<std::uint64_t> seen;
  seen.reserve(points.size());
  for (const auto& pt : points) seen.push_back(voxel(pt.p));
  std::sort(seen.begin(), seen.end());
  EmissionGuide g;
  g.cells = cells;
  const std::size_t n = static_cast<std::size_t>(cells * cells);
  std::vector<std::vector<double>> weight(scene.lights.size(), std::vector<double>(n, 0.0));
  for (const CastAgent& a : agents) {
    if (isBlack(a.power) || a.light < 0 || !std::binary_search(seen.begin(), seen.end(), voxel(a.position)))
      continue;
    const Vec2 u = castDirectionNumbers(seed, a.path % casts);
    const int i = std::min(cells - 1, static_cast<int>(u.x * static_cast<float>(cells)));
    const int j = std::min(cells - 1, static_cast<int>(u.y * static_cast<float>(cells)));
    weight[static_cast<std::size_t>(a.light)][static_cast<std::size_t>(i * cells + j)] += luminance(a.power);
  }
  g.cdf.resize(scene.lights.size());
  for (std::size_t l = 0; l < weight.size(); ++l) {
    double total = 0;
    for (double w : weight[l]) total += w;
    if (!(total > 0)) continue;
    std::vector<float>& c = g.cdf[l];
    c.resize(n);
    double sum = 0;
    for (std::size_t k = 0; k < n; ++k) {
      sum += 0.5 * weight[l][k] / total + 0.5 / static_cast<double>(n);
      c[k] = static_cast<float>(sum);
    }
    c.back() = 1.0f;
  }
  return g;
}
}  // namespace

std::vector<GuideField::SurfacePoint> cameraPoints(const Scene& scene, const RenderOptions& o, int stride,
                                                   int vertices) {
  const int gx = (o.width + stride - 1) / stride, gy = (o.height + stride - 1) / stride;
  std::vector<std::vector<GuideField::SurfacePoint>> rows(static_cast<std::size_t>(gy));
  tbb::parallel_for(0, gy, [&](int j) {
    for (int i = 0; i < gx; ++i) {
      Sampler rng(o.seed, RandomDomain::Guide,
                  (std::uint64_t{1} << 40) + static_cast<std::uint64_t>(j) * gx + i);
      const Vec2 jitter = rng.next2D();
      Ray ray = scene.camera.generateRay(std::min(static_cast<float>(o.width), (i + jitter.x) * stride),
                                         std::min(static_cast<float>(o.height), (j + jitter.y) * stride),
                                         o.width, o.height);
      int found = 0;
      for (int bounce = 0; bounce < vertices + kCameraSpecularBounces && found < vertices; ++bounce) {
        SurfaceHit hit;
        if (!scene.intersect(ray, hit) || hit.light >= 0) break;
        const Vec3 wo = -ray.direction;
        const Material& m = scene.materials[static_cast<std::size_t>(hit.material)];
        if (m.isDiffuse()) {
          rows[static_cast<std::size_t>(j)].push_back({hit.p, dot(hit.ns, wo) < 0 ? -hit.ns : hit.ns});
          ++found;
        }
        BsdfSample bs;
        if (!bsdfSample(m, hit, wo, rng.next2D(), rng.next1D(), TransportMode::Radiance, bs)) break;
        ray = scene.spawnRay(hit, bs.wi);
      }
    }
  });
  std::vector<GuideField::SurfacePoint> points;
  for (const auto& row : rows) points.insert(points.end(), row.begin(), row.end());
  return points;
}

CastResult castForGuide(const Scene& scene, const RenderOptions& options, CastOptions co, std::int64_t guided,
                        const std::vector<GuideField::SurfacePoint>& points, float cellWorld) {
  auto castWith = [&](const CastOptions& c) {
    return options.comm ? castAgentsOver(*options.comm, scene, c) : castAgents(scene, c);
  };
  if (!(guided > 0 && guided < co.agents)) return castWith(co);
  const std::int64_t total = co.agents;
  co.agents = total - guided;
  CastResult cast = castWith(co);
  const EmissionGuide g =
      emissionGuide(scene, cast.agents, co.agents, co.seed, points, cellWorld, kEmissionCells);
  CastOptions second = co;
  second.agents = guided;
  second.seed = co.seed ^ kGuidedCastSeed;
  second.guide = &g;
  CastResult more = castWith(second);
  const float w1 = static_cast<float>(co.agents) / static_cast<float>(total),
              w2 = static_cast<float>(guided) / static_cast<float>(total);
  for (CastAgent& a : cast.agents) a.power = a.power * w1;
  for (CastAgent& a : more.agents) a.power = a.power * w2;
  appendCasts(cast, std::move(more));
  return cast;
}

}  // namespace lighting
