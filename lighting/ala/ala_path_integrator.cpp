#include "lighting/ala/ala_path_integrator.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>

#include "lighting/ala/distributed_cast.h"
#include "lighting/ala/guide_inputs.h"
#include "lighting/ala/irradiance_oracle.h"
#include "lighting/ala/run_checks.h"
#include "lighting/ala/swarm.h"
#include "lighting/core/interrupt.h"
#include "lighting/core/stopwatch.h"
#include "lighting/photon/photon_tracer.h"
#include "lighting/render/bsdf.h"
#include "lighting/render/direct_light.h"

namespace lighting {

namespace {
constexpr int kThroughputRouletteDepth = 3;  // the path tracer's
constexpr int kMaxPaths = 16;                // paths one camera sample may hold (splits included)
}  // namespace

// The density of the mixture a guided diffuse vertex draws its direction from: its caustic lobes
// (share `caustic`, where the site has them), its guide (share `guide`, where it has one) and the
// BSDF (the rest).
class AlaPathIntegrator::MixtureDensity : public ScatterDensity {
 public:
  MixtureDensity(const GuideField& field, const GuideField::Site& site, const Frame& frame, float caustic,
                 float guide, const Material& m, const SurfaceHit& hit, const Vec3& wo)
      : field_(field),
        site_(site),
        frame_(frame),
        caustic_(caustic),
        guide_(guide),
        m_(m),
        hit_(hit),
        wo_(wo) {}
  float pdf(const Vec3& wi) const override {
    float p = (1.0f - caustic_ - guide_) * bsdfPdf(m_, hit_, wo_, wi);
    if (guide_ > 0) p += guide_ * field_.pdf(site_, frame_, wi);
    if (caustic_ > 0) p += caustic_ * field_.causticPdf(site_, hit_.p, wi);
    return p;
  }
  float causticShare() const { return caustic_; }
  float guideShare() const { return guide_; }

