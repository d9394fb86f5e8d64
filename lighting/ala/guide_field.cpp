#include "lighting/ala/guide_field.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "lighting/core/sampler.h"
#include "lighting/render/bsdf.h"

namespace lighting {

namespace {
constexpr int kAxisBits = 20;
constexpr std::int64_t kAxisMax = (std::int64_t{1} << kAxisBits) - 1;
// Mirrors and glass a guide ray is followed through.
constexpr int kGuideSpecularBounces = 6;

// The dominant axis of n and its sign: 0..5.
int normalClass(const Vec3& n) {
  const float ax = std::abs(n.x), ay = std::abs(n.y), az = std::abs(n.z);
  if (ax >= ay && ax >= az) return n.x < 0 ? 1 : 0;
  if (ay >= az) return n.y < 0 ? 3 : 2;
  return n.z < 0 ? 5 : 4;
}

std::uint64_t packKey(std::int64_t ix, std::int64_t iy, std::int64_t iz, int cls) {
  return ((static_cast<std::uint64_t>(ix) << (2 * kAxisBits)) |
          (static_cast<std::uint64_t>(iy) << kAxisBits) | static_cast<std::uint64_t>(iz))
             << 3 |
         static_cast<std::uint64_t>(cls);
}

std::int64_t axisIndex(float coordinate) {
  return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(coordinate)), 0, kAxisMax);
}

// The octant of phi (0..7, each pi / 4 from phi = 0), by comparisons alone.
int octant(float x, float y) {
  if (y >= 0) {
    if (x >= 0) return y < x ? 0 : 1;
    return y > -x ? 2 : 3;
  }
  if (x < 0) return y > x ? 4 : 5;
  return -y > x ? 6 : 7;
}

// The (sin^2 theta, phi) cell of the local direction (z > 0). Eight phi cells (the default) are
// the octants, found without a transcendental.
int cellOf(const Vec3& local, int thetaCells, int phiCells) {
  const float sin2 = std::clamp(1.0f - local.z * local.z, 0.0f, 1.0f);
  if (phiCells == 8)
    return std::min(thetaCells - 1, static_cast<int>(sin2 * static_cast<float>(thetaCells))) * 8 +
           octant(local.x, local.y);
  float phi = std::atan2(local.y, local.x);
  if (phi < 0) phi += 2.0f * kPi;
  const int j = std::min(thetaCells - 1, static_cast<int>(sin2 * static_cast<float>(thetaCells)));
  const int k =
      std::min(phiCells - 1, static_cast<int>(phi * (0.5f * kInvPi) * static_cast<float>(phiCells)));
  return j * phiCells + k;
}

constexpr std::uint64_t kEmptySlot = ~std::uint64_t{0};  // no key packs to it (63 bits at most)

std::uint64_t mix(std::uint64_t x) {  // splitmix64's finaliser
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
}  // namespace

void GuideField::insert(std::uint64_t key, std::uint32_t site) {
  for (std::uint64_t i = mix(key) & slotMask_;; i = (i + 1) & slotMask_)
    if (slotKeys_[i] == kEmptySlot) {
      slotKeys_[i] = key;
      slotSites_[i] = site;
      return;
    }
}

std::uint32_t GuideField::lookup(std::uint64_t key) const {
  if (slotKeys_.empty()) return kNone;
  for (std::uint64_t i = mix(key) & slotMask_;; i = (i + 1) & slotMask_) {
    if (slotKeys_[i] == key) return slotSites_[i];
    if (slotKeys_[i] == kEmptySlot) return kNone;
  }
}

std::uint64_t GuideField::key(const Vec3& p, const Vec3& n) const {
  const Vec3 q = (p - origin_) * invCell_;
  return packKey(axisIndex(q.x), axisIndex(q.y), axisIndex(q.z), normalClass(n));
}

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
          const Site* at = find(hit.p, hn);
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

