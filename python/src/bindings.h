#pragma once
// The parts of the module `_ala` (python/src/module.cpp assembles them), one file each.

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <functional>

namespace ala_python {

namespace py = pybind11;

void defineErrors(py::module_& m);  // errors.cpp: ala.InputError, ala.SceneError
void defineScene(py::module_& m);   // scene.cpp: ala.Scene
void defineRender(py::module_& m);  // render.cpp: ala.render, ala.RenderResult
void defineImages(py::module_& m);  // images.cpp: ala.compare, ala.write_exr, ala.write_png, ala.read_image
void defineSwarm(py::module_& m);   // swarm.cpp: ala.Swarm and its oracles
void defineFramework(py::module_& m);  // framework.cpp: ala.framework (Model, Simulation)

// A JSON value as the Python object json.loads makes of it (dicts, lists, numbers, strings).
py::object toPython(const nlohmann::json& value);
// A Python object as JSON, as json.dumps writes it (a NaN or an infinity is refused by the
// strict readers, which name it).
std::string toJsonText(const py::handle& object);
// A path given as a str or an os.PathLike (pathlib.Path), as os.fspath reads it.
std::string toPath(const py::handle& object);

// Runs `work` on a thread of its own, the GIL released, while this thread checks for signals
// every few milliseconds: a Ctrl-C (KeyboardInterrupt from Python's handler) sets `stop`, and
// `work` is waited for. Returns true when a signal's handler raised (its exception is then set
// again by the caller with restoreInterrupt()); rethrows what `work` threw.
class Interruptible {
 public:
  bool run(const std::function<void()>& work, std::atomic<bool>& stop);
  // Raises the exception the signal's handler raised (KeyboardInterrupt), with `result` as its
  // attribute `result` when given.
  [[noreturn]] void raise(py::object result = py::none());

 private:
  py::object type_, value_, trace_;
};

}  // namespace ala_python
