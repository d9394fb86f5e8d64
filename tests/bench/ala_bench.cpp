// ala-bench ala SCENE: ALA against the photon mapper and the path tracer, each against a
// converged path-traced reference, measured in one run.
//
// ALA runs first; its total time (casting + networks + deployment + caustic map + pixels) is
// the budget. The path tracer gets exactly that budget (progressive passes, equal_time.h).
// The photon mapper's time is set by its photon count, not by a budget: it runs once with the
// given count, then once more with the count scaled by (budget / its time), clamped to
// [1/20, 4], so that it lands near the budget; both runs are reported.

#include <algorithm>
#include <chrono>
#include <iostream>
#include "lighting/app/registry.h"
#include "lighting/core/stopwatch.h"

#include "lighting/ala/ala_integrator.h"
#include "lighting/ala/ludd.h"
#include "lighting/ala/vec_bridge.h"
#include "lighting/film/image.h"
#include "lighting/integrators/pm/photon_mapper.h"
#include "lighting/render/integrator.h"
#include "lighting/scene/scene.h"
#include "tests/bench/bench.h"
#include "tests/bench/equal_time.h"
#include "tests/bench/reference.h"

namespace bench {

using lighting::secondsSince;

namespace {
struct AlaArgs {
  std::string scene;
  int threads = 2, width = 256, height = 256, spp = 4, referenceSpp = 4096;
  std::int64_t agents = 50000;
  std::int64_t photons = 0;         // pm's first run and ALA's caustic photons; 0: the scene's render.photons
  std::vector<std::int64_t> curve;  // further agent counts: (seconds, relMSE) points of ALA alone
};

nlohmann::json pmSummary(const lighting::RenderResult& r, double seconds, const lighting::ImageError& e,
                         std::int64_t photons) {
  nlohmann::json maps = nlohmann::json::object();
  for (const auto& [name, map] : r.stats["photon_maps"].items()) maps[name + "_bytes"] = map["bytes"];
  maps["irradiance_cache_bytes"] = r.stats["memory"].value("irradiance_cache_bytes", 0);
  return {{"photons", photons},
          {"seconds", seconds},
          {"relmse", e.relmse},
          {"rmse", e.rmse},
          {"cast_s", r.stats["time"]["cast_s"]},
          {"memory", maps},
          {"memory_total_bytes", r.stats["memory"]["total_bytes"]},
          {"shadow_skipped_share", r.stats["shadow_rays"]["skipped_share"]}};
}
}  // namespace

// Paper Fig. 3: LUDD of the irradiance criterion, averaged over spheres of radius 0.05 scene
// radii centred on `centres`: on the photon mapper's radiance photons (their precomputed
// irradiance, luminance) and on the ALA irradiance sensors (their values). Spheres holding
// fewer than two samples are left out; `used` counts the others.
struct LuddFigure {
  double mean = 0;
  std::size_t used = 0;
  double meanSamples = 0;
};

LuddFigure meanLudd(const std::vector<framework::Vec3>& points, const std::vector<double>& values,
                    const std::vector<lighting::Vec3>& centres, float radius) {
  std::vector<framework::AgentId> ids;
  for (std::size_t i = 0; i < points.size(); ++i) ids.push_back(framework::AgentId(i));
  framework::SpatialIndex index;
  index.build(points, ids);
  LuddFigure f;
  double samples = 0;
  for (const lighting::Vec3& c : centres) {
    std::size_t n = 0;
    double d = lighting::luddInSphere(
        index, c, radius, 1, [&](std::uint32_t i, std::size_t) { return values[i]; }, &n);
    if (n < 2) continue;
    f.mean += d;
    samples += static_cast<double>(n);
    ++f.used;
  }
  if (f.used > 0) {
    f.mean /= static_cast<double>(f.used);
    f.meanSamples = samples / static_cast<double>(f.used);
  }
  return f;
}

nlohmann::json luddFigures(const lighting::Scene& scene, const lighting::AlaIntegrator& ala,
                           const lighting::PhotonMapper& pm) {
  const auto& agents = ala.swarm().agents();
  const auto& sensors = agents.sensors();
  const auto value = sensors.field<float>("irradiance", "value");
  std::vector<framework::Vec3> alaPoints;
  std::vector<double> alaValues;
  for (std::size_t s = 0; s < sensors.size(); ++s)
    if (sensors.kinds()[s] == value.kind) {
      alaPoints.push_back(sensors.positions()[s]);
      alaValues.push_back(sensors.get(value, static_cast<std::uint32_t>(s)));
    }
  std::vector<framework::Vec3> pmPoints;
  std::vector<double> pmValues;
  for (const lighting::RadiancePhoton& r : pm.maps().radiance().records()) {
    pmPoints.push_back(lighting::toFramework(r.position));
    pmValues.push_back(lighting::luminance(r.irradiance));
  }
  // Centres: every 50th agent (positions on the surfaces, the same for both sets).
  auto position = agents.column<framework::Vec3>("position");
  std::vector<lighting::Vec3> centres;
  for (std::size_t i = 0; i < agents.size(); i += 50) centres.push_back(lighting::fromFramework(position[i]));
  const float radius = 0.05f * scene.radius();
  LuddFigure a = meanLudd(alaPoints, alaValues, centres, radius),
             p = meanLudd(pmPoints, pmValues, centres, radius);
  return {{"criterion", "irradiance"},
          {"sphere_radius", radius},
          {"spheres", centres.size()},
          {"ala", {{"mean_ludd", a.mean}, {"spheres_used", a.used}, {"mean_samples", a.meanSamples}}},
          {"pm_radiance_photons",
           {{"mean_ludd", p.mean}, {"spheres_used", p.used}, {"mean_samples", p.meanSamples}}}};
}

void registerAla(CLI::App& app) {
  auto args = std::make_shared<AlaArgs>();
  CLI::App* cmd =
      app.add_subcommand("ala", "ALA against the photon mapper and the path tracer, all against a reference");
  cmd->add_option("scene", args->scene, "Scene file")->required();
  cmd->add_option("--threads", args->threads, "Threads for every render")->check(CLI::Range(1, 4096));
  cmd->add_option("--width", args->width, "Image width")->check(CLI::Range(1, 16384));
  cmd->add_option("--height", args->height, "Image height")->check(CLI::Range(1, 16384));
  cmd->add_option("--agents", args->agents, "Agents cast (rays from the lights)")
      ->check(CLI::Range(int64_t{1}, int64_t{100000000}));
  cmd->add_option("--photons", args->photons,
                  "Photons of pm's first run and of ALA's caustic map (default: the scene's)")
      ->check(CLI::Range(int64_t{1}, int64_t{2000000000}));
  cmd->add_option("--spp", args->spp, "Samples per pixel of ala and pm")->check(CLI::Range(1, 1 << 16));
  cmd->add_option("--curve", args->curve,
                  "Further agent counts, each rendered alone: a time-error curve for ALA")
      ->delimiter(',');
  cmd->add_option("--reference-spp", args->referenceSpp, "Samples per pixel of the cached reference")
      ->check(CLI::Range(1, 1 << 20));
  cmd->callback([args] {
    ReferenceInfo refInfo;
    lighting::Image reference =
        referenceImage(args->scene, args->width, args->height, args->referenceSpp, args->threads, &refInfo);
    auto scene = lighting::loadScene(args->scene);
    lighting::RenderOptions o =
        benchOptions(*scene, args->width, args->height, args->spp, args->threads);

    auto t0 = std::chrono::steady_clock::now();
    auto alaIntegrator =
        lighting::makeIntegrator("ala", *scene, countOverrides("ala", args->photons, args->agents));
    lighting::RenderResult ala = alaIntegrator->render(*scene, o);
    const double budget = secondsSince(t0);

    auto t1 = std::chrono::steady_clock::now();
    auto pmIntegrator = lighting::makeIntegrator("pm", *scene, countOverrides("pm", args->photons));
    lighting::RenderResult pm1 = pmIntegrator->render(*scene, o);
    const double pm1Seconds = secondsSince(t1);
    nlohmann::json ludd = luddFigures(*scene, dynamic_cast<const lighting::AlaIntegrator&>(*alaIntegrator),
                                      dynamic_cast<const lighting::PhotonMapper&>(*pmIntegrator));
    const std::int64_t pm1Photons = pm1.stats["settings"]["photons"];
    const std::int64_t pm2Photons = std::max<std::int64_t>(
        1000, static_cast<std::int64_t>(pm1Photons * std::clamp(budget / pm1Seconds, 0.05, 4.0)));
    auto t2 = std::chrono::steady_clock::now();
    lighting::RenderResult pm2 =
        lighting::makeIntegrator("pm", *scene, countOverrides("pm", pm2Photons))->render(*scene, o);
    const double pm2Seconds = secondsSince(t2);

    PathRun path = pathAtEqualTime(*scene, o, budget);

    nlohmann::json curve = nlohmann::json::array();
    for (std::int64_t agents : args->curve) {
      auto tc = std::chrono::steady_clock::now();
      lighting::RenderResult rc =
          lighting::makeIntegrator("ala", *scene, countOverrides("ala", args->photons, agents))->render(*scene, o);
      double seconds = secondsSince(tc);
      curve.push_back({{"agents", agents},
                       {"seconds", seconds},
                       {"relmse", lighting::compareImages(rc.image, reference).relmse},
                       {"memory_total_bytes", rc.stats["memory"]["total_bytes"]}});
    }

    lighting::ImageError alaError = lighting::compareImages(ala.image, reference);
    lighting::ImageError pm1Error = lighting::compareImages(pm1.image, reference);
    lighting::ImageError pm2Error = lighting::compareImages(pm2.image, reference);
    lighting::ImageError pathError = lighting::compareImages(path.image, reference);
    const auto& m = ala.stats["memory"];
    nlohmann::json out = {
        {"scene", args->scene},
        {"width", args->width},
        {"height", args->height},
        {"threads", args->threads},
        {"spp", args->spp},
        {"agents", args->agents},
        {"seconds", budget},
        {"ala_relmse", alaError.relmse},
        {"pm_relmse", pm2Error.relmse},
        {"path_relmse", pathError.relmse},
        {"cast_s", ala.stats["time"]["cast_s"]},
        {"ala",
         {{"seconds", budget},
          {"rmse", alaError.rmse},
          {"nonfinite_pixels", alaError.nonfinitePixels},
          {"time", ala.stats["time"]},
          {"memory",
           {{"ala_agents_bytes", m["ala_agents_bytes"]},
            {"ala_sensors_bytes", m["ala_sensors_bytes"]},
            {"ala_network_bytes", m["ala_network_bytes"]},
            {"caustic_map_bytes", m.value("caustic_map_bytes", 0)}}},
          {"memory_total_bytes", m["total_bytes"]},
          {"structures", ala.stats["ala"]},
          {"oracle", ala.stats["oracle"]},
          {"skipped", ala.stats["skipped"]}}},
        {"pm_at_given_photons", pmSummary(pm1, pm1Seconds, pm1Error, pm1Photons)},
        {"pm_near_equal_time", pmSummary(pm2, pm2Seconds, pm2Error, pm2Photons)},
        {"ludd", ludd},
        {"ala_curve", curve},
        {"path",
         {{"seconds", path.seconds}, {"spp", path.spp}, {"passes", path.passes}, {"rmse", pathError.rmse}}},
        {"reference", {{"path", refInfo.path}, {"spp", args->referenceSpp}, {"cached", refInfo.cached}}}};
    std::cout << out.dump(2) << "\n";
  });
}

}  // namespace bench