void GuideField::build(const Scene& scene, const std::vector<CastAgent>& agents,
                       const std::vector<SurfacePoint>& points, const SensorField* field,
                       const GuideFieldSettings& settings, std::uint64_t seed,
                       const std::vector<Photon>* caustic) {
  settings_ = settings;
  slotKeys_.clear();
  slotSites_.clear();
  sites_.clear();
  cdfs_.clear();
  lightPmfs_.clear();
  guided_ = shadowed_ = 0;
  rays_ = 0;
  const float cellWorld = std::max(1e-6f, settings.cell * scene.radius());
  invCell_ = 1.0f / cellWorld;
  origin_ = scene.bounds().lo - Vec3(cellWorld);

  // The agents that carry light (a clone marks a crossing and carries none), then the camera's
  // points (numbered after the agents), by site key.
  struct Keyed {
    std::uint64_t key;
    std::uint32_t agent;
  };
  const std::uint32_t firstPoint = static_cast<std::uint32_t>(agents.size());
  std::vector<Keyed> keyed;
  keyed.reserve(agents.size() + points.size());
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const CastAgent& a = agents[i];
    if (isBlack(a.power)) continue;
    keyed.push_back({key(a.position, a.normal), static_cast<std::uint32_t>(i)});
  }
  for (std::size_t i = 0; i < points.size(); ++i)
    keyed.push_back({key(points[i].p, points[i].n), firstPoint + static_cast<std::uint32_t>(i)});
  auto positionOf = [&](std::uint32_t e) {
    return e < firstPoint ? agents[e].position : points[e - firstPoint].p;
  };
  auto normalOf = [&](std::uint32_t e) {
    return e < firstPoint ? agents[e].normal : points[e - firstPoint].n;
  };
  std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) {
    return a.key != b.key ? a.key < b.key : a.agent < b.agent;
  });
  std::vector<std::uint32_t> begin;  // per site, its first entry of `keyed`
  for (std::size_t i = 0; i < keyed.size(); ++i)
    if (i == 0 || keyed[i].key != keyed[i - 1].key) begin.push_back(static_cast<std::uint32_t>(i));
  const std::size_t count = begin.size();
  std::size_t slots = 16;
  while (slots < 2 * count) slots *= 2;
  slotKeys_.assign(slots, kEmptySlot);
  slotSites_.assign(slots, kNone);
  slotMask_ = slots - 1;
  for (std::size_t s = 0; s < count; ++s) insert(keyed[begin[s]].key, static_cast<std::uint32_t>(s));
  begin.push_back(static_cast<std::uint32_t>(keyed.size()));
  sites_.assign(count, Site{});

  // The caustic photons by site key, for the neighbourhoods below.
  std::vector<Keyed> photons;
  if (caustic) {
    photons.reserve(caustic->size());
    for (std::size_t i = 0; i < caustic->size(); ++i)
      photons.push_back({key((*caustic)[i].position, (*caustic)[i].normal), static_cast<std::uint32_t>(i)});
    std::sort(photons.begin(), photons.end(), [](const Keyed& a, const Keyed& b) {
      return a.key != b.key ? a.key < b.key : a.agent < b.agent;
    });
  }
  const int cellCount = cells();
  const std::size_t lights = scene.lights.size();
  std::vector<std::vector<double>> siteCaustic(count);  // caustic irradiance by cell
  std::vector<std::vector<float>> siteCdf(count), siteLights(count);
  std::vector<std::vector<double>> siteFlux(count);  // the reflected agents' flux by cell
  std::vector<Vec3> siteP(count), siteN(count);
  // Each site: its plane, the agents of its neighbourhood on that plane (their flux by the
  // cell they arrived through, their flux by light), its irradiance.
  tbb::parallel_for(std::size_t{0}, count, [&](std::size_t s) {
    const std::uint64_t k = keyed[begin[s]].key;
    const int cls = static_cast<int>(k & 7);
    const std::int64_t iz = static_cast<std::int64_t>((k >> 3) & kAxisMax);
    const std::int64_t iy = static_cast<std::int64_t>((k >> (3 + kAxisBits)) & kAxisMax);
    const std::int64_t ix = static_cast<std::int64_t>((k >> (3 + 2 * kAxisBits)) & kAxisMax);
    Vec3 centroid(0.0f), normalSum(0.0f);
    for (std::uint32_t e = begin[s]; e < begin[s + 1]; ++e) {
      centroid += positionOf(keyed[e].agent);
      normalSum += normalOf(keyed[e].agent);
    }
    centroid = centroid / static_cast<float>(begin[s + 1] - begin[s]);
    const Vec3 n = length(normalSum) > 0 ? normalize(normalSum) : normalOf(keyed[begin[s]].agent);
    siteP[s] = centroid;
    siteN[s] = n;

    std::vector<double> flux(static_cast<std::size_t>(cellCount), 0.0), lightFlux(lights, 0.0);
    int reflected = 0, direct = 0;
    // Without sensors, the site's irradiance is the agents' flux density: every agent (direct or
    // reflected) on the site's plane within 1.5 cells of its centroid, over that disc's area.
    const float densityRadius = 1.5f * cellWorld;
    double density = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const std::int64_t jx = ix + dx, jy = iy + dy, jz = iz + dz;
          if (jx < 0 || jy < 0 || jz < 0 || jx > kAxisMax || jy > kAxisMax || jz > kAxisMax) continue;
          const std::uint32_t other = lookup(packKey(jx, jy, jz, cls));
          if (other == kNone) continue;
          for (std::uint32_t e = begin[other]; e < begin[other + 1]; ++e) {
            if (keyed[e].agent >= firstPoint) continue;  // a camera's point carries no light
            const CastAgent& a = agents[keyed[e].agent];
            // The same plane: facing within 60 degrees and within half a cell of the site's plane.
            if (dot(a.normal, n) < 0.5f || std::abs(dot(a.position - centroid, n)) > 0.5f * cellWorld)
              continue;
            if (!field && length(a.position - centroid) <= densityRadius) density += luminance(a.power);
            if (a.bounces > 0) {
              const Vec3 local = Frame(a.normal).toLocal(a.wi);
              if (local.z <= 0) continue;
              flux[static_cast<std::size_t>(cellOf(local, settings_.thetaCells, settings_.phiCells))] +=
                  average(a.power);
              ++reflected;
            } else {
              ++direct;
              if (lights > 1 && a.light >= 0 && static_cast<std::size_t>(a.light) < lights)
                lightFlux[static_cast<std::size_t>(a.light)] += average(a.power);
            }
          }
        }
    if (reflected >= settings_.minAgents) siteFlux[s] = std::move(flux);
    // The caustic photons of the neighbourhood on the site's plane, within the density disc.
    if (!photons.empty()) {
      std::vector<double> causticCells(static_cast<std::size_t>(cellCount), 0.0);
      double sum = 0;
      const double area = kPi * densityRadius * densityRadius;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const std::int64_t jx = ix + dx, jy = iy + dy, jz = iz + dz;
            if (jx < 0 || jy < 0 || jz < 0 || jx > kAxisMax || jy > kAxisMax || jz > kAxisMax) continue;
            const std::uint64_t want = packKey(jx, jy, jz, cls);
            auto range = std::equal_range(photons.begin(), photons.end(), Keyed{want, 0},
                                          [](const Keyed& a, const Keyed& b) { return a.key < b.key; });
            for (auto it = range.first; it != range.second; ++it) {
              const Photon& ph = (*caustic)[it->agent];
              if (dot(ph.normal, n) < 0.5f || length(ph.position - centroid) > densityRadius) continue;
              const Vec3 local = Frame(ph.normal).toLocal(ph.wi);
              if (local.z <= 0) continue;
              const double e = luminance(ph.power) / area;
              causticCells[static_cast<std::size_t>(
                  cellOf(local, settings_.thetaCells, settings_.phiCells))] += e;
              sum += e;
            }
          }
      if (sum > 0) siteCaustic[s] = std::move(causticCells);
    }
    if (direct == 0 && settings_.shadowProbability < 1.0f && inShadow(scene, centroid, n, cellWorld, seed, s))
      sites_[s].lightSampleProbability = settings_.shadowProbability;
    const double lightTotal = std::accumulate(lightFlux.begin(), lightFlux.end(), 0.0);
    if (lights > 1 && lightTotal > 0) {
      std::vector<float>& pmf = siteLights[s];
      pmf.resize(lights);
      for (std::size_t l = 0; l < lights; ++l)
        pmf[l] =
            static_cast<float>(0.5 * lightFlux[l] / lightTotal + 0.5 * scene.lightPmf(static_cast<int>(l)));
    }
    if (field) {
      const SensorField::Blend b = field->blend(centroid, n, settings_.irradianceLookup, SensorValue::Total);
      if (b.used > 0) sites_[s].irradiance = luminance(b.value);
    } else if (density > 0) {
      sites_[s].irradiance = static_cast<float>(density / (kPi * densityRadius * densityRadius));
    }
  });

  // The guide of each site: its cells' shares of the light arriving (the traced radiance, or the
  // reflected agents' flux), mixed with the uniform share.
  std::vector<std::uint64_t> siteRays(count, 0);
  std::vector<float> tracedIrradiance(count, -1.0f);  // read from the others' before it is set
  std::vector<float> causticIrradiance(count, 0.0f);
  tbb::parallel_for(std::size_t{0}, count, [&](std::size_t s) {
    std::vector<double> weight;
    if (settings_.source == GuideSource::Trace) {
      weight = tracedRadiance(scene, siteP[s], siteN[s], seed, s, caustic == nullptr, siteRays[s]);
      // Each cell's mean radiance x its share of the cosine-weighted hemisphere (pi / cells): the
      // irradiance arriving through it.
      const double toIrradiance = kPi / (static_cast<double>(cellCount) * settings_.raysPerCell);
      for (double& w : weight) w *= toIrradiance;
    } else {
      weight = std::move(siteFlux[s]);
    }
    double total = std::accumulate(weight.begin(), weight.end(), 0.0);
    // The rays are cosine-distributed: pi x their mean radiance is the irradiance they saw (all but
    // the light's own, which next-event estimation adds).
    if (settings_.source == GuideSource::Trace && total > 0) tracedIrradiance[s] = static_cast<float>(total);
    if (!siteCaustic[s].empty()) {
      // The caustic light, in the traced cells' units (irradiance by cell); against the agents'
      // flux (another scale), as an equal share.
      const double caustics = std::accumulate(siteCaustic[s].begin(), siteCaustic[s].end(), 0.0);
      const double scale = settings_.source == GuideSource::Trace || !(total > 0) ? 1.0 : total / caustics;
      if (weight.empty()) weight.assign(static_cast<std::size_t>(cellCount), 0.0);
      for (int c = 0; c < cellCount; ++c)
        weight[static_cast<std::size_t>(c)] += scale * siteCaustic[s][static_cast<std::size_t>(c)];
      causticIrradiance[s] = static_cast<float>(caustics);
      total = std::accumulate(weight.begin(), weight.end(), 0.0);
    }
    if (weight.empty() || !(total > 0)) return;
    // A guide close to the cosine's (no cell above minPeak x its even share) would cost its
    // lookups and gain nothing: the site draws from the BSDF alone.
    const double peak = *std::max_element(weight.begin(), weight.end()) * cellCount / total;
    if (peak * (1.0 - settings_.uniform) + settings_.uniform < settings_.minPeak) return;
    std::vector<float>& cdf = siteCdf[s];
    cdf.resize(static_cast<std::size_t>(cellCount));
    const double u = settings_.uniform, share = (1.0 - u) / total, floor = u / cellCount;
    double sum = 0;
    for (int c = 0; c < cellCount; ++c) {
      sum += weight[static_cast<std::size_t>(c)] * share + floor;
      cdf[static_cast<std::size_t>(c)] = static_cast<float>(sum);
    }
    cdf.back() = 1.0f;
  });
  rays_ = std::accumulate(siteRays.begin(), siteRays.end(), std::uint64_t{0});
  for (const Site& site : sites_) shadowed_ += site.lightSampleProbability < 1.0f ? 1 : 0;
  for (std::size_t s = 0; s < count; ++s) {
    if (!(sites_[s].irradiance > 0) && tracedIrradiance[s] > 0) sites_[s].irradiance = tracedIrradiance[s];
    if (causticIrradiance[s] > 0)
      sites_[s].irradiance = std::max(0.0f, sites_[s].irradiance) + causticIrradiance[s];
  }
  // Joined in site order: the same tables whatever the thread count.
  for (std::size_t s = 0; s < count; ++s) {
    if (!siteCdf[s].empty()) {
      sites_[s].guide = static_cast<std::uint32_t>(cdfs_.size());
      cdfs_.insert(cdfs_.end(), siteCdf[s].begin(), siteCdf[s].end());
      ++guided_;
    }
    if (!siteLights[s].empty()) {
      sites_[s].lights = static_cast<std::uint32_t>(lightPmfs_.size());
      lightPmfs_.insert(lightPmfs_.end(), siteLights[s].begin(), siteLights[s].end());
    }
  }
  cdfs_.shrink_to_fit();
  lightPmfs_.shrink_to_fit();
}

