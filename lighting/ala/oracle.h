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
// (AlaIrradianceOracle), answered in one of two ways (AlaSettings::irradianceMode):
//   "cache" (default)  the agents' irradiance sensors are the radiance store of a final
//            gather (they replace the photon mapper's direct and global maps and radiance
//            photons, as the paper's section 5 says the agents do): a camera hit is answered
//            by the irradiance cache (photon/irradiance_cache.h) when a record covers it, and
//            recomputed by a final gather otherwise; every gather ray reads, where it lands,
//            the total irradiance (direct + indirect) of the sensors there (GatherSource).
//   "sensors"  the paper's rule as printed: the mean distance from the point to its closest
//            irradiance sensors (those with a normal within ~25 degrees) against the median
//            distance, which Table 1 gives as "the mean distance between objects": we take
//            the mean edge length of the proximity network (times `irradianceMedianFactor`).
//            Farther, or too few sensors: YES, recompute (a gather reading the sensors); else
//            interpolate the sensors' indirect irradiance with inverse-distance weights.
// Either way the sensors' values are first refined: each pass re-gathers at every sensor,
// the rays reading the sensors where they land, one more bounce per pass.

#include <tbb/enumerable_thread_specific.h>

#include <memory>
#include <string>
#include <vector>

#include "framework/distributed/comm.h"
#include "framework/graph/spatial_index.h"
#include "lighting/ala/sensors.h"
#include "lighting/ala/swarm.h"
#include "lighting/photon/final_gather.h"
#include "lighting/photon/point_kd_tree.h"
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
  // each pass re-gathers at every sensor, and a gather ray reads the total irradiance of the
  // sensors where it lands, so each pass adds one bounce.
  int refinePasses = 4;
  int refineRays = 8;
  // true (AlaSettings::refinement "solve", the default): the sensors' light exchange is solved instead of
  // iterated by passes. Each sensor casts `transportRays` gather rays once; where a ray lands, the sensors
  // that serve that point (sourceLookup, inverse-distance weights) become the ones this sensor listens to,
  // with the ray's weight x albedo / rays as the coefficient (where none serves, one light sample there is a
  // constant term). The sensors then exchange their totals over that graph, step after step (no rays), until
  // the indirect values change by less than `transportTolerance` (relative, summed over the sensors) or
  // `transportSteps` steps: every bounce, no tail. false ("passes"): refinePasses passes of refineRays rays
  // and a geometric tail.
  bool solveTransport = true;
  int transportRays = 16;
  int transportSteps = 256;
  float transportTolerance = 1e-5f;
  // Sensors looked at where a gather ray lands (the source of the final gather and of the
  // refinement): the closest ones on that surface, inverse-distance weighted.
  int sourceLookup = 4;
  // true (AlaSettings::sourceDirect "sample", the default): where a render-time gather ray lands,
  // the sensors give the indirect irradiance and the direct part is one light sample there, its
  // shadow ray asked to the shadow oracle (useShadowOracle). false ("sensors"): the sensors'
  // direct values are blended too. Blending direct light over sensors whose normals differ by up
  // to acos(irradianceNormalCos) brightens the dark side of a shadow terminator (the floor under
  // the bunny read the lit flank's direct light: 2-3 times the reference there; docs/ala.md).
  bool sampleSourceDirect = true;
  // The final gather's guide (fluxHistogram): the light the reflected agents carry (casting.h:
  // agents cast from the lights and reflected as photons, each with the direction it arrived
  // from and its flux), read as the photon mapper reads its global photons (Jensen 1995): the
  // `guideAgents` nearest within guideRadius x the scene's radius. 0: no guide (the extra rays
  // then go to the first strata, final_gather.cpp's allocate).
  int guideAgents = 80;
  float guideRadius = 0.15f;
  int guideMinAgents = 16;  // fewer agents of that surface near the record: no guide there
};

