#include "lighting/ala/sensor_field.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lighting {

namespace {
// Inverse-distance weights use at least this distance (scene radii): a query on a sensor does not
// divide by zero.
constexpr float kInterpolationDistanceFloor = 1e-4f;
// A sensor's free disc reaches at least twice the distance to this neighbour (probe).
constexpr int kSparseNeighbour = 3;
}  // namespace

SensorField::SensorField(const Scene& scene, const AlaSwarm& swarm, const AlaOracleSettings& settings)
    : scene_(scene), normalCos_(settings.irradianceNormalCos) {
  const framework::AgentPopulation& pop = swarm.agents();
  const framework::SensorStore& sensors = pop.sensors();
  const auto direct = sensors.field<framework::Vec3>("irradiance", "direct");
  const auto indirect = sensors.field<framework::Vec3>("irradiance", "indirect");
  const auto normal = sensors.field<framework::Vec3>("irradiance", "normal");
  std::vector<SensorPoint> points;
  for (std::size_t i = 0; i < pop.size(); ++i) {
    for (std::uint32_t s = sensors.begin(i); s < sensors.end(i); ++s) {
      if (sensors.kinds()[s] != indirect.kind) continue;
      points.push_back({sensors.positions()[s]});
      normals_.push_back(sensors.get(normal, s));
      direct_.push_back(sensors.get(direct, s));
      indirect_.push_back(sensors.get(indirect, s));
    }
  }
  // Grown one sensor at a time: trimmed to their size, as they are kept for the pixel loop.
  points.shrink_to_fit();
  normals_.shrink_to_fit();
  direct_.shrink_to_fit();
  indirect_.shrink_to_fit();
  index_.build(std::move(points));
  // Table 1: the median for irradiance is "the mean distance between objects": the mean edge
  // length of the proximity network.
  const framework::MessageGraph& g = swarm.simulation().graph("proximity");
  double sum = 0;
  for (const framework::GraphEdge& e : g.edges()) sum += e.weight;
  median_ =
      g.edgeCount() > 0 ? static_cast<float>(settings.irradianceMedianFactor * sum / g.edgeCount()) : 0.0f;
}

void SensorField::addCaustics(const PhotonMaps& caustics) {
  // One density estimate per sensor (no random numbers: thread-independent). Every rank holds
  // the same caustic map (docs/distributed.md), so every rank computes them all.
  caustic_.resize(direct_.size());
  tbb::parallel_for(std::size_t{0}, caustic_.size(), [&](std::size_t s) {
    caustic_[s] = caustics.causticIrradiance(position(s), normals_[s]);
    direct_[s] += caustic_[s];
  });
}

// Every irradiance sensor's free disc (same_surface.h) out to twice the median distance: a
// blend never reads a sensor from beyond a wall that stands between it and the query, even when
// the two are coplanar and no sensor of the wall itself is among the nearest (kProbeDirections
// rays per sensor, no random numbers: thread-independent).
void SensorField::probe(const framework::Comm& comm) {
  probeRadius_ = 2.0f * median_;
  free_.assign(size(), FreeDisc::open());
  reach_.assign(size(), probeRadius_);
  if (!(probeRadius_ > 0)) return;
  // Where sensors are sparse (a room that only reflected agents reach), twice the distance
  // to the kSparseNeighbour-th nearest sensor, so that a gather ray landing there still finds
  // a sensor that may serve it instead of returning direct light alone.
  const auto count = static_cast<std::int64_t>(size());
  const framework::IndexRange mine = comm.share(count, kSensorShareBlock);
  tbb::parallel_for(static_cast<std::size_t>(mine.begin), static_cast<std::size_t>(mine.end),
                    [&](std::size_t s) {
                      thread_local std::vector<Neighbour> near;
                      index_.knn(position(s), kSparseNeighbour + 1, kInfinity, near);
                      float r = probeRadius_;
                      if (!near.empty()) r = std::max(r, 2.0f * std::sqrt(near.back().distance2));
                      reach_[s] = r;
                      free_[s] = probeFreeDisc(scene_, position(s), normals_[s], r);
                    });
  framework::joinShares(comm, count, kSensorShareBlock, reach_, free_);
  maxReach_ = probeRadius_;
  for (float r : reach_) maxReach_ = std::max(maxReach_, r);
}

