// ala.Scene: scenes loaded by the program's own loader (lighting/app/registry.h: loadScene, the
// same strict checks and messages as `ala render`), from a file or from a Python dict.
#include <pybind11/stl.h>

#include "lighting/app/registry.h"
#include "lighting/app/scene_info.h"
#include "python/src/bindings.h"
#include "python/src/errors.h"
#include "python/src/handles.h"

namespace ala_python {

void defineScene(py::module_& m) {
  py::class_<SceneHandle>(m, "Scene",
                          "A scene (docs/scene-format.md), loaded and checked as `ala render` loads it.")
      .def_static(
          "load",
          [](const py::object& file) {
            const std::string path = toPath(file);
            py::gil_scoped_release released;  // the BVH build
            return SceneHandle{asSceneError([&] { return std::shared_ptr(lighting::loadScene(path)); }),
                               path};
          },
          py::arg("path"),
          "Loads a JSON scene file. Raises ala.SceneError naming the file and JSON path of any problem.")
      .def_static(
          "from_dict",
          [](const py::dict& d, const std::string& name, const std::string& baseDir) {
            const std::string text = toJsonText(d);
            py::gil_scoped_release released;
            return SceneHandle{asSceneError([&] {
                                 return std::shared_ptr(lighting::loadSceneFromText(text, name, baseDir));
                               }),
                               ""};
          },
          py::arg("d"), py::arg("name") = "<dict>", py::arg("base_dir") = ".",
          "A scene from a dict of the scene file's format, checked as strictly as a file; errors "
          "(ala.SceneError) "
          "name `name` as the file. Mesh files are found relative to `base_dir`.")
      .def(
          "info", [](const SceneHandle& s) { return toPython(lighting::sceneInfo(*s.scene, s.path)); },
          "The summary `ala info` prints: film size, counts, lights, bounds, BVH bytes and, for a file, its "
          "content fingerprint.")
      .def_property_readonly("width", [](const SceneHandle& s) { return s.scene->width; })
      .def_property_readonly("height", [](const SceneHandle& s) { return s.scene->height; })
      .def_property_readonly(
          "path",
          [](const SceneHandle& s) { return s.path.empty() ? py::object(py::none()) : py::str(s.path); })
      .def("__repr__", [](const SceneHandle& s) {
        return "<ala.Scene " + (s.path.empty() ? s.scene->sourceFile : s.path) + " " +
               std::to_string(s.scene->width) + "x" + std::to_string(s.scene->height) + ">";
      });
}

}  // namespace ala_python
