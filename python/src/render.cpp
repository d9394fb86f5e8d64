// ala.render: the render `ala render` does (lighting/app: renderOptions, countOverrides,
// makeIntegrator, the integrator's preflight and render), into NumPy arrays instead of files.
// The GIL is released while it runs; a Ctrl-C stops it at a tile boundary as on the command
// line, and the KeyboardInterrupt carries what was rendered (its `result`, stats "partial").
#include <pybind11/stl.h>

#include <atomic>
#include <optional>

#include "lighting/ala/ala_integrator.h"
#include "lighting/app/registry.h"
#include "lighting/app/render_setup.h"
#include "lighting/core/interrupt.h"
#include "lighting/render/aov.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"
#include "python/src/handles.h"

namespace ala_python {

namespace {

// ala.RenderResult: the image, the AOV layers by name and the statistics of `--stats`.
struct RenderOutput {
  py::array_t<float> image;
  py::dict aov;
  py::dict aovChannels;
  py::object stats;
  bool partial = false;
};

struct RenderRequest {
  std::optional<std::string> integrator;
  std::optional<int> spp, width, height, maxDepth;
  int threads = 0;
  std::optional<std::int64_t> seed, agents, photons;
  std::optional<std::vector<std::string>> aov;
  std::optional<std::array<int, 4>> crop;
  bool progress = false;
};

lighting::RenderOptions optionsOf(const lighting::Scene& scene, const RenderRequest& q) {
  if (q.seed && *q.seed < 0) throw std::invalid_argument("seed: expected an integer in [0, 2^63 - 1]");
  std::optional<lighting::PixelRect> crop;
  if (q.crop) crop = lighting::PixelRect{(*q.crop)[0], (*q.crop)[1], (*q.crop)[2], (*q.crop)[3]};
  lighting::RenderOptions o = lighting::renderOptions(
      scene,
      {.width = q.width,
       .height = q.height,
       .spp = q.spp,
       .maxDepth = q.maxDepth,
       .seed = q.seed ? std::optional<std::uint64_t>(static_cast<std::uint64_t>(*q.seed)) : std::nullopt,
       .threads = q.threads,
       .progress = q.progress,
       .crop = crop});
  if (q.aov && !q.aov->empty()) {
    std::string list;
    for (const std::string& a : *q.aov) list += (list.empty() ? "" : ",") + a;
    o.aovs = lighting::AovSelection::parse(list);
  }
  return o;
}

RenderOutput outputOf(lighting::RenderResult&& r, const SceneHandle& scene) {
  r.stats["scene"] = scene.path.empty() ? scene.scene->sourceFile : scene.path;
  RenderOutput out;
  const py::ssize_t h = r.image.height, w = r.image.width;
  nlohmann::json layers = nlohmann::json::array();
  for (lighting::AovLayer& l : r.aovs) {
    layers.push_back(l.name);
    const auto c = static_cast<py::ssize_t>(l.channels.size());
    out.aovChannels[py::str(l.name)] = py::cast(l.channels);
    out.aov[py::str(l.name)] = ownedArray<float>(std::move(l.values), {h, w, c});
  }
  if (!r.aovs.empty()) r.stats["aovs"] = {{"layers", layers}};
  out.partial = r.partial;
  out.stats = toPython(r.stats);
  out.image = imageArray(std::move(r.image));
  return out;
}

RenderOutput render(const SceneHandle& scene, const RenderRequest& q, py::object swarmObject) {
  const lighting::Scene& s = *scene.scene;
  lighting::RenderOptions o = optionsOf(s, q);
  SwarmHandle* swarm = swarmObject.is_none() ? nullptr : swarmObject.cast<SwarmHandle*>();
  const std::string name = q.integrator.value_or(swarm ? "ala" : s.defaults.integrator);
  if (swarm && name != "ala")
    throw std::invalid_argument("swarm: only the ala integrator renders with a swarm");
  std::optional<std::int64_t> agents = q.agents;
  if (swarm) {
    swarm->live();  // throws, saying why, when it is gone
    if (swarm->scene != scene.scene) throw std::invalid_argument("swarm: a swarm of another scene");
    if (agents && *agents != swarm->options.agents)
      throw std::invalid_argument("agents: the swarm cast " + std::to_string(swarm->options.agents));
    agents = swarm->options.agents;
  }
  const nlohmann::json overrides = lighting::countOverrides(name, q.photons, agents);
  std::unique_ptr<lighting::Integrator> integrator = lighting::makeIntegrator(name, s, overrides);
  integrator->preflight(s, o, lighting::settingOrigins(*integrator, s, overrides));
  if (swarm)  // the oracles built over it (sw.oracle) go with it
    static_cast<lighting::AlaIntegrator&>(*integrator)
        .useSwarm(swarm->takeAway("this swarm was rendered (ala.render uses a swarm up)"));

  std::atomic<bool> stop{false};
  o.stop = &stop;
  lighting::RenderResult r;
  bool stoppedEarly = false;  // before any pixel (lighting::Interrupted)
  Interruptible run;
  const bool interrupted = run.run(
      [&] {
        try {
          r = integrator->render(s, o);
        } catch (const lighting::Interrupted&) {
          if (!stop.load()) throw;
          stoppedEarly = true;
        }
      },
      stop);
  if (interrupted) run.raise(stoppedEarly ? py::none() : py::cast(outputOf(std::move(r), scene)));
  return outputOf(std::move(r), scene);
}

}  // namespace

void defineRender(py::module_& m) {
  py::class_<RenderOutput>(m, "RenderResult",
                           "What ala.render made: the image, its AOV layers and its statistics.")
      .def_readonly("image", &RenderOutput::image, "The linear RGB image, float32, height x width x 3.")
      .def_readonly("aov", &RenderOutput::aov,
                    "The AOV layers asked for, by name: float32, height x width x channels.")
      .def_readonly("aov_channels", &RenderOutput::aovChannels, "Each AOV layer's channel names.")
      .def_readonly("stats", &RenderOutput::stats, "The statistics `ala render --stats` writes, as a dict.")
      .def_readonly("partial", &RenderOutput::partial,
                    "True when a Ctrl-C stopped the render before every tile.");
  m.def(
      "render",
      [](const SceneHandle& scene, std::optional<std::string> integrator, std::optional<int> spp,
         std::optional<int> width, std::optional<int> height, int threads, std::optional<std::int64_t> seed,
         std::optional<std::int64_t> agents, std::optional<std::int64_t> photons,
         std::optional<std::vector<std::string>> aov, std::optional<int> maxDepth,
         std::optional<std::array<int, 4>> crop, py::object swarm, bool progress) {
        RenderRequest q{integrator, spp,    width,   height, maxDepth, threads,
                        seed,       agents, photons, aov,    crop,     progress};
        return render(scene, q, std::move(swarm));
      },
      py::arg("scene"), py::arg("integrator") = py::none(), py::kw_only(), py::arg("spp") = py::none(),
      py::arg("width") = py::none(), py::arg("height") = py::none(), py::arg("threads") = 0,
      py::arg("seed") = py::none(), py::arg("agents") = py::none(), py::arg("photons") = py::none(),
      py::arg("aov") = py::none(), py::arg("max_depth") = py::none(), py::arg("crop") = py::none(),
      py::arg("swarm") = py::none(), py::arg("progress") = false,
      "Renders `scene` as `ala render` does with the same settings (the same bytes as its EXR). Every "
      "setting not "
      "given is the scene's (integrator: its render.integrator, \"ala\" in the shipped scenes); threads 0: "
      "all "
      "cores. aov: a list of albedo, normal, depth, oracle (or [\"all\"]). crop: (x0, y0, x1, y1). swarm: an "
      "ala.Swarm of this scene to render with (its remaining phases are run; the render uses it up). A "
      "Ctrl-C "
      "stops at a tile boundary and raises KeyboardInterrupt whose `result` holds what was rendered (None "
      "when "
      "stopped before the pixels).");
}

}  // namespace ala_python
