// Images in and out of NumPy, through the program's own writers and metrics
// (lighting/film/image.h): the EXR and PNG `ala render` writes, the figures `ala compare` prints.
#include <pybind11/stl.h>

#include "lighting/film/image.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"

namespace ala_python {

namespace {

// An image given as an array, a RenderResult (its image) or a path (read as `ala compare` reads it).
lighting::Image imageOf(const py::handle& object) {
  if (py::isinstance<py::str>(object) || py::hasattr(object, "__fspath__")) {
    const std::string path = toPath(object);
    py::gil_scoped_release released;
    return lighting::readImage(path);
  }
  if (py::hasattr(object, "image") && py::hasattr(object, "stats"))
    return imageFromArray(object.attr("image"));
  return imageFromArray(object);
}

}  // namespace

void defineImages(py::module_& m) {
  m.def(
      "compare",
      [](const py::object& test, const py::object& reference) {
        const lighting::Image a = imageOf(test), b = imageOf(reference);
        const lighting::ImageError e = lighting::compareImages(a, b);
        py::dict out;
        out["rmse"] = e.rmse;
        out["relmse"] = e.relmse;
        out["nonfinite_pixels"] = e.nonfinitePixels;
        out["width"] = a.width;
        out["height"] = a.height;
        return out;
      },
      py::arg("test"), py::arg("reference"),
      "The figures `ala compare` prints (rmse, relmse, nonfinite_pixels, width, height) for two images: "
      "arrays "
      "(height x width x 3), RenderResults or image files. Raises ValueError if their sizes differ.");
  m.def(
      "write_exr",
      [](const py::object& path, const py::object& image) {
        const std::string p = toPath(path);
        const lighting::Image i = imageOf(image);
        py::gil_scoped_release released;
        lighting::writeImage(p, i);
      },
      py::arg("path"), py::arg("image"),
      "Writes a linear float EXR as `ala render` does (the same bytes for the same image), atomically.");
  m.def(
      "write_png",
      [](const py::object& path, const py::object& image) {
        const std::string p = toPath(path);
        const lighting::Image i = imageOf(image);
        py::gil_scoped_release released;
        lighting::writePngSrgb(p, i);
      },
      py::arg("path"), py::arg("image"),
      "Writes an 8-bit sRGB PNG as `ala render` does beside its EXR (linear values clamped to [0, 1]).");
  m.def(
      "read_image", [](const py::object& path) { return imageArray(imageOf(path)); }, py::arg("path"),
      "Reads an image file (EXR, PNG, ...) as linear float32 RGB, height x width x 3.");
}

}  // namespace ala_python