void SensorField::keepOnly(std::initializer_list<SensorValue> read) {
  if (kept_) throw std::logic_error("SensorField::keepOnly: the values were already compacted");
  for (SensorValue v : read) {
    std::vector<Rgb>& table = values_[static_cast<std::size_t>(v)];
    table.resize(size());
    for (std::uint32_t s = 0; s < table.size(); ++s) table[s] = value(s, v);
  }
  kept_ = true;
  std::vector<Rgb>().swap(direct_);
  std::vector<Rgb>().swap(indirect_);
  std::vector<Rgb>().swap(caustic_);
}

const std::vector<Rgb>& SensorField::kept(SensorValue v) const {
  const std::vector<Rgb>& table = values_[static_cast<std::size_t>(v)];
  if (table.empty() && size() > 0) throw std::logic_error("SensorField: a sensor value not kept was read");
  return table;
}

Rgb SensorField::value(std::uint32_t s, SensorValue v) const {
  if (kept_) return kept(v)[s];
  switch (v) {
    case SensorValue::Indirect:
      return indirect_[s];
    case SensorValue::Total:
      return direct_[s] + indirect_[s];
    case SensorValue::IndirectCaustic:
      return caustic_.empty() ? indirect_[s] : indirect_[s] + caustic_[s];
  }
  return indirect_[s];
}

float SensorField::searchRadius2() const {
  return free_.empty() || !(probeRadius_ > 0) ? kInfinity : maxReach_ * maxReach_;
}

bool SensorField::serves(const SurfaceQuery& q, const Vec3& p, std::uint32_t s, float d2) const {
  if (!onSameSurface(q, position(s), normals_[s])) return false;
  return free_.empty() ||
         (d2 <= reach_[s] * reach_[s] && free_[s].allows(normals_[s], p - position(s), reach_[s]));
}

// The closest `k` sensors that serve (p, n). Sensors of the query's surface only: facing its way
// and within the disc of same_surface.h (radius: the farthest of the nearest sensors), so neither
// a sensor behind the tangent plane nor one on a table top above a floor serves; and only
// sensors whose free disc reaches the query. Sensors near an edge still serve the points they
// see, so the light near edges is not lost to refusals.
void SensorField::serving(const Vec3& p, const Vec3& n, int k, std::vector<Served>& out,
                          float* meanDistance) const {
  out.clear();
  if (index_.size() == 0) return;
  thread_local std::vector<Neighbour> near;
  index_.knn(p, k, searchRadius2(), near);
  if (near.empty()) return;
  const float floor = kInterpolationDistanceFloor * scene_.radius();
  const SurfaceQuery q = surfaceQuery(p, n, std::sqrt(near.back().distance2), normalCos_ - 1e-6f);
  double weights = 0, distances = 0;
  for (const auto& nb : near) {
    if (!serves(q, p, nb.index, nb.distance2)) continue;
    const float d = std::sqrt(nb.distance2);
    const float w = 1.0f / std::max(d, floor);  // inverse-distance weights, guarded
    out.push_back({nb.index, w});
    weights += w;
    distances += d;
  }
  if (!(weights > 0)) {
    out.clear();
    return;
  }
  for (Served& v : out) v.weight = static_cast<float>(v.weight / weights);
  if (meanDistance) *meanDistance = static_cast<float>(distances / static_cast<double>(out.size()));
}

SensorField::Blend SensorField::blend(const Vec3& p, const Vec3& n, int k, SensorValue v) const {
  Blend b;
  thread_local std::vector<Served> served;
  serving(p, n, k, served, &b.meanDistance);
  if (kept_) {
    const std::vector<Rgb>& table = kept(v);  // one table for the whole blend
    for (const Served& s : served) b.value += table[s.sensor] * s.weight;
  } else {
    for (const Served& s : served) b.value += value(s.sensor, v) * s.weight;
  }
  b.used = static_cast<int>(served.size());
  return b;
}

std::size_t SensorField::tableBytes() const {
  std::size_t values = direct_.capacity() + indirect_.capacity() + caustic_.capacity();
  for (const std::vector<Rgb>& table : values_) values += table.capacity();
  return normals_.capacity() * sizeof(Vec3) + values * sizeof(Rgb) + free_.capacity() * sizeof(FreeDisc) +
         reach_.capacity() * sizeof(float);
}

}  // namespace lighting