 private:
  const GuideField& field_;
  const GuideField::Site& site_;
  const Frame& frame_;
  float caustic_, guide_;
  const Material& m_;
  const SurfaceHit& hit_;
  const Vec3& wo_;
};

// One path of a camera sample, about to trace `ray` (a split pushes its siblings).
struct AlaPathIntegrator::PathState {
  Ray ray;
  Rgb beta{1.0f};
  int depth = 0;
  bool specularBounce = true;  // the camera "bounce" sees emitters unweighted
  float prevPdf = 0;
  Vec3 prevP;
  const float* prevLightPmf = nullptr;
  float prevLightSample = 1.0f;  // the probability of the light sample taken there
};

// The paths of a camera sample waiting to be traced, left uninitialised until pushed (a camera
// sample seldom splits: constructing every slot would cost more than most of its paths).
struct AlaPathIntegrator::PathStack {
  union {
    PathState slot[kMaxPaths];
  };
  PathStack() {}
  PathState& operator[](int i) { return slot[i]; }
};

void AlaPathIntegrator::preflight(const Scene& scene, const RenderOptions& options,
                                  const SettingOrigin& origin) const {
  TileIntegrator::preflight(scene, options, origin);
  preflightAgents(scene, settings_.agents, settings_.photons, settings_.modelFile, origin);
}

std::vector<RunInput> AlaPathIntegrator::inputFiles() const { return alaModelInputs(settings_.modelFile); }

std::vector<Photon> AlaPathIntegrator::traceCaustics(const Scene& scene, const RenderOptions& options) {
  causticSeconds_ = 0;
  causticEmitted_ = 0;
  if (!scene.hasSpecular() || settings_.photons == 0) return {};
  auto t0 = std::chrono::steady_clock::now();
  TracedPhotons traced =
      traceCausticPhotons(scene, settings_.photons, options.seed, maxDepth_, options.stop, options.comm);
  causticEmitted_ = traced.emitted;
  causticSeconds_ = secondsSince(t0);
  return std::move(traced.caustic);
}

void AlaPathIntegrator::buildGuide(const Scene& scene, const RenderOptions& options,
                                   const std::vector<CastAgent>& agents, const SensorField* field,
                                   const std::vector<GuideField::SurfacePoint>& points) {
  const std::vector<Photon> caustic = traceCaustics(scene, options);
  auto t0 = std::chrono::steady_clock::now();
  guide_.build(scene, agents, points, field, settings_.guide, options.seed,
               caustic.empty() ? nullptr : &caustic);
  guideSeconds_ += secondsSince(t0);
}

void AlaPathIntegrator::prepare(const Scene& scene, const RenderOptions& options) {
  maxDepth_ = options.maxDepth;
  for (Counts& c : counts_) c = Counts{};
  totals_.clear();
  castSeconds_ = networkSeconds_ = deploySeconds_ = refineSeconds_ = 0;
  transportRays_ = 0;
  // The camera's points (timed with the guide field, which they make sites of), before the cast,
  // which reads them when it is guided.
  auto tp = std::chrono::steady_clock::now();
  const auto points = cameraPoints(scene, options, settings_.cameraStride, settings_.cameraVertices);
  cameraPoints_ = points.size();
  guideSeconds_ = secondsSince(tp);
  if (settings_.irradiance == GuideIrradiance::Agents) {
    // The cast alone: the agents are the guide's data and their flux density its irradiance.
    auto t0 = std::chrono::steady_clock::now();
    CastOptions co;
    co.agents = settings_.agents;
    co.seed = options.seed;
    co.maxCrossings = settings_.maxCrossings;
    co.maxBounces = settings_.maxBounces;
    co.stop = options.stop;
    std::int64_t guided = std::llround(static_cast<double>(co.agents) * settings_.guidedCast);
    if (guided >= co.agents) guided = 0;  // too few agents for two casts
    const CastResult cast =
        castForGuide(scene, options, co, guided, points, settings_.guide.cell * scene.radius());
    castSeconds_ = secondsSince(t0);
    buildGuide(scene, options, cast.agents, nullptr, points);
    swarmFigures_ = {{"agents_cast", cast.cast},
                     {"guided_casts", guided},
                     {"cast_rays", cast.rays},
                     {"agents", cast.agents.size()}};
    return;
  }
  AlaSwarmOptions so;
  so.agents = settings_.agents;
  so.seed = options.seed;
  so.threads = options.threads;
  so.maxCrossings = settings_.maxCrossings;
  so.maxBounces = settings_.maxBounces;
  so.modelFile = settings_.modelFile;
  so.stop = options.stop;
  so.comm = options.comm;
  so.deployOnly = {"irradiance"};  // the guide's irradiance reads these alone
  AlaSwarm swarm;
  swarm.build(scene, so);
  throwIfStopped(options.stop, "deploying the sensors");
  castSeconds_ = swarm.castSeconds();
  networkSeconds_ = swarm.networkSeconds();
  deploySeconds_ = swarm.deploySeconds();

  auto tr = std::chrono::steady_clock::now();
  AlaOracleSettings oracleSettings = settings_.oracle;
  oracleSettings.guideAgents = 0;  // the guide field reads the cast agents itself
  AlaIrradianceOracle sensors(scene, swarm, oracleSettings, options.comm, nullptr);
  throwIfStopped(options.stop, "refining the irradiance sensors");
  refineSeconds_ = secondsSince(tr);
  transportRays_ = sensors.transport().rays;

  buildGuide(scene, options, swarm.cast().agents, &sensors.field(), points);
  swarmFigures_ = {{"agents_cast", swarm.cast().cast},
                   {"cast_rays", swarm.cast().rays},
                   {"agents", swarm.cast().agents.size()},
                   {"sensors", sensors.sensors()}};
}  // the swarm and the sensors are freed here: the pixel loop reads the guide field alone

// One camera sample: its paths (the camera's and those splits add), what they found, and the
// pixel's expected contribution that the adjoint roulette compares with (< 0: not yet known).
struct AlaPathIntegrator::Sample {
  Sample(Sampler& s, RayCounts& r) : sampler(s), counts(r) {}
  Sampler& sampler;
  RayCounts& counts;
  Counts c;  // this sample's, added to the thread's once it is done
  Rgb L{0.0f};
  float pixel = -1;
  PathStack stack;
  int pending = 0, paths = 1;
};

Rgb AlaPathIntegrator::Li(const Scene& scene, const Ray& cameraRay, Sampler& sampler,
                          RayCounts& counts) const {
  Sample x(sampler, counts);
  x.stack[x.pending] = PathState{};
  x.stack[x.pending++].ray = cameraRay;
  while (x.pending > 0) {
    PathState s = x.stack[--x.pending];
    // depth = index of the surface vertex; a path ending at vertex k has k + 1 segments.
    for (;; ++s.depth) {
      SurfaceHit hit;
      if (s.depth > 0) ++counts.indirect;       // a ray after the camera's, counted as it is traced
      if (!scene.intersect(s.ray, hit)) break;  // no environment light
      const Vec3 wo = -s.ray.direction;
      const Material& m = scene.materials[static_cast<std::size_t>(hit.material)];
      if (hit.light >= 0) {
        const Rgb Le = scene.lights[static_cast<std::size_t>(hit.light)].emitted(hit.ng, wo);
        if (!isBlack(Le)) {
          const float w = s.specularBounce ? 1.0f
                                           : emissionMisWeight(scene, s.prevP, s.prevPdf, s.ray, hit,
                                                               s.prevLightPmf, s.prevLightSample);
          x.L += s.beta * Le * w;
        }
        break;  // emitters do not reflect
      }
      if (s.depth + 2 > maxDepth_) break;  // no segment left for light to arrive through
      bool decided = false;                // did the adjoint roulette decide at this vertex?
      if (m.isDiffuse()) {
        if (!diffuseVertex(scene, hit, m, wo, s, x, decided)) break;
      } else {
        BsdfSample bs;
        const Vec2 u = sampler.next2D();
        const float uLobe = sampler.next1D();
        if (!bsdfSample(m, hit, wo, u, uLobe, TransportMode::Radiance, bs)) break;
        s.beta *= bs.weight;
        s.specularBounce = bs.delta;
        s.prevPdf = bs.pdf;
        s.prevP = hit.p;
        s.prevLightPmf = nullptr;
        s.prevLightSample = 1.0f;
        s.ray = scene.spawnRay(hit, bs.wi);
      }
      if (!decided && s.depth >= kThroughputRouletteDepth) {
        const float q = std::max(0.05f, 1.0f - maxComponent(s.beta));
        if (sampler.next1D() < q) {
          ++x.c.c[kThroughputKilled];
          break;
        }
        s.beta /= 1.0f - q;
      }
      if (isBlack(s.beta)) break;
    }
  }
  Counts& total = counts_.local();  // once per camera sample
  for (std::size_t i = 0; i < kCounters; ++i) total.c[i] += x.c.c[i];
  return x.L;
}

int AlaPathIntegrator::adjointRoulette(PathState& s, const Material& m, const GuideField::Site* site,
                                       Sample& x, bool& decided) const {
  if (settings_.roulette != GuidedRoulette::Adjoint || !site || !(site->irradiance > 0)) return 1;
  const float expected = luminance(s.beta * m.albedo) * kInvPi * site->irradiance;
  if (x.pixel < 0) {  // the first diffuse vertex: the pixel's own estimate
    x.pixel = expected;
    return 1;
  }
  if (!(x.pixel > 0)) return 1;
  decided = true;
  ++x.c.c[kRouletteAsked];
  const float window = settings_.rouletteWindow, r = expected / x.pixel;
  if (r < 1.0f / window) {
    const float q = std::max(settings_.rouletteMinSurvival, r);
    if (x.sampler.next1D() >= q) {
      ++x.c.c[kRouletteKilled];
      return 0;
    }
    ++x.c.c[kRouletteSurvived];
    s.beta = s.beta / q;
    return 1;
  }
  if (r > window) return std::min({settings_.maxSplit, static_cast<int>(r), kMaxPaths - x.paths + 1});
  return 1;
}

bool AlaPathIntegrator::diffuseVertex(const Scene& scene, const SurfaceHit& hit, const Material& m,
                                      const Vec3& wo, PathState& s, Sample& x, bool& decided) const {
  const Vec3 n = dot(hit.ns, wo) < 0 ? -hit.ns : hit.ns;
  const GuideField::Site* site = guide_.find(hit.p, n);
  const int split = adjointRoulette(s, m, site, x, decided);
  if (split == 0) return false;
  const float* lightPmf =
      settings_.lightSelection == GuidedLightSelection::Agents && scene.lights.size() > 1 && site
          ? guide_.lightPmf(*site)
          : nullptr;
  const float caustic = site && site->lobes != GuideField::kNone ? settings_.causticShare : 0.0f;
  const float share =
      site && site->guide != GuideField::kNone ? settings_.guideShare * (1.0f - caustic) : 0.0f;
  const bool guided = caustic > 0 || share > 0;
  const Frame frame(n);
  DirectOptions direct;
  direct.lightPmf = lightPmf;
  const float lightSample = site ? site->lightSampleProbability : 1.0f;
  direct.sampleProbability = lightSample;
  std::optional<MixtureDensity> mixture;
  if (guided) {
    mixture.emplace(guide_, *site, frame, caustic, share, m, hit, wo);
    direct.scatter = &*mixture;
  }
  x.L += s.beta * estimateDirect(scene, hit, m, wo, x.sampler, x.counts, direct);
  if (split > 1) {
    ++x.c.c[kSplits];
    x.c.c[kSplitPaths] += static_cast<std::uint64_t>(split - 1);
  }
  // One direction per path of the split; the last continues here, the others wait.
  const Rgb beta = s.beta / static_cast<float>(split);
  bool continued = false;
  for (int k = 0; k < split; ++k) {
    Vec3 wi;
    float pdf = 0;
    Rgb weight;  // f |cos| / pdf
    if (!scatter(m, hit, wo, guided ? &*mixture : nullptr, frame, site, x, wi, pdf, weight)) continue;
    PathState next;
    next.beta = beta * weight;
    next.specularBounce = false;
    next.prevPdf = pdf;
    next.prevP = hit.p;
    next.prevLightPmf = lightPmf;
    next.prevLightSample = lightSample;
    next.ray = scene.spawnRay(hit, wi);
    if (k + 1 < split) {
      next.depth = s.depth + 1;  // it starts at the next vertex when it is taken up
      x.stack[x.pending++] = next;
      ++x.paths;
    } else {
      next.depth = s.depth;  // the loop steps it to the next vertex
      s = next;
      continued = true;
    }
  }
  return continued;
}

bool AlaPathIntegrator::scatter(const Material& m, const SurfaceHit& hit, const Vec3& wo,
                                const MixtureDensity* mixture, const Frame& frame,
                                const GuideField::Site* site, Sample& x, Vec3& wi, float& pdf,
                                Rgb& weight) const {
  const Vec2 u = x.sampler.next2D();
  const float uLobe = x.sampler.next1D();
  BsdfSample bs;
  ++x.c.c[kDiffuseVertices];
  if (!mixture) {
    // No guide here: the path tracer's own step.
    x.counts.recordDecision(static_cast<std::size_t>(GuideDecision::Unguided));
    if (!bsdfSample(m, hit, wo, u, uLobe, TransportMode::Radiance, bs)) return false;
    wi = bs.wi;
    pdf = bs.pdf;
    weight = bs.weight;
    return !isBlack(weight);
  }
  // The mixture: one number picks the caustic lobes (below their share), the guide (the next
  // share) or the BSDF, and is reused (rescaled) as the lobe's or the guide cell's choice.
  ++x.c.c[kMixtureVertices];
  const float caustic = mixture->causticShare(), share = mixture->guideShare();
  const float uSelect = x.sampler.next1D();
  if (uSelect < caustic) {
    wi = guide_.sampleCaustic(*site, hit.p, uSelect / caustic, u);
    ++x.c.c[kCausticDirections];
    x.counts.recordDecision(static_cast<std::size_t>(GuideDecision::Caustic));
  } else if (uSelect < caustic + share) {
    wi = guide_.sample(*site, frame, (uSelect - caustic) / share, u);
    ++x.c.c[kGuidedDirections];
    x.counts.recordDecision(static_cast<std::size_t>(GuideDecision::Guided));
  } else {
    if (!bsdfSample(m, hit, wo, u, uLobe, TransportMode::Radiance, bs)) return false;
    wi = bs.wi;
    x.counts.recordDecision(static_cast<std::size_t>(GuideDecision::Bsdf));
  }
  pdf = mixture->pdf(wi);
  const Rgb f = bsdfEvalCos(m, hit, wo, wi);
  if (!(pdf > 0) || isBlack(f)) return false;
  weight = f / pdf;
  return true;
}

std::vector<std::uint64_t> AlaPathIntegrator::sums() const {
  if (!totals_.empty()) return totals_;
  std::vector<std::uint64_t> total(kCounters, 0);
  for (const Counts& c : counts_)
    for (std::size_t i = 0; i < kCounters; ++i) total[i] += c.c[i];
  return total;
}

std::vector<std::uint64_t> AlaPathIntegrator::pixelCounters() const { return sums(); }

void AlaPathIntegrator::setPixelCounters(const std::vector<std::uint64_t>& sums) {
  if (sums.size() != kCounters)
    throw std::logic_error("ala-path: expected " + std::to_string(kCounters) + " pixel counters");
  totals_ = sums;
}

std::vector<std::pair<std::string, double>> AlaPathIntegrator::rankPhaseTimes() const {
  return {{"cast_s", castSeconds_},     {"network_s", networkSeconds_},
          {"deploy_s", deploySeconds_}, {"irradiance_refine_s", refineSeconds_},
          {"guide_s", guideSeconds_},   {"caustic_s", causticSeconds_}};
}

void AlaPathIntegrator::report(nlohmann::json& stats) const {
  const std::vector<std::uint64_t> t = sums();
  auto share = [](std::uint64_t part, std::uint64_t whole) {
    return whole > 0 ? static_cast<double>(part) / static_cast<double>(whole) : 0.0;
  };
  stats["ala"] = swarmFigures_;
  stats["ala"]["transport_rays"] = transportRays_;
  stats["guide"] = {{"sites", guide_.sites()},
                    {"source", std::string(kGuideSources.name(settings_.guide.source))},
                    {"rays", guide_.rays()},
                    {"camera_points", cameraPoints_},
                    {"caustic_photons_emitted", causticEmitted_},
                    {"guided_sites", guide_.guidedSites()},
                    {"shadowed_sites", guide_.shadowedSites()},
                    {"caustic_sites", guide_.causticSites()},
                    {"caustic_lobes", guide_.causticLobes()},
                    {"caustic_share", settings_.causticShare},
                    {"caustic_directions", t[kCausticDirections]},
                    {"selection_probability", settings_.guideShare},
                    {"diffuse_vertices", t[kDiffuseVertices]},
                    {"mixture_vertices", t[kMixtureVertices]},
                    {"guided_directions", t[kGuidedDirections]},
                    {"guided_share", share(t[kGuidedDirections], t[kDiffuseVertices])},
                    {"mixture_share", share(t[kMixtureVertices], t[kDiffuseVertices])}};
  stats["roulette"] = {{"mode", std::string(kGuidedRoulettes.name(settings_.roulette))},
                       {"asked", t[kRouletteAsked]},
                       {"killed", t[kRouletteKilled]},
                       {"survived", t[kRouletteSurvived]},
                       {"splits", t[kSplits]},
                       {"split_paths", t[kSplitPaths]},
                       {"throughput_killed", t[kThroughputKilled]}};
  stats["memory"]["guide_bytes"] = guide_.bytes();
  stats["time"]["cast_s"] = castSeconds_;
  stats["time"]["network_s"] = networkSeconds_;
  stats["time"]["deploy_s"] = deploySeconds_;
  stats["time"]["irradiance_refine_s"] = refineSeconds_;
  stats["time"]["guide_s"] = guideSeconds_;
  stats["time"]["caustic_s"] = causticSeconds_;
  addSkipped(stats, "shadow_oracle", "ala-path: every shadow ray is traced (the estimate stays unbiased)");
  addSkipped(stats, "photon_maps", "ala-path: the agents guide the paths; no density estimate is made");
}

}  // namespace lighting
