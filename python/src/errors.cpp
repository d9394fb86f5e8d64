// The module's exceptions. A bad scene, model or checkpoint file reaches Python as the program
// reports it: ala.InputError (a ValueError) carrying the file, the JSON path and the message of
// framework::json::InputError; ala.SceneError, its subclass, for a scene (Scene.load,
// Scene.from_dict). A bad model declaration (framework::ModelError) is a ValueError; the other
// errors of the program (std::runtime_error: a file that cannot be written, a crop off the film)
// are RuntimeError, as pybind11 translates them.
#include "python/src/errors.h"

#include "framework/model/model_error.h"
#include "python/src/bindings.h"

namespace ala_python {

namespace {

py::object& inputErrorType() {
  static py::object type;
  return type;
}
py::object& sceneErrorType() {
  static py::object type;
  return type;
}

void raiseInputError(const py::object& type, const framework::json::InputError& e) {
  py::object error = type(e.what());
  error.attr("file") = e.file();
  error.attr("path") = e.path();
  error.attr("message") = e.message();
  PyErr_SetObject(type.ptr(), error.ptr());
}

}  // namespace

void defineErrors(py::module_& m) {
  inputErrorType() = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      "ala.InputError",
      "A bad input file (a scene, a model, a checkpoint): its attributes file, path (the "
      "JSON path, e.g. 'materials[2].ior') and message.",
      PyExc_ValueError, nullptr));
  sceneErrorType() = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      "ala.SceneError",
      "A bad scene (Scene.load, Scene.from_dict): an InputError naming the file and JSON path.",
      inputErrorType().ptr(), nullptr));
  m.attr("InputError") = inputErrorType();
  m.attr("SceneError") = sceneErrorType();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SceneInputError& e) {
      raiseInputError(sceneErrorType(), e);
    } catch (const framework::json::InputError& e) {
      raiseInputError(inputErrorType(), e);
    } catch (const framework::ModelError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

}  // namespace ala_python
