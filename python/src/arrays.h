#pragma once
// NumPy arrays over the program's buffers: arrays that own a moved-in std::vector (no copy of
// the pixels or values) and views into memory another Python object keeps alive (an agent
// column of a simulation: writing the view writes the simulation).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "lighting/film/image.h"

namespace ala_python {

namespace py = pybind11;

// An array of `shape` over the elements of `values`, which it takes over (freed with the array).
template <typename Element, typename T>
py::array_t<Element> ownedArray(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  static_assert(sizeof(T) % sizeof(Element) == 0, "T is a whole number of elements");
  auto* held = new std::vector<T>(std::move(values));
  py::capsule owner(held, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<Element>(shape, reinterpret_cast<const Element*>(held->data()), owner);
}

// A view of `data` (not a copy) with `shape` and byte `strides`, alive as long as `base` is;
// read-only when `writable` is false.
template <typename Element>
py::array viewArray(Element* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides,
                    py::handle base, bool writable = true) {
  py::array a(py::dtype::of<Element>(), std::move(shape), std::move(strides), data, base);
  if (!writable) py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// The image's pixels as a float32 array, height x width x 3 (the pixels are moved, not copied).
inline py::array_t<float> imageArray(lighting::Image&& image) {
  const py::ssize_t h = image.height, w = image.width;
  return ownedArray<float>(std::move(image.pixels), {h, w, 3});
}

// An image from an array of height x width x 3 numbers (converted to float32).
inline lighting::Image imageFromArray(const py::handle& object) {
  auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(object);
  if (!a || a.ndim() != 3 || a.shape(2) != 3)
    throw std::invalid_argument("expected an image array of height x width x 3 numbers");
  lighting::Image image(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)));
  std::memcpy(static_cast<void*>(image.pixels.data()), a.data(), image.bytes());
  return image;
}

}  // namespace ala_python
