// The compiled part of the Python package `ala` (python/ala/__init__.py re-exports it):
// scenes, renders and images, the ALA swarm and its oracles, and the framework's simulations
// (ala.framework), over the program's own code (docs/python.md).
#include <pybind11/pybind11.h>

#include "python/src/bindings.h"

namespace ala_python {

py::object toPython(const nlohmann::json& value) {
  return py::module_::import("json").attr("loads")(value.dump());
}

std::string toJsonText(const py::handle& object) {
  return py::module_::import("json").attr("dumps")(object).cast<std::string>();
}

std::string toPath(const py::handle& object) {
  return py::module_::import("os").attr("fspath")(object).cast<std::string>();
}

}  // namespace ala_python

PYBIND11_MODULE(_ala, m) {
  m.doc() =
      "Autonomous Lighting Agents: scenes, renders, the ALA swarm and agent simulations (docs/python.md)";
  ala_python::defineErrors(m);
  ala_python::defineScene(m);
  ala_python::defineImages(m);
  ala_python::defineSwarm(m);
  ala_python::defineRender(m);
  pybind11::module_ framework =
      m.def_submodule("framework", "The agent runtime: models and their simulations.");
  ala_python::defineFramework(framework);
}
