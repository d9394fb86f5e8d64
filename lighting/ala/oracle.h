#pragma once
// The oracle (paper 4.4): the agents' answers to the renderer's "should I?" questions.
//
// Shadow question, "should I trace this shadow ray?" (AlaShadowOracle, a ShadowOracle):
//   1. The closest agent to the point (agent kd-tree) and its proximity-network neighbours
//      are the voters; only agents of the asked light, within `shadowRadius` scene radii, on
//      a surface facing the same way (normal cosine > 0.7 with the side facing the light) vote.
//      Fewer than `shadowMinAgents` voters: Unknown (trace).
//   2. Each voter answers the paper's question: (sum of its penumbra sensors - median) > 0
//      means YES, in penumbra or shadow. The robust answer is the median of the votes
//      (YES when at least half say YES): then Unknown, the shadow ray is traced.
//   3. A NO becomes Visible only when every voter crossed 0 surfaces towards that light and
//      every light sample of every penumbra sensor of every voter was unblocked; Occluded only
//      when every voter crossed > 0 surfaces and every light sample of every penumbra sensor
//      was blocked; anything else (variation) stays Unknown. So the oracle answers only where
//      all the local evidence agrees, and traces elsewhere.
//   An area light that straddles the plane of the point (both sides see it): Unknown.
//
// Irradiance question, "should I recompute the indirect irradiance here?"
// (AlaIrradianceOracle): the mean distance from the point to its closest irradiance sensors
// (kd-tree over the sensors, those with a normal within ~25 degrees) against the median
// distance, which Table 1 gives as "the mean distance between objects": we take the mean edge
// length of the proximity network (times `irradianceMedianFactor`). Farther, or too few
// sensors: YES, recompute (a one-bounce gather, like the sensors'); else interpolate the
// sensors' indirect irradiance with inverse-distance weights.

#include <tbb/enumerable_thread_specific.h>

#include <memory>
#include <vector>

#include "framework/graph/spatial_index.h"
#include "lighting/ala/swarm.h"
#include "lighting/photon/same_surface.h"
#include "lighting/render/direct_light.h"

namespace lighting {

struct AlaOracleSettings {
  float shadowRadius = 0.03f;  // scene radii
  int shadowMinAgents = 4;
  float penumbraMedian = 1.0f;  // Table 1
  int irradianceLookup = 12;
  float irradianceNormalCos = 0.9f;
  int irradianceMinSensors = 3;
  float irradianceMedianFactor = 2.0f;
  int recomputeRays = 32;
  // After deployment, the irradiance sensors' indirect values are refined this many times:
  // each pass re-gathers at every sensor, and a gather hit adds the interpolated indirect of
  // the sensors near it to its direct light, so each pass adds one bounce.
  int refinePasses = 2;
  int refineRays = 16;
};

struct OracleAnswers {
  std::uint64_t traced = 0, visible = 0, occluded = 0;  // shadow question
  std::uint64_t recomputed = 0, interpolated = 0;       // irradiance question
  void add(const OracleAnswers& o) {
    traced += o.traced;
    visible += o.visible;
    occluded += o.occluded;
    recomputed += o.recomputed;
    interpolated += o.interpolated;
  }
};

class AlaShadowOracle : public ShadowOracle {
 public:
  AlaShadowOracle(const Scene& scene, const AlaSwarm& swarm, const AlaOracleSettings& settings);
  Visibility visibility(const SurfaceHit& hit, int light) const override;
  OracleAnswers answers() const;
  std::size_t bytes() const;

 private:
  struct Voter {
    Vec3 position, normal;
    std::int32_t light, crossings;
    bool yes;            // the paper's answer: sum of penumbra sensors - median > 0
    std::uint8_t state;  // 0: every penumbra sample unblocked, 2: every one blocked, 1: mixed or none
  };
  const Scene& scene_;
  AlaOracleSettings settings_;
  std::shared_ptr<const framework::SpatialIndex> agents_;
  std::vector<Voter> voters_;
  std::vector<std::uint32_t> offsets_, neighbours_;  // the proximity network, by population index
  float radius_ = 0;
  mutable tbb::enumerable_thread_specific<OracleAnswers> answers_;
};

class AlaIrradianceOracle {
 public:
  AlaIrradianceOracle(const Scene& scene, const AlaSwarm& swarm, const AlaOracleSettings& settings);
  // Indirect irradiance at (p, n): interpolated from sensors or recomputed with `sampler`.
  Rgb indirect(const Vec3& p, const Vec3& n, Sampler& sampler, RayCounts& counts) const;
  OracleAnswers answers() const;
  std::size_t bytes() const;
  std::size_t sensors() const { return positions_.size(); }
  float medianDistance() const { return median_; }

  // Inverse-distance interpolation of the closest sensors facing n; false if fewer than
  // irradianceMinSensors. `meanDistance` receives their mean distance.
  bool interpolate(const Vec3& p, const Vec3& n, Rgb& out, float& meanDistance) const;
  // A cosine-distributed gather whose diffuse hits return albedo / pi x (their direct
  // irradiance, one light sample, + the interpolated indirect of the sensors).
  Rgb gather(const Vec3& p, const Vec3& n, int rays, Sampler& rng, std::uint64_t* rayCount) const;

 private:
  // The bounces beyond the refinement passes, as the tail of a geometric series (oracle.cpp).
  static double totalLuminance(const std::vector<Rgb>& values);
  void addBounceTail(const std::vector<double>& totals);
  // The sensors' free discs (same_surface.h), probed once before the refinement.
  void probeSensors();
  std::vector<FreeDisc> free_;
  float probeRadius_ = 0;

  const Scene& scene_;
  AlaOracleSettings settings_;
  std::vector<Vec3> positions_, normals_;
  std::vector<Rgb> indirect_;
  framework::SpatialIndex index_;
  float median_ = 0;
  mutable tbb::enumerable_thread_specific<OracleAnswers> answers_;
};

}  // namespace lighting
