#pragma once
// `--integrator ala-path`: the path tracer (next-event estimation, MIS with the power heuristic,
// Fresnel glass) guided by what the agents learnt before the first pixel (paper section 6: "handle
// importance sampling in each intersection related to the whole light distribution in the
// scene", "halting or not path tracing recursion").
//   prepare  cast the agents (cast_s; with "irradiance": "sensors" the whole swarm, its sensors
//            and their transport, as for ala: network_s, deploy_s, irradiance_refine_s), trace
//            the caustic photons of a scene with mirrors or glass (`photons` emitted; caustic_s),
//            follow the camera's coarse paths, then build the guide field (guide_field.h;
//            guide_s); the agents, the sensors and the photons are freed
//   Li       at every diffuse vertex with a guide, the direction comes from a one-sample mixture
//            of the site's caustic lobes (probability caustic_share, where caustic photons
//            landed), its guide (guide_share of the rest) and the BSDF, weighted by the mixture's
//            density, which also enters the MIS weights of the light samples and of the emission
//            the path finds; the light of the next-event estimate is chosen by the site's light
//            probabilities (several lights); the adjoint roulette compares each diffuse vertex's
//            expected contribution (the path's throughput x albedo / pi x the site's irradiance)
//            with the pixel's (the same at the first diffuse vertex): below 1 / window of it the
//            path survives with that ratio as probability, above window times it is split in up
//            to max_split paths, each carrying its share. Every weight keeps the estimate
//            unbiased: the image converges to the path tracer's.
// No irradiance is interpolated, and no shadow ray is skipped unless shadow_probability < 1
// (then with its weight): the agents decide where the samples go, not what they are worth. See
// docs/ala.md, "Guiding the path tracer".

#include <tbb/enumerable_thread_specific.h>

#include <memory>

#include "lighting/ala/ala_path_settings.h"
#include "lighting/ala/guide_field.h"
#include "lighting/render/integrator.h"

namespace lighting {

// What the guided path tracer did at a diffuse vertex, recorded per pixel for the oracle AOV
// layer (render/aov.h) under kGuideDecisions, index for index: drew its direction from the guide,
// from the BSDF (at a site with a guide), had no guide (the BSDF alone), or drew it from the
// site's caustic lobes.
enum class GuideDecision { Guided, Bsdf, Unguided, Caustic };
inline const DecisionGroup kGuideDecisions{"guide", {"from_guide", "from_bsdf", "no_guide", "from_caustic"}};

class AlaPathIntegrator : public TileIntegrator {
 public:
  explicit AlaPathIntegrator(AlaPathSettings settings = {}) : settings_(std::move(settings)) {}
  std::string name() const override { return "ala-path"; }
  nlohmann::json settings() const override { return settings_.toJson(); }
  void preflight(const Scene& scene, const RenderOptions& options,
                 const SettingOrigin& origin) const override;
  std::vector<RunInput> inputFiles() const override;
  DecisionGroup decisionGroup() const override { return kGuideDecisions; }
  const GuideField& guide() const { return guide_; }

  // The pixel loop's counters, by position (pixelCounters).
  enum Counter : std::size_t {
    kDiffuseVertices,   // diffuse vertices that scattered
    kGuidedDirections,  // of those, directions drawn from a guide
    kMixtureVertices,   // of those, vertices with a guide (the mixture was used)
    kRouletteAsked,     // adjoint roulette decisions (vertices whose expected contribution was known)
    kRouletteKilled,
    kRouletteSurvived,
    kSplits,             // vertices that split the path
    kSplitPaths,         // paths those splits added
    kThroughputKilled,   // paths ended by the throughput roulette (no estimate)
    kCausticDirections,  // directions drawn from a site's caustic lobes
    kCounters
  };

 protected:
  void prepare(const Scene& scene, const RenderOptions& options) override;
  Rgb Li(const Scene& scene, const Ray& ray, Sampler& sampler, RayCounts& counts) const override;
  void report(nlohmann::json& stats) const override;
  std::vector<std::pair<std::string, double>> rankPhaseTimes() const override;
  std::vector<std::uint64_t> pixelCounters() const override;
  void setPixelCounters(const std::vector<std::uint64_t>& sums) override;

 private:
  class MixtureDensity;
  struct PathState;
  struct PathStack;
  struct Sample;
  // A thread's counters, on a cache line of their own (two threads' would otherwise share one).
  struct alignas(64) Counts {
    std::uint64_t c[kCounters] = {};
  };
  // The adjoint roulette at a diffuse vertex: 0 (the path ends), 1, or the paths it splits into;
  // `decided` says that it decided (the throughput roulette then does not play).
  int adjointRoulette(PathState& s, const Material& m, const GuideField::Site* site, Sample& x,
                      bool& decided) const;
  // A diffuse vertex: the roulette, the light sample, the direction of each path; false when the
  // path ends there.
  bool diffuseVertex(const Scene& scene, const SurfaceHit& hit, const Material& m, const Vec3& wo,
                     PathState& s, Sample& x, bool& decided) const;
  // One direction at a diffuse vertex, from the mixture (or the BSDF where there is no guide), with
  // its density and its weight f |cos| / pdf; false when none.
  bool scatter(const Material& m, const SurfaceHit& hit, const Vec3& wo, const MixtureDensity* mixture,
               const Frame& frame, const GuideField::Site* site, Sample& x, Vec3& wi, float& pdf,
               Rgb& weight) const;

  AlaPathSettings settings_;
  int maxDepth_ = 32;
  GuideField guide_;
  nlohmann::json swarmFigures_;
  double castSeconds_ = 0, networkSeconds_ = 0, deploySeconds_ = 0, refineSeconds_ = 0, guideSeconds_ = 0;
  std::uint64_t transportRays_ = 0;
  std::size_t cameraPoints_ = 0;
  double causticSeconds_ = 0;
  std::uint64_t causticEmitted_ = 0;
  // The caustic photons of the guide (none in a scene without mirrors or glass).
  std::vector<Photon> traceCaustics(const Scene& scene, const RenderOptions& options);
  // After the agents are cast (and, with "irradiance": "sensors", their sensors solved: `field`),
  // the caustic photons and the guide field over the camera's `points`, timed as caustic_s and
  // (with the points' own time, which prepare takes) guide_s.
  void buildGuide(const Scene& scene, const RenderOptions& options, const std::vector<CastAgent>& agents,
                  const SensorField* field, const std::vector<GuideField::SurfacePoint>& points);
  mutable tbb::enumerable_thread_specific<Counts> counts_;
  std::vector<std::uint64_t> totals_;  // set by setPixelCounters (the sums over ranks), else empty
  std::vector<std::uint64_t> sums() const;
};

}  // namespace lighting
