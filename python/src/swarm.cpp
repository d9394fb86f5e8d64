// ala.Swarm: the ALA swarm of a scene (lighting/ala/swarm.h), cast, networked and deployed phase
// by phase as `ala simulate` steps it, with the options `ala render --integrator ala` casts it
// with (AlaIntegrator::swarmOptions), so that ala.render(scene, swarm=sw) renders the image of
// `--integrator ala`. Its agents and sensors are NumPy views of the swarm's simulation, its
// networks edge arrays, and its oracles answer arrays of points (python/src/oracles.cpp).
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>

#include "lighting/ala/ala_integrator.h"
#include "lighting/app/registry.h"
#include "lighting/app/render_setup.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"
#include "python/src/columns.h"
#include "python/src/handles.h"
#include "python/src/oracles.h"

namespace ala_python {

namespace {

lighting::AlaSwarm& swarmOf(SwarmHandle& h) { return h.live(); }

std::unique_ptr<SwarmHandle> makeSwarm(const SceneHandle& scene, std::optional<std::int64_t> agents,
                                       std::optional<std::int64_t> seed, int threads,
                                       const std::string& deploy) {
  if (deploy != "all" && deploy != "read")
    throw std::invalid_argument("deploy: expected \"all\" or \"read\", got \"" + deploy + "\"");
  if (seed && *seed < 0) throw std::invalid_argument("seed: expected an integer in [0, 2^63 - 1]");
  auto h = std::make_unique<SwarmHandle>();
  h->scene = scene.scene;
  const nlohmann::json overrides = lighting::countOverrides("ala", std::nullopt, agents);
  h->integrator.reset(
      static_cast<lighting::AlaIntegrator*>(lighting::makeIntegrator("ala", *h->scene, overrides).release()));
  lighting::RenderOverrides ro;
  if (seed) ro.seed = static_cast<std::uint64_t>(*seed);
  ro.threads = threads;
  h->options = h->integrator->swarmOptions(lighting::renderOptions(*h->scene, ro));
  // Every kind deployed: the kinds the oracles read come first in the model and get the same
  // sensors either way (lighting/ala/swarm.h: trimUnreadKinds), so the image is the same.
  if (deploy == "all") h->options.deployOnly.clear();
  h->options.stop = &h->stop;
  h->swarm = std::make_unique<lighting::AlaSwarm>();
  py::gil_scoped_release released;
  h->swarm->begin(*h->scene, h->options);
  return h;
}

// Runs the next phase on a thread of its own (Ctrl-C: KeyboardInterrupt, the swarm unusable).
py::object stepPhase(SwarmHandle& h) {
  lighting::AlaSwarm& swarm = swarmOf(h);
  if (swarm.phases().done()) return py::none();
  const std::string name = swarm.phases().name(swarm.phases().completed());
  Interruptible work;
  h.stop.store(false);
  if (work.run([&] { swarm.stepPhase(); }, h.stop)) {
    h.takeAway("this swarm's " + name + " phase was interrupted: make a new swarm");
    work.raise();
  }
  return py::str(name);
}

py::dict network(SwarmHandle& h, const std::string& name) {
  lighting::AlaSwarm& swarm = swarmOf(h);
  const framework::MessageGraph& graph = swarm.simulation().graph(name);
  const framework::AgentPopulation& agents = swarm.agents();
  const std::vector<framework::GraphEdge>& edges = graph.edges();
  std::vector<std::int64_t> from(edges.size()), to(edges.size());
  std::vector<float> weight(edges.size());
  for (std::size_t e = 0; e < edges.size(); ++e) {
    from[e] = static_cast<std::int64_t>(agents.indexOf(edges[e].from).value_or(-1));
    to[e] = static_cast<std::int64_t>(agents.indexOf(edges[e].to).value_or(-1));
    weight[e] = edges[e].weight;
  }
  const auto n = static_cast<py::ssize_t>(edges.size());
  py::dict out;
  out["source"] = ownedArray<std::int64_t>(std::move(from), {n});
  out["target"] = ownedArray<std::int64_t>(std::move(to), {n});
  out["weight"] = ownedArray<float>(std::move(weight), {n});
  out["directed"] = graph.directed();
  return out;
}

// sw.sensors[kind]: the sensors of a kind, as columns (columns.h: sensorColumns).
struct SensorsView {
  py::object owner;
};

void defineSensorsView(py::module_& m) {
  py::class_<SensorsView>(m, "Sensors", "The swarm's sensors by kind: sw.sensors[\"irradiance\"][\"value\"].")
      .def("__getitem__",
           [](SensorsView& v, const std::string& kind) {
             SwarmHandle& h = v.owner.cast<SwarmHandle&>();
             framework::AgentPopulation& agents = swarmOf(h).simulation().population("Agent");
             return sensorColumns(agents.sensors(), kind, v.owner);
           })
      .def("keys", [](SensorsView& v) {
        std::vector<std::string> kinds;
        for (const auto& k : swarmOf(v.owner.cast<SwarmHandle&>()).agents().description().sensorKinds())
          kinds.push_back(k.name);
        return kinds;
      });
}

}  // namespace

void defineSwarm(py::module_& m) {
  defineSensorsView(m);
  defineOracles(m);
  py::class_<SwarmHandle>(m, "Swarm",
                          "The ALA swarm of a scene, stepped phase by phase: cast, network, deploy.")
      .def(py::init(&makeSwarm), py::arg("scene"), py::arg("agents") = py::none(),
           py::arg("seed") = py::none(), py::arg("threads") = 0, py::arg("deploy") = "all",
           "The swarm `ala render --integrator ala` casts for `scene` (agents: the scene's render.agents or "
           "the "
           "default; seed: the scene's render.seed), no phase run yet. deploy \"all\": every sensor kind of "
           "the "
           "model; \"read\": only those the oracles read, as the render deploys them (the same sensors of "
           "those).")
      .def("step", &stepPhase, "Runs the next phase; returns its name, or None once every phase has run.")
      .def(
          "run",
          [](SwarmHandle& h, std::optional<std::string> until) {
            const std::vector<std::string> names = swarmOf(h).phases().names();
            const auto last = until ? std::find(names.begin(), names.end(), *until) : names.end() - 1;
            if (last == names.end())
              throw std::invalid_argument("until: expected one of cast, network, deploy, got \"" + *until +
                                          "\"");
            const auto count = static_cast<std::size_t>(last - names.begin()) + 1;
            while (swarmOf(h).phases().completed() < count) stepPhase(h);
          },
          py::arg("until") = py::none(),
          "Runs the phases up to and including `until` (None: all); none when that phase has run.")
      .def_property_readonly("phases", [](SwarmHandle& h) { return swarmOf(h).phases().names(); })
      .def_property_readonly(
          "completed", [](SwarmHandle& h) { return swarmOf(h).phases().completed(); },
          "The number of phases run.")
      .def_property_readonly(
          "agents",
          [](py::object self) {
            SwarmHandle& h = self.cast<SwarmHandle&>();
            return AgentsView{self, &swarmOf(h).simulation().population("Agent")};
          },
          "The agents' variables as views (sw.agents[\"position\"]: n x 3 float32), after the cast.")
      .def_property_readonly("sensors", [](py::object self) { return SensorsView{self}; })
      .def("network", &network, py::arg("name"),
           "A network's edges (\"proximity\", \"light_path\"): source and target agent indices, weight (the "
           "distance of a kNN edge), directed.")
      .def_property_readonly(
          "oracle", [](py::object self) { return oracleOf(self); },
          "The shadow and irradiance oracles over the deployed swarm (built on first use).");
}

}  // namespace ala_python
