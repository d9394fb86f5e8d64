#include "lighting/ala/guide_field.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace lighting {

namespace {
constexpr int kAxisBits = 20;
constexpr std::int64_t kAxisMax = (std::int64_t{1} << kAxisBits) - 1;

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

// The voxel index along one axis: truncation is the floor for the coordinates >= 0 of the scene's
// points (the origin lies a cell below its bounds), and anything below is clamped to 0 anyway.
std::int64_t axisIndex(float coordinate) {
  if (!(coordinate > 0)) return 0;  // NaN too
  if (coordinate >= static_cast<float>(kAxisMax)) return kAxisMax;
  return static_cast<std::int64_t>(coordinate);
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

constexpr float kFilterNormalCos = 0.95f;  // neighbours whose guides are filtered together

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

// The build's working state, one pass per member function: the sites (index), each site's
// neighbourhood of agents and caustic photons (neighbourhood), each site's guide (guide), the
// tables in site order (join).
class GuideField::Builder {
 public:
  struct Keyed {
    std::uint64_t key;
    std::uint32_t item;  // an agent, a camera's point (numbered after the agents) or a photon
  };
  Builder(GuideField& g, const Scene& scene, const std::vector<CastAgent>& agents,
          const std::vector<SurfacePoint>& points, const SensorField* field,
          const std::vector<Photon>* caustic, std::uint64_t seed)
      : g_(g),
        scene_(scene),
        agents_(agents),
        points_(points),
        field_(field),
        caustic_(caustic),
        seed_(seed),
        firstPoint_(static_cast<std::uint32_t>(agents.size())) {}

  // The agents that carry light (a clone marks a crossing and carries none) and the camera's
  // points, by site key; one site per key, in key order; the caustic photons by key.
  void index() {
    for (std::size_t i = 0; i < agents_.size(); ++i)
      if (!isBlack(agents_[i].power))
        keyed_.push_back({g_.key(agents_[i].position, agents_[i].normal), static_cast<std::uint32_t>(i)});
    for (std::size_t i = 0; i < points_.size(); ++i)
      keyed_.push_back({g_.key(points_[i].p, points_[i].n), firstPoint_ + static_cast<std::uint32_t>(i)});
    std::sort(keyed_.begin(), keyed_.end(), byKey);
    for (std::size_t i = 0; i < keyed_.size(); ++i)
      if (i == 0 || keyed_[i].key != keyed_[i - 1].key) begin_.push_back(static_cast<std::uint32_t>(i));
    count_ = begin_.size();
    std::size_t slots = 16;
    while (slots < 2 * count_) slots *= 2;
    g_.slotKeys_.assign(slots, kEmptySlot);
    g_.slotSites_.assign(slots, kNone);
    g_.slotMask_ = slots - 1;
    for (std::size_t s = 0; s < count_; ++s) g_.insert(keyed_[begin_[s]].key, static_cast<std::uint32_t>(s));
    begin_.push_back(static_cast<std::uint32_t>(keyed_.size()));
    g_.sites_.assign(count_, Site{});
    if (caustic_) {
      for (std::size_t i = 0; i < caustic_->size(); ++i)
        photons_.push_back(
            {g_.key((*caustic_)[i].position, (*caustic_)[i].normal), static_cast<std::uint32_t>(i)});
      std::sort(photons_.begin(), photons_.end(), byKey);
    }
    const std::size_t n = count_;
    p_.resize(n);
    n_.resize(n);
    flux_.resize(n);
    causticCells_.resize(n);
    radiance_.resize(n);
    lobes_.resize(n);
    cdf_.resize(n);
    lights_.resize(n);
    rays_.assign(n, 0);
    traced_.assign(n, -1.0f);
    causticE_.assign(n, 0.0f);
  }
  std::size_t count() const { return count_; }

  // Site s's plane (the centroid and mean normal of what made it), the agents of its 3 x 3 x 3
  // neighbourhood on that plane (the reflected ones' flux by the cell they arrived through, the
  // direct ones' by light), its caustic photons, its shadow and its irradiance.
  void neighbourhood(std::size_t s) {
    Vec3 centroid(0.0f), normalSum(0.0f);
    for (std::uint32_t e = begin_[s]; e < begin_[s + 1]; ++e) {
      centroid += positionOf(keyed_[e].item);
      normalSum += normalOf(keyed_[e].item);
    }
    centroid = centroid / static_cast<float>(begin_[s + 1] - begin_[s]);
    const Vec3 n = length(normalSum) > 0 ? normalize(normalSum) : normalOf(keyed_[begin_[s]].item);
    p_[s] = centroid;
    n_[s] = n;
    const std::size_t lights = scene_.lights.size();
    std::vector<double> flux(static_cast<std::size_t>(g_.cells()), 0.0), lightFlux(lights, 0.0);
    int reflected = 0, direct = 0;
    double density = 0;  // the agents' flux within the density disc
    forNeighbours(keyed_[begin_[s]].key, [&](std::uint32_t other) {
      for (std::uint32_t e = begin_[other]; e < begin_[other + 1]; ++e) {
        if (keyed_[e].item >= firstPoint_) continue;  // a camera's point carries no light
        const CastAgent& a = agents_[keyed_[e].item];
        if (!onPlane(a.position, a.normal, s)) continue;
        if (length(a.position - centroid) <= densityRadius()) density += luminance(a.power);
        if (a.bounces > 0) {
          const Vec3 local = Frame(a.normal).toLocal(a.wi);
          if (local.z <= 0) continue;
          flux[static_cast<std::size_t>(g_.cellIndex(local))] += average(a.power);
          ++reflected;
        } else {
          ++direct;
          if (a.light >= 0 && static_cast<std::size_t>(a.light) < lights)
            lightFlux[static_cast<std::size_t>(a.light)] += average(a.power);
        }
      }
    });
    if (reflected >= g_.settings_.minAgents) flux_[s] = std::move(flux);
    if (!photons_.empty()) causticsOf(s);
    if (direct == 0 && g_.settings_.shadowProbability < 1.0f &&
        g_.inShadow(scene_, centroid, n, cellWorld(), seed_, s))
      g_.sites_[s].lightSampleProbability = g_.settings_.shadowProbability;
    const double lightTotal = std::accumulate(lightFlux.begin(), lightFlux.end(), 0.0);
    if (lights > 1 && lightTotal > 0) {
      lights_[s].resize(lights);
      for (std::size_t l = 0; l < lights; ++l)
        lights_[s][l] =
            static_cast<float>(0.5 * lightFlux[l] / lightTotal + 0.5 * scene_.lightPmf(static_cast<int>(l)));
    }
    if (field_) {
      const SensorField::Blend b =
          field_->blend(centroid, n, g_.settings_.irradianceLookup, SensorValue::Total);
      if (b.used > 0) g_.sites_[s].irradiance = luminance(b.value);
    } else if (density > 0) {
      g_.sites_[s].irradiance = static_cast<float>(density / densityArea());
    }
  }

  // Site s's guide: its cells' shares of the light arriving (the traced radiance with the caustic
  // photons' light, or the reflected agents' flux), mixed with the uniform share.
  // Site s's traced radiance by cell (source "trace"): its guide rays' sums.
  void trace(std::size_t s) {
    if (g_.settings_.source == GuideSource::Trace)
      radiance_[s] = g_.tracedRadiance(scene_, p_[s], n_[s], seed_, s, caustic_ == nullptr, rays_[s]);
  }

  void guide(std::size_t s) {
    const GuideFieldSettings& set = g_.settings_;
    const int cellCount = g_.cells();
    std::vector<double> weight;
    if (set.source == GuideSource::Trace) {
      weight = radiance_[s];
      double rays = set.raysPerCell;  // per cell, those summed in `weight` (the neighbours' weighted)
      if (set.filter > 0) {
        // The neighbours' rays on the same plane and facing the same way (their cells are the
        // same directions, seen from a cell away), each counted at `filter` of the site's own.
        for (double& w : weight) w *= 1.0 / set.filter;
        rays /= set.filter;
        forNeighbours(keyed_[begin_[s]].key, [&](std::uint32_t other) {
          if (other == s || dot(n_[other], n_[s]) < kFilterNormalCos || !onPlane(p_[other], n_[other], s))
            return;
          for (std::size_t c = 0; c < weight.size(); ++c) weight[c] += radiance_[other][c];
          rays += set.raysPerCell;
        });
      }
      // Each cell's mean radiance x its share of the cosine-weighted hemisphere (pi / cells): the
      // irradiance arriving through it; their sum, the irradiance the rays saw (all but the
      // light's own, which next-event estimation adds).
      const double toIrradiance = kPi / (static_cast<double>(cellCount) * rays);
      for (double& w : weight) w *= toIrradiance;
    } else {
      weight = std::move(flux_[s]);
    }
    double total = std::accumulate(weight.begin(), weight.end(), 0.0);
    if (set.source == GuideSource::Trace && total > 0) traced_[s] = static_cast<float>(total);
    if (!causticCells_[s].empty()) {
      // The caustic light, in the traced cells' units (irradiance by cell); against the agents'
      // flux (another scale), as an equal share.
      const std::vector<double>& cc = causticCells_[s];
      const double caustics = std::accumulate(cc.begin(), cc.end(), 0.0);
      const double scale = set.source == GuideSource::Trace || !(total > 0) ? 1.0 : total / caustics;
      if (weight.empty()) weight.assign(static_cast<std::size_t>(cellCount), 0.0);
      for (std::size_t c = 0; c < weight.size(); ++c) weight[c] += scale * cc[c];
      causticE_[s] = static_cast<float>(caustics);
      total = std::accumulate(weight.begin(), weight.end(), 0.0);
    }
    if (weight.empty() || !(total > 0)) return;
    // A guide close to the cosine's (no cell above minPeak x its even share) would cost its
    // lookups and gain nothing: the site draws from the BSDF alone.
    const double peak = *std::max_element(weight.begin(), weight.end()) * cellCount / total;
    if (peak * (1.0 - set.uniform) + set.uniform < set.minPeak) return;
    std::vector<float>& cdf = cdf_[s];
    cdf.resize(static_cast<std::size_t>(cellCount));
    const double share = (1.0 - set.uniform) / total, floor = set.uniform / cellCount;
    double sum = 0;
    for (int c = 0; c < cellCount; ++c) {
      sum += weight[static_cast<std::size_t>(c)] * share + floor;
      cdf[static_cast<std::size_t>(c)] = static_cast<float>(sum);
    }
    cdf.back() = 1.0f;
  }

  // The tables in site order: the same whatever the thread count.
  void join() {
    g_.rays_ = std::accumulate(rays_.begin(), rays_.end(), std::uint64_t{0});
    for (std::size_t s = 0; s < count_; ++s) {
      Site& site = g_.sites_[s];
      if (!(site.irradiance > 0) && traced_[s] > 0) site.irradiance = traced_[s];
      if (causticE_[s] > 0) site.irradiance = std::max(0.0f, site.irradiance) + causticE_[s];
      g_.shadowed_ += site.lightSampleProbability < 1.0f ? 1 : 0;
      if (!cdf_[s].empty()) {
        site.guide = static_cast<std::uint32_t>(g_.cdfs_.size());
        g_.cdfs_.insert(g_.cdfs_.end(), cdf_[s].begin(), cdf_[s].end());
        ++g_.guided_;
      }
      if (!lights_[s].empty()) {
        site.lights = static_cast<std::uint32_t>(g_.lightPmfs_.size());
        g_.lightPmfs_.insert(g_.lightPmfs_.end(), lights_[s].begin(), lights_[s].end());
      }
      if (!lobes_[s].empty()) {
        site.lobes = static_cast<std::uint32_t>(g_.lobes_.size());
        site.lobeCount = static_cast<std::uint32_t>(lobes_[s].size());
        g_.lobes_.insert(g_.lobes_.end(), lobes_[s].begin(), lobes_[s].end());
        ++g_.causticSites_;
      }
    }
    g_.lobes_.shrink_to_fit();
    g_.cdfs_.shrink_to_fit();
    g_.lightPmfs_.shrink_to_fit();
  }

 private:
  static bool byKey(const Keyed& a, const Keyed& b) {
    return a.key != b.key ? a.key < b.key : a.item < b.item;
  }
  float cellWorld() const { return 1.0f / g_.invCell_; }
  // Without sensors, a site's irradiance is the agents' flux density over this disc.
  float densityRadius() const { return 1.5f * cellWorld(); }
  double densityArea() const { return kPi * densityRadius() * densityRadius(); }
  Vec3 positionOf(std::uint32_t e) const {
    return e < firstPoint_ ? agents_[e].position : points_[e - firstPoint_].p;
  }
  Vec3 normalOf(std::uint32_t e) const {
    return e < firstPoint_ ? agents_[e].normal : points_[e - firstPoint_].n;
  }
  // On site s's plane: facing within 60 degrees of it and within half a cell of it.
  bool onPlane(const Vec3& p, const Vec3& n, std::size_t s) const {
    return dot(n, n_[s]) >= 0.5f && std::abs(dot(p - p_[s], n_[s])) <= 0.5f * cellWorld();
  }
  // Calls f with every key of the 3 x 3 x 3 voxels around `key`'s, of its normal class.
  template <typename F>
  void forNeighbourKeys(std::uint64_t key, F&& f) const {
    const int cls = static_cast<int>(key & 7);
    const auto iz = static_cast<std::int64_t>((key >> 3) & kAxisMax);
    const auto iy = static_cast<std::int64_t>((key >> (3 + kAxisBits)) & kAxisMax);
    const auto ix = static_cast<std::int64_t>((key >> (3 + 2 * kAxisBits)) & kAxisMax);
    for (std::int64_t jx = ix - 1; jx <= ix + 1; ++jx)
      for (std::int64_t jy = iy - 1; jy <= iy + 1; ++jy)
        for (std::int64_t jz = iz - 1; jz <= iz + 1; ++jz)
          if (jx >= 0 && jy >= 0 && jz >= 0 && jx <= kAxisMax && jy <= kAxisMax && jz <= kAxisMax)
            f(packKey(jx, jy, jz, cls));
  }
  // Calls f with every site among them.
  template <typename F>
  void forNeighbours(std::uint64_t key, F&& f) const {
    forNeighbourKeys(key, [&](std::uint64_t k) {
      const std::uint32_t other = g_.lookup(k);
      if (other != kNone) f(other);
    });
  }
  // The caustic photons of site s's neighbourhood on its plane within the density disc: their
  // irradiance by the cell they arrived through.
  void causticsOf(std::size_t s) {
    std::vector<double> cells(static_cast<std::size_t>(g_.cells()), 0.0);
    std::vector<std::uint32_t> near;  // the photons counted, in key and index order
    double sum = 0;
    forNeighbourKeys(keyed_[begin_[s]].key, [&](std::uint64_t k) {
      auto range = std::equal_range(photons_.begin(), photons_.end(), Keyed{k, 0},
                                    [](const Keyed& a, const Keyed& b) { return a.key < b.key; });
      for (auto it = range.first; it != range.second; ++it) {
        const Photon& ph = (*caustic_)[it->item];
        if (!onPlane(ph.position, ph.normal, s) || length(ph.position - p_[s]) > densityRadius()) continue;
        const Vec3 local = Frame(ph.normal).toLocal(ph.wi);
        if (local.z <= 0) continue;
        const double e = luminance(ph.power) / densityArea();
        cells[static_cast<std::size_t>(g_.cellIndex(local))] += e;
        sum += e;
        near.push_back(it->item);
      }
    });
    if (sum > 0) causticCells_[s] = std::move(cells);
    lobesOf(s, near);
  }

  // Site s's caustic lobes: up to causticLobes of the photons counted (evenly spaced among them),
  // each traced back along its arrival direction through the mirrors and glass it came through
  // (causticLobe, caustic_lobes.cpp).
  void lobesOf(std::size_t s, const std::vector<std::uint32_t>& near) {
    const std::size_t want = static_cast<std::size_t>(std::max(0, g_.settings_.causticLobes));
    if (near.empty() || want == 0) return;
    const std::size_t take = std::min(want, near.size());
    std::vector<Lobe>& lobes = lobes_[s];
    double total = 0;
    for (std::size_t i = 0; i < take; ++i) {
      const Photon& ph = (*caustic_)[near[(2 * i + 1) * near.size() / (2 * take)]];
      Lobe lobe;
      const float w = luminance(ph.power);
      if (!(w > 0) || !g_.causticLobe(scene_, ph, rays_[s], lobe)) continue;
      total += w;
      lobe.cdf = static_cast<float>(total);
      lobes.push_back(lobe);
    }
    if (!(total > 0)) {
      lobes.clear();
      return;
    }
    for (Lobe& l : lobes) l.cdf = static_cast<float>(l.cdf / total);
    lobes.back().cdf = 1.0f;
  }

  GuideField& g_;
  const Scene& scene_;
  const std::vector<CastAgent>& agents_;
  const std::vector<SurfacePoint>& points_;
  const SensorField* field_;
  const std::vector<Photon>* caustic_;
  std::uint64_t seed_;
  std::uint32_t firstPoint_;
  std::vector<Keyed> keyed_, photons_;
  std::vector<std::uint32_t> begin_;  // per site, its first entry of keyed_ (and the end)
  std::size_t count_ = 0;
  // Per site, until join(): its plane, the reflected agents' flux and the caustic irradiance by
  // cell, its guide's cumulative distribution, its light probabilities, its guide rays, the
  // irradiance its guide rays saw (read from the others' sites, so set only in join()) and the
  // caustic photons'.
  std::vector<Vec3> p_, n_;
  std::vector<std::vector<double>> flux_, causticCells_, radiance_;
  std::vector<std::vector<float>> cdf_, lights_;
  std::vector<std::vector<Lobe>> lobes_;
  std::vector<std::uint64_t> rays_;
  std::vector<float> traced_, causticE_;
};

void GuideField::build(const Scene& scene, const std::vector<CastAgent>& agents,
                       const std::vector<SurfacePoint>& points, const SensorField* field,
                       const GuideFieldSettings& settings, std::uint64_t seed,
                       const std::vector<Photon>* caustic) {
  settings_ = settings;
  slots_.clear();
  siteCount_ = 0;
  sites_.clear();
  cdfs_.clear();
  lightPmfs_.clear();
  lobes_.clear();
  guided_ = shadowed_ = causticSites_ = 0;
  rays_ = 0;
  const float cellWorld = std::max(1e-6f, settings.cell * scene.radius());
  invCell_ = 1.0f / cellWorld;
  origin_ = scene.bounds().lo - Vec3(cellWorld);
  Builder b(*this, scene, agents, points, field, caustic, seed);
  b.index();
  tbb::parallel_for(std::size_t{0}, b.count(), [&](std::size_t s) { b.neighbourhood(s); });
  tbb::parallel_for(std::size_t{0}, b.count(), [&](std::size_t s) { b.trace(s); });
  tbb::parallel_for(std::size_t{0}, b.count(), [&](std::size_t s) { b.guide(s); });
  b.join();
  siteCount_ = sites_.size();
  slots_.assign(slotKeys_.size(), Slot{kEmptySlot, Site{}});
  for (std::size_t i = 0; i < slotKeys_.size(); ++i)
    if (slotKeys_[i] != kEmptySlot) slots_[i] = {slotKeys_[i], sites_[slotSites_[i]]};
  std::vector<std::uint64_t>().swap(slotKeys_);
  std::vector<std::uint32_t>().swap(slotSites_);
  std::vector<Site>().swap(sites_);
}

int GuideField::cellIndex(const Vec3& local) const {
  return cellOf(local, settings_.thetaCells, settings_.phiCells);
}

const GuideField::Site* GuideField::find(const Vec3& p, const Vec3& n) const {
  if (slots_.empty()) return nullptr;
  const std::uint64_t k = key(p, n);
  for (std::uint64_t i = mix(k) & slotMask_;; i = (i + 1) & slotMask_) {
    if (slots_[i].key == k) return &slots_[i].site;
    if (slots_[i].key == kEmptySlot) return nullptr;
  }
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
  return slots_.capacity() * sizeof(Slot) + cdfs_.capacity() * sizeof(float) +
         lightPmfs_.capacity() * sizeof(float) + lobes_.capacity() * sizeof(Lobe);
}

}  // namespace lighting
