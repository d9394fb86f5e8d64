#pragma once
// `--integrator ala`: photon mapping with Autonomous Lighting Agents (paper 4.4).
//   prepare  cast the agents, build the networks, deploy the sensors (AlaSwarm; timed as
//            cast_s, network_s, deploy_s), then the caustic map if the scene has a mirror or
//            glass surface (the photon tracer, caustic paths only, `photons` emitted).
//   Li       the photon mapper's camera path (firstDiffuseHit: mirrors and glass by sampled
//            specular tracing); at the first diffuse hit:
//              direct     light sampling, the ALA shadow oracle instead of shadow photons
//              caustics   the caustic map's density estimate (as pm)
//              indirect   albedo / pi x the irradiance the ALA irradiance oracle answers:
//                         "cache" mode, the irradiance cache or a final gather, both reading
//                         the agents' sensors where the gather rays land; "sensors" mode,
//                         the sensors blended or a gather (irradiance_oracle.h)
//   No direct, global or shadow photon map is built: listed under `skipped` with the reason.
// See docs/ala.md.

#include <memory>

#include "lighting/ala/ala_settings.h"
#include "lighting/ala/irradiance_oracle.h"
#include "lighting/ala/shadow_oracle.h"
#include "lighting/ala/swarm.h"
#include "lighting/photon/gather_pipeline.h"
#include "lighting/photon/photon_maps.h"
#include "lighting/render/integrator.h"

namespace lighting {

class AlaIntegrator : public TileIntegrator {
 public:
  explicit AlaIntegrator(AlaSettings settings = {}) : settings_(std::move(settings)) {}
  std::string name() const override { return "ala"; }
  nlohmann::json settings() const override { return settings_.toJson(); }
  const AlaSettings& alaSettings() const { return settings_; }
  // Before any work: the agents' and the caustic photons' memory, and the model file (read as
  // the swarm will read it, with ALA's limits: model_file.h).
  void preflight(const Scene& scene, const RenderOptions& options,
                 const SettingOrigin& origin) const override;
  // The model file, unless the built-in model is used.
  std::vector<RunInput> inputFiles() const override;
  // The indirect-irradiance decisions (irradiance_oracle.h), whichever irradiance mode is used.
  DecisionGroup decisionGroup() const override { return kIrradianceDecisions; }

  // After rendering, the swarm's simulation is there only with the `keep_swarm` setting, which
  // a tool that reads the agents afterwards (ala-bench's LUDD figures) turns on here.
  void keepSwarm(bool keep) { settings_.keepSwarm = keep; }
  // The options of the swarm prepare() casts for a render with `options` (agents, seed,
  // threads, model file and the kinds the oracles read, from the settings).
  AlaSwarmOptions swarmOptions(const RenderOptions& options) const;
  // The next render uses this swarm (begun, any of its phases run: prepare() runs the others)
  // instead of casting its own; it renders the image of a swarm cast with swarmOptions().
  void useSwarm(std::unique_ptr<AlaSwarm> swarm) { given_ = std::move(swarm); }
  const AlaSwarm& swarm() const { return *swarm_; }
  const AlaShadowOracle* shadowOracle() const { return shadow_.get(); }
  const AlaIrradianceOracle* irradianceOracle() const { return irradiance_.get(); }

 protected:
  void prepare(const Scene& scene, const RenderOptions& options) override;
  Rgb Li(const Scene& scene, const Ray& ray, Sampler& sampler, RayCounts& counts) const override;
  void report(nlohmann::json& stats) const override;
  // cast_s, network_s, deploy_s, irradiance_refine_s, cache_s, caustic_s of this rank.
  std::vector<std::pair<std::string, double>> rankPhaseTimes() const override;
  // The irradiance cache's lookups and both oracles' answers.
  std::vector<std::uint64_t> pixelCounters() const override;
  void setPixelCounters(const std::vector<std::uint64_t>& sums) override;

 private:
  AlaSettings settings_;
  int maxDepth_ = 32;
  bool caustics_ = false, indirect_ = true;
  std::vector<std::pair<std::string, std::string>> skipped_;
  std::unique_ptr<AlaSwarm> swarm_, given_;
  std::unique_ptr<AlaShadowOracle> shadow_;
  std::unique_ptr<AlaIrradianceOracle> irradiance_;
  GatherPipeline pipeline_;  // "cache" mode: the final gathers and the cache over irradiance_
  std::unique_ptr<PhotonMaps> caustic_;
  double causticSeconds_ = 0, refineSeconds_ = 0;
  std::uint64_t causticEmitted_ = 0;
  std::uint64_t causticCulled_ = 0;
  // The swarm's figures and its framework containers' bytes, read before it is released.
  nlohmann::json swarmFigures_;
  std::uint64_t swarmBuiltBytes_ = 0;
  nlohmann::json preparationMemory_;  // stats.memory.ala_preparation
  void summariseSwarm();
  void reportMemory(nlohmann::json& stats) const;
};

}  // namespace lighting