const GuideField::Site* GuideField::find(const Vec3& p, const Vec3& n) const {
  const std::uint32_t s = lookup(key(p, n));
  return s == kNone ? nullptr : &sites_[s];
}

Vec3 GuideField::sample(const Site& site, const Frame& frame, float uCell, Vec2 u) const {
  const float* cdf = cdfs_.data() + site.guide;
  const int n = cells();
  const int c = std::min<int>(n - 1, static_cast<int>(std::upper_bound(cdf, cdf + n, uCell) - cdf));
  const int j = c / settings_.phiCells, k = c % settings_.phiCells;
  const float sin2 = (static_cast<float>(j) + u.x) / static_cast<float>(settings_.thetaCells);
  const float sinTheta = std::sqrt(std::clamp(sin2, 0.0f, 1.0f));
  const float cosTheta = std::sqrt(std::clamp(1.0f - sin2, 0.0f, 1.0f));
  const float phi = 2.0f * kPi * (static_cast<float>(k) + u.y) / static_cast<float>(settings_.phiCells);
  return frame.toWorld(Vec3(sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta));
}

float GuideField::pdf(const Site& site, const Frame& frame, const Vec3& wi) const {
  const Vec3 local = frame.toLocal(wi);
  if (local.z <= 0) return 0.0f;
  const float* cdf = cdfs_.data() + site.guide;
  const int c = cellOf(local, settings_.thetaCells, settings_.phiCells);
  const float p = cdf[c] - (c > 0 ? cdf[c - 1] : 0.0f);
  // Uniform in (sin^2 theta, phi) within the cell: dω = d(sin^2 theta) dphi / (2 cos theta).
  return p * static_cast<float>(cells()) * local.z * kInvPi;
}

std::size_t GuideField::bytes() const {
  return sites_.capacity() * sizeof(Site) + cdfs_.capacity() * sizeof(float) +
         lightPmfs_.capacity() * sizeof(float) + slotKeys_.capacity() * sizeof(std::uint64_t) +
         slotSites_.capacity() * sizeof(std::uint32_t);
}

}  // namespace lighting