struct OracleAnswers {
  std::uint64_t traced = 0, visible = 0, occluded = 0;  // shadow question
  std::uint64_t recomputed = 0, interpolated = 0;       // irradiance question
  // The per-thread counts replaced by one total.
  static void assign(tbb::enumerable_thread_specific<OracleAnswers>& perThread, const OracleAnswers& total) {
    perThread.clear();
    perThread.local() = total;
  }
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
  AlaShadowOracle(const AlaShadowOracle&) = delete;  // uncounted() refers to this object
  AlaShadowOracle& operator=(const AlaShadowOracle&) = delete;
  Visibility visibility(const SurfaceHit& hit, int light) const override;
  // The same answers, not counted: the light samples at gather rays' landing points
  // (AlaOracleSettings::sampleSourceDirect) ask here, so that the counts stay the camera hits'
  // shadow questions (the per-pixel AOV's; and the cache, built on every rank, is not counted
  // once per rank).
  const ShadowOracle& uncounted() const { return uncounted_; }
  OracleAnswers answers() const;
  void setAnswers(const OracleAnswers& total);  // replaces the counts (the sums over ranks)
  std::size_t bytes() const;                    // the voters and their slots
  std::size_t networkBytes() const;             // their proximity network

 private:
  struct Voter {
    Vec3 position, normal;
    std::int32_t light, crossings;
    bool yes;            // the paper's answer: sum of penumbra sensors - median > 0
    std::uint8_t state;  // 0: every penumbra sample unblocked, 2: every one blocked, 1: mixed or none
    bool reflected;      // cast by a reflection (casting.h): its penumbra sensors are its evidence
  };
  struct Uncounted final : ShadowOracle {
    explicit Uncounted(const AlaShadowOracle& o) : oracle(o) {}
    Visibility visibility(const SurfaceHit& hit, int light) const override {
      return oracle.decide(hit, light);
    }
    const AlaShadowOracle& oracle;
  };
  Visibility decide(const SurfaceHit& hit, int light) const;  // vote(), remembered per thread
  Visibility vote(const SurfaceHit& hit, int light) const;
  static std::uint64_t nextSerial();
  Uncounted uncounted_{*this};
  const Scene& scene_;
  AlaOracleSettings settings_;
  std::shared_ptr<const framework::SpatialIndex> agents_;
  std::vector<Voter> voters_;                        // by slot (Morton order)
  std::vector<std::uint32_t> slotOf_;                // population index -> slot
  std::vector<std::uint32_t> offsets_, neighbours_;  // the proximity network, by slot
  float radius_ = 0;
  std::uint64_t serial_;  // this oracle among all built in the process: the key of decide()'s memory
  mutable tbb::enumerable_thread_specific<OracleAnswers> answers_;
};

// What the sensors' light exchange did (AlaOracleSettings::refinement).
struct TransportStats {
  std::string method;          // "solve" or "passes"
  std::uint64_t rays = 0;      // gather rays cast for it
  std::uint64_t links = 0;     // sensor-to-sensor coefficients ("solve")
  std::uint64_t unserved = 0;  // landing points no sensor served: a light sample, the ray went on ("solve")
  int steps = 0;               // exchange steps (or passes)
  double change = 0;           // relative change of the last step ("solve")
  double tailShare = 0;        // share of the indirect light added as a tail ("passes")
};

class AlaIrradianceOracle : public GatherSource {
 public:
  // Over several ranks (`comm`), the sensors' probes and their gathers of the refinement are split
  // by sensor index range and joined (docs/distributed.md): every rank holds the same oracle.
  // `caustics` (a caustic photon map, or null): its irradiance at each sensor is light arriving
  // there after mirrors and glass (L S+ D), which the sensors' light samples cannot see; it joins
  // the light the sensors pass on (the transport's source terms and the render-time blend).
  AlaIrradianceOracle(const Scene& scene, const AlaSwarm& swarm, const AlaOracleSettings& settings,
                      const framework::Comm* comm = nullptr, const PhotonMaps* caustics = nullptr);
  // Indirect irradiance at (p, n): interpolated from sensors or recomputed with `sampler`.
  Rgb indirect(const Vec3& p, const Vec3& n, Sampler& sampler, RayCounts& counts) const;
  OracleAnswers answers() const;
  void setAnswers(const OracleAnswers& total);  // replaces the counts (the sums over ranks)
  std::size_t bytes() const;
  std::size_t sensors() const { return index_.size(); }
  float medianDistance() const { return median_; }
  const TransportStats& transport() const { return transport_; }

