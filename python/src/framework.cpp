// ala.framework: model files loaded with the behaviours `ala run` knows (lighting/app/run_model.h:
// runRegistry, with the shipped examples' C++ behaviours), their simulations stepped from Python
// (the GIL released), the agents' variables as NumPy views of the population's columns (no
// copy: writing a view writes the simulation), checkpoints in the format of `ala run`, and the
// per-step reductions of framework/io/reduction_log.h as arrays.
#include <pybind11/stl.h>

#include <atomic>
#include <memory>

#include "framework/examples/sir/sir_behaviours.h"
#include "framework/io/checkpoint.h"
#include "framework/io/model_json.h"
#include "framework/io/reduction_log.h"
#include "framework/sim/simulation.h"
#include "lighting/app/run_model.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"
#include "python/src/columns.h"

namespace ala_python {

namespace {

struct ModelHandle {
  std::shared_ptr<const framework::ModelDescription> model;
  std::string path;
};

struct SimulationHandle {
  std::unique_ptr<framework::Simulation> sim;
};

// The behaviours `ala run` knows, with the shipped examples' C++ ones.
framework::BehaviourRegistry registry() {
  return lighting::runRegistry(framework::examples::registerSirBehaviours);
}

ModelHandle loadModel(const py::object& file) {
  const std::string path = toPath(file);
  return {std::make_shared<const framework::ModelDescription>(framework::loadModelFile(path, registry())),
          path};
}

ModelHandle modelFromDict(const py::dict& d, const std::string& name) {
  const std::string text = toJsonText(d);
  return {
      std::make_shared<const framework::ModelDescription>(framework::loadModelString(text, name, registry())),
      ""};
}

py::dict reductions(const framework::Simulation& sim) {
  const std::vector<std::string> names = framework::ReductionLog::header(sim.model());
  const std::vector<double> row = framework::ReductionLog::row(sim);
  py::dict out;
  for (std::size_t i = 0; i < names.size(); ++i) out[py::str(names[i])] = row[i];
  return out;
}

// Steps `steps` times on a thread of its own, stopping after the step under way at a Ctrl-C
// (the simulation stays whole: a checkpoint of it resumes). With `record`, the reductions of
// the state before and after every step, as arrays (step first).
py::object run(framework::Simulation& sim, std::uint64_t steps, bool record) {
  std::vector<double> rows;
  const std::vector<std::string> names = framework::ReductionLog::header(sim.model());
  std::atomic<bool> stop{false};
  Interruptible work;
  const bool interrupted = work.run(
      [&] {
        sim.initialise();
        if (record) rows = framework::ReductionLog::row(sim);
        for (std::uint64_t i = 0; i < steps && !stop.load(); ++i) {
          sim.step();
          if (record) {
            const std::vector<double> row = framework::ReductionLog::row(sim);
            rows.insert(rows.end(), row.begin(), row.end());
          }
        }
      },
      stop);
  if (interrupted) work.raise();
  if (!record) return py::none();
  const auto n = static_cast<py::ssize_t>(rows.size() / names.size()),
             columns = static_cast<py::ssize_t>(names.size());
  py::dict out;
  for (py::ssize_t c = 0; c < columns; ++c) {
    std::vector<double> column(static_cast<std::size_t>(n));
    for (py::ssize_t r = 0; r < n; ++r) column[r] = rows[r * columns + c];
    out[py::str(names[c])] = ownedArray<double>(std::move(column), {n});
  }
  return out;
}

void defineSimulation(py::module_& m) {
  py::class_<SimulationHandle>(m, "Simulation", "A simulation of a model (framework/sim/simulation.h).")
      .def(py::init([](const ModelHandle& model, std::uint64_t seed, int threads) {
             return SimulationHandle{std::make_unique<framework::Simulation>(
                 *model.model, framework::SimulationConfig{seed, threads})};
           }),
           py::arg("model"), py::arg("seed") = 0, py::arg("threads") = 0,
           "A simulation of `model` (its initial agents created), as `ala run --seed --threads` makes; "
           "threads 0: "
           "all cores.")
      .def(
          "step",
          [](SimulationHandle& s) {
            py::gil_scoped_release released;
            s.sim->step();
          },
          "One step (the init behaviours and graphs first, on the first), the GIL released.")
      .def(
          "run", [](SimulationHandle& s, std::uint64_t n, bool record) { return run(*s.sim, n, record); },
          py::arg("n"), py::arg("reductions") = false,
          "Runs n steps; a Ctrl-C stops after the step under way (KeyboardInterrupt). reductions=True: "
          "returns "
          "the per-step reductions (the columns of a reduction log: step, <type>.count, <type>.<var>.mean, "
          "...) "
          "as a dict of arrays, n + 1 rows (the state before the first step, then after each).")
      .def(
          "initialise",
          [](SimulationHandle& s) {
            py::gil_scoped_release released;
            s.sim->initialise();
          },
          "Runs the init behaviours and builds the graphs (step() does it first if needed).")
      .def(
          "reductions", [](const SimulationHandle& s) { return reductions(*s.sim); },
          "The reductions of the current state (count and means per agent type), a dict of floats.")
      .def(
          "checkpoint",
          [](SimulationHandle& s, const py::object& file) {
            const std::string path = toPath(file);
            py::gil_scoped_release released;
            framework::writeCheckpoint(*s.sim, path);
          },
          py::arg("path"), "Writes a checkpoint, the bytes `ala run --checkpoint` writes for the same state.")
      .def(
          "resume",
          [](SimulationHandle& s, const py::object& file) {
            const std::string path = toPath(file);
            py::gil_scoped_release released;
            framework::readCheckpoint(*s.sim, path);
          },
          py::arg("path"), "Loads a checkpoint of the same model (its step count, seed and state).")
      .def_property_readonly(
          "agents",
          [](py::object self) {
            framework::Simulation& sim = *self.cast<SimulationHandle&>().sim;
            py::dict out;
            for (const auto& a : sim.model().agents())
              out[py::str(a.name())] = AgentsView{self, &sim.population(a.name())};
            return out;
          },
          "The agents by type: sim.agents[\"Person\"][\"state\"] is a view of that column.")
      .def(
          "add_agents",
          [](SimulationHandle& s, const std::string& type, std::size_t count) {
            return s.sim->addAgents(type, count).size();
          },
          py::arg("type"), py::arg("count"), "Adds agents with default values between steps.")
      .def_property_readonly("step_count", [](const SimulationHandle& s) { return s.sim->stepCount(); })
      .def_property_readonly("seed", [](const SimulationHandle& s) { return s.sim->seed(); })
      .def_property(
          "threads", [](const SimulationHandle& s) { return s.sim->threadCount(); },
          [](SimulationHandle& s, int t) { s.sim->setThreadCount(t); })
      .def_property_readonly("agent_count", [](const SimulationHandle& s) { return s.sim->agentCount(); });
}

}  // namespace

void defineFramework(py::module_& m) {
  py::class_<ModelHandle>(m, "Model", "A model file (docs/framework.md), loaded and checked.")
      .def_static(
          "load", &loadModel, py::arg("path"),
          "Loads a model file with the behaviours `ala run` knows (expressions, ALA, the shipped examples' "
          "C++ behaviours). Raises ala.InputError naming the file and JSON path of any problem.")
      .def_static("from_dict", &modelFromDict, py::arg("d"), py::arg("name") = "<dict>",
                  "A model from a dict of the model file's format, checked as strictly as a file; errors "
                  "(ala.InputError) name `name` as the file.")
      .def_property_readonly("name", [](const ModelHandle& h) { return h.model->name(); })
      .def_property_readonly("path", [](const ModelHandle& h) { return h.path; })
      .def_property_readonly("agent_types", [](const ModelHandle& h) {
        std::vector<std::string> names;
        for (const auto& a : h.model->agents()) names.push_back(a.name());
        return names;
      });
  defineAgentsView(m);  // columns.cpp
  defineSimulation(m);
}

}  // namespace ala_python
