#pragma once
// The sensor field: the agents' irradiance sensors as a radiance store (paper 4.4, section 5),
// read by the irradiance oracle (irradiance_oracle.h) and refined by the sensor transport
// (sensor_transport.h). Its vocabulary, one name per question:
//   serve    a sensor serves a point when it lies on the point's surface (facing its way, within
//            the disc of same_surface.h) and its free disc reaches the point (a coplanar sensor
//            beyond a wall standing on that surface does not serve);
//   serving  the closest sensors that serve (p, n), at most k, with their normalised
//            inverse-distance weights;
//   blend    the inverse-distance blend of one of the sensors' values (SensorValue) over the
//            sensors serving (p, n).
// Each sensor holds its position and normal, its direct irradiance (with the caustic map's
// irradiance, when there is one), its indirect irradiance (which the transport computes) and its
// free disc (probed once, before the transport).

#include <cstdint>
#include <initializer_list>
#include <vector>

#include "framework/distributed/comm.h"
#include "lighting/ala/oracle_settings.h"
#include "lighting/ala/swarm.h"
#include "lighting/photon/photon_maps.h"
#include "lighting/photon/point_kd_tree.h"
#include "lighting/photon/same_surface.h"

namespace lighting {

// Sensors per share unit of the probes and gathers split over ranks (docs/distributed.md).
inline constexpr std::int64_t kSensorShareBlock = 256;

// The value of a sensor a blend reads.
enum class SensorValue {
  Indirect,        // its indirect irradiance
  Total,           // direct (with caustics) + indirect: all the irradiance it receives
  IndirectCaustic  // indirect + caustic: all but the direct light, which is sampled instead
};

class SensorField {
 public:
  // The irradiance sensors of the swarm, and the median distance of Table 1 from its proximity
  // network (`settings.irradianceMedianFactor` x the mean edge length).
  SensorField(const Scene& scene, const AlaSwarm& swarm, const AlaOracleSettings& settings);
  // Adds each sensor's caustic irradiance (light arriving after mirrors and glass, L S+ D, which
  // the sensors' light samples cannot see) to its direct irradiance.
  void addCaustics(const PhotonMaps& caustics);
  // Every sensor's free disc (same_surface.h); over several ranks, each probes its share.
  void probe(const framework::Comm& comm);
  // Once the transport is done: keeps of the sensors' values only those the pixel loop reads
  // (`read`), each summed once into a table of its own (the sums value() forms, so every blend
  // is bit for bit the same), and frees the direct, indirect and caustic tables. After it,
  // value() answers only the values kept, and direct() and indirect() are empty.
  void keepOnly(std::initializer_list<SensorValue> read);

  std::size_t size() const { return index_.size(); }
  const Vec3& position(std::size_t s) const { return index_.records()[s].position; }
  const Vec3& normal(std::size_t s) const { return normals_[s]; }
  const std::vector<Rgb>& direct() const { return direct_; }
  const std::vector<Rgb>& indirect() const { return indirect_; }
  std::vector<Rgb>& indirect() { return indirect_; }  // the transport's result
  Rgb value(std::uint32_t s, SensorValue v) const;
  // Table 1's "mean distance between objects", the irradiance median.
  float medianDistance() const { return median_; }

  struct Served {
    std::uint32_t sensor;
    float weight;
  };
  // The sensors serving (p, n), at most k, with their normalised inverse-distance weights;
  // `meanDistance` (if given) receives their mean distance when any serves.
  void serving(const Vec3& p, const Vec3& n, int k, std::vector<Served>& out, float* meanDistance) const;
  struct Blend {
    Rgb value{0.0f};
    int used = 0;  // sensors that served
    float meanDistance = 0;
  };
  Blend blend(const Vec3& p, const Vec3& n, int k, SensorValue v) const;

  // The tables' bytes: normals, values (direct, indirect and caustic, or those kept), free discs
  // and reaches (tableBytes), and the kd-tree over the positions (indexBytes).
  std::size_t bytes() const { return tableBytes() + indexBytes(); }
  std::size_t tableBytes() const;
  std::size_t indexBytes() const { return index_.bytes(); }

 private:
  // Does sensor `s` (at squared distance d2) serve the point p on the surface query q?
  bool serves(const SurfaceQuery& q, const Vec3& p, std::uint32_t s, float d2) const;
  float searchRadius2() const;
  const std::vector<Rgb>& kept(SensorValue v) const;  // after keepOnly: throws if v was not kept

  const Scene& scene_;
  float normalCos_;
  struct SensorPoint {
    Vec3 position;
  };
  // The sensors' positions, in the order of the other tables; searches are bounded by the
  // farthest reach (a farther sensor never serves), which keeps a query far from every sensor
  // cheap.
  PointKdTree<SensorPoint> index_;
  std::vector<Vec3> normals_;
  // Each sensor's caustic irradiance (empty without a caustic map); also counted in direct_.
  std::vector<Rgb> caustic_;
  std::vector<Rgb> direct_, indirect_;
  // After keepOnly: each value read, by SensorValue (empty: not kept).
  static constexpr std::size_t kSensorValues = 3;
  bool kept_ = false;
  std::vector<Rgb> values_[kSensorValues];
  std::vector<FreeDisc> free_;
  std::vector<float> reach_;  // each sensor's free-disc radius: how far it may serve
  float probeRadius_ = 0, maxReach_ = 0;
  float median_ = 0;
};

}  // namespace lighting
