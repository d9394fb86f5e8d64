#pragma once
// The irradiance oracle (paper 4.4): the agents' answer to "should I recompute the indirect
// irradiance here?" (AlaIrradianceOracle), over the sensor field (sensor_field.h) whose values
// the sensor transport refined first (sensor_transport.h). It is asked in one of two ways
// (AlaSettings::irradianceMode):
//   cache (default)  the sensors are the radiance store of a final gather (they replace the
//            photon mapper's direct and global maps and radiance photons, as the paper's section
//            5 says the agents do): a camera hit is answered by the irradiance cache
//            (photon/irradiance_cache.h) when a record covers it, and recomputed by a final
//            gather otherwise; every gather ray asks irradiance() where it lands (GatherSource).
//   sensors  the paper's rule as printed (cameraIndirect): the mean distance from the point to
//            its closest serving sensors against the median distance, which Table 1 gives as
//            "the mean distance between objects": we take the mean edge length of the proximity
//            network (times `irradianceMedianFactor`). Farther, or too few sensors: YES,
//            recompute (gatherSensors); else the blend of the sensors' indirect irradiance.
// Its vocabulary:
//   irradiance      the irradiance arriving where a gather ray lands (GatherSource): where
//                   sensors serve, their blend (SourceDirect::Sample: indirect and caustic, plus
//                   one light sample; SourceDirect::Sensors: their total); where none serves,
//                   one light sample plus a cosine ray onwards to where sensors serve;
//   gatherSensors   a cosine-distributed gather whose rays read irradiance() where they land:
//                   one bounce more than the sensors hold;
//   cameraIndirect  the paper's decision at a camera hit: the blend, or gatherSensors.

#include <tbb/enumerable_thread_specific.h>

#include <vector>

#include "framework/distributed/comm.h"
#include "lighting/ala/oracle_settings.h"
#include "lighting/ala/sensor_field.h"
#include "lighting/ala/sensor_transport.h"
#include "lighting/ala/swarm.h"
#include "lighting/photon/final_gather.h"
#include "lighting/photon/photon_maps.h"
#include "lighting/photon/point_kd_tree.h"
#include "lighting/render/direct_light.h"

namespace lighting {

// ALA's answer to the indirect-irradiance question at a camera hit, recorded per pixel for the
// oracle AOV layer (render/aov.h) under the names of kIrradianceDecisions, index for index:
// interpolated (from the sensors, or from the irradiance cache), or recomputed because fewer
// than irradiance_min_sensors sensors serve the point, or because they are farther than the
// median distance (in the cache mode: because no cache record covers the point).
enum class IrradianceDecision { Interpolated, RecomputedFewSensors, RecomputedSensorsFar };
inline const DecisionGroup kIrradianceDecisions{"irradiance",
                                                {"interpolated", "recomputed_few_sensors", "recomputed_far"}};
inline void recordDecision(RayCounts& counts, IrradianceDecision decision) {
  counts.recordDecision(static_cast<std::size_t>(decision));
}

class AlaIrradianceOracle : public GatherSource {
 public:
  // Over several ranks (`comm`), the sensors' probes and their gathers of the refinement are split
  // by sensor index range and joined (docs/distributed.md): every rank holds the same oracle.
  // `caustics` (a caustic photon map, or null): its irradiance at each sensor is light arriving
  // there after mirrors and glass (L S+ D), which the sensors' light samples cannot see; it joins
  // the light the sensors pass on (the transport's source terms and the render-time blend).
  AlaIrradianceOracle(const Scene& scene, const AlaSwarm& swarm, const AlaOracleSettings& settings,
                      const framework::Comm* comm = nullptr, const PhotonMaps* caustics = nullptr);
  // Indirect irradiance at the camera hit (p, n): the sensors' blend or recomputed with `sampler`.
  Rgb cameraIndirect(const Vec3& p, const Vec3& n, Sampler& sampler, RayCounts& counts) const;
  // GatherSource: the irradiance where a gather ray lands (its rays counted in `counts.indirect`).
  Rgb irradiance(const Vec3& p, const Vec3& n, Sampler& sampler, RayCounts& counts) const override;
  // GatherSource: the flux of the reflected agents near p by the direction they arrived from,
  // which steers the gather's extra rays (guideHistogram, photon_maps.h). False where none is near.
  bool fluxHistogram(const Vec3& p, const Frame& frame, int thetaCells, int phiCells,
                     std::vector<float>& cells) const override;
  // The oracle that answers the shadow rays of the light samples at gather rays' landing points
  // (SourceDirect::Sample); null: every one is traced.
  void useShadowOracle(const ShadowOracle* oracle) { shadowOracle_ = oracle; }

  // Once prepared: frees the sensors' values the pixel loop does not read (SensorField::keepOnly).
  // It reads the landing blend (irradiance()) and, when `cameraBlend` (the "sensors" mode),
  // cameraIndirect()'s blend of the indirect irradiance.
  void keepOnlyWhatIsRead(bool cameraBlend);

  OracleAnswers answers() const;
  void setAnswers(const OracleAnswers& total);  // replaces the counts (the sums over ranks)
  std::size_t bytes() const { return sensorBytes() + sensorIndexBytes() + guideBytes(); }
  std::size_t sensorBytes() const { return field_.tableBytes(); }       // normals, values, free discs
  std::size_t sensorIndexBytes() const { return field_.indexBytes(); }  // the kd-tree over their positions
  std::size_t guideBytes() const { return guide_.bytes(); }             // the gather's reflected agents
  std::size_t sensors() const { return field_.size(); }
  float medianDistance() const { return field_.medianDistance(); }
  const TransportStats& transport() const { return transport_; }
  // The sensors, their values as the transport left them (until keepOnlyWhatIsRead).
  const SensorField& field() const { return field_; }
  std::size_t guideAgents() const { return guide_.size(); }

 private:
  Rgb gatherSensors(const Vec3& p, const Vec3& n, int rays, Sampler& rng, std::uint64_t* rayCount) const;
  SensorValue landingValue() const;  // the value the landing blend reads (SourceDirect)
  Rgb landingIrradiance(const Vec3& p, const Vec3& n, Sampler& sampler, std::uint64_t* rays) const;

  const Scene& scene_;
  AlaOracleSettings settings_;
  const ShadowOracle* shadowOracle_ = nullptr;
  SensorField field_;
  TransportStats transport_;
  // The reflected agents as photons (position, arrival direction, normal, flux), the gather's guide.
  PointKdTree<Photon> guide_;
  mutable tbb::enumerable_thread_specific<OracleAnswers> answers_;
};

}  // namespace lighting