  // Inverse-distance interpolation of the closest sensors facing n; false if fewer than
  // irradianceMinSensors. `meanDistance` receives their mean distance.
  bool interpolate(const Vec3& p, const Vec3& n, Rgb& out, float& meanDistance) const;
  // A cosine-distributed gather whose diffuse hits return albedo / pi x the sensors' total
  // irradiance there (irradiance(), below).
  Rgb gather(const Vec3& p, const Vec3& n, int rays, Sampler& rng, std::uint64_t* rayCount) const;

  // GatherSource: the total irradiance (direct + indirect) of the closest `sourceLookup`
  // sensors of the surface at (p, n), inverse-distance weighted; where no sensor serves, one
  // light sample plus a cosine ray onwards to where sensors serve (totalOrContinue; its rays
  // counted in `counts.indirect`).
  Rgb irradiance(const Vec3& p, const Vec3& n, Sampler& sampler, RayCounts& counts) const override;
  // The same without the fallback; false where no sensor serves.
  bool total(const Vec3& p, const Vec3& n, Rgb& out) const;
  // GatherSource: the flux of the reflected agents near p by the direction they arrived from,
  // which steers the gather's extra rays (guideHistogram, photon_maps.h). False where none is near.
  bool fluxHistogram(const Vec3& p, const Frame& frame, int thetaCells, int phiCells,
                     std::vector<float>& cells) const override;
  std::size_t guideAgents() const { return guide_.size(); }
  // The oracle that answers the shadow rays of the light samples at gather rays' landing points
  // (sampleSourceDirect); null: every one is traced.
  void useShadowOracle(const ShadowOracle* oracle) { shadowOracle_ = oracle; }

 private:
  struct Blend {
    Rgb value{0.0f};
    int used = 0;  // sensors that served
    float meanDistance = 0;
  };
  template <typename Value>
  Blend blend(const Vec3& p, const Vec3& n, int k, Value&& value) const;
  // Where sensors serve, their indirect blend plus one light sample (sampleSourceDirect) or
  // total(); where none serves, one light sample plus a cosine ray onwards (oracle.cpp).
  Rgb totalOrContinue(const SensorSite& at, Sampler& sampler, std::uint64_t* rays) const;
  // Does sensor `s` (at squared distance d2) serve the point p on the surface query q?
  bool serves(const SurfaceQuery& q, const Vec3& p, std::uint32_t s, float d2) const;
  // The bounces beyond the refinement passes, as the tail of a geometric series (oracle.cpp).
  static double totalLuminance(const std::vector<Rgb>& values);
  void addBounceTail(const std::vector<double>& totals);
  void refineByPasses(std::uint64_t seed, const framework::Comm& comm);
  void solveTransport(std::uint64_t seed, const framework::Comm& comm);
  // The sensors serving (p, n), at most k, with their normalised inverse-distance weights.
  struct Served {
    std::uint32_t sensor;
    float weight;
  };
  void serving(const Vec3& p, const Vec3& n, int k, std::vector<Served>& out, float* meanDistance) const;
  TransportStats transport_;
  // The sensors' free discs (same_surface.h), probed once before the refinement.
  void probeSensors(const framework::Comm& comm);
  std::vector<FreeDisc> free_;
  std::vector<float> reach_;  // each sensor's free-disc radius: how far it may serve
  float probeRadius_ = 0, maxReach_ = 0;

  const Scene& scene_;
  AlaOracleSettings settings_;
  const ShadowOracle* shadowOracle_ = nullptr;
  std::vector<Vec3> normals_;
  // Each sensor's caustic irradiance (empty without a caustic map); also counted in direct_.
  std::vector<Rgb> caustic_;
  std::vector<Rgb> direct_, indirect_;
  struct SensorPoint {
    Vec3 position;
  };
  // The sensors' positions, in the order of the other tables; searches are bounded by the probe radius (a
  // farther sensor never serves), which keeps a query far from every sensor cheap.
  PointKdTree<SensorPoint> index_;
  float searchRadius2() const;
  const Vec3& position(std::size_t s) const { return index_.records()[s].position; }
  float median_ = 0;
  // The reflected agents as photons (position, arrival direction, normal, flux), the gather's guide.
  PointKdTree<Photon> guide_;
  mutable tbb::enumerable_thread_specific<OracleAnswers> answers_;
};

}  // namespace lighting
