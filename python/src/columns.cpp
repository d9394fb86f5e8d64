// NumPy views of the columns of a population and of the record tables of its sensors.
#include "python/src/columns.h"

#include <pybind11/stl.h>

#include "python/src/arrays.h"

namespace ala_python {

namespace {

// The dtype of a declared value type and its element count (vec3: 3 floats).
std::pair<py::dtype, py::ssize_t> dtypeOf(framework::ValueType type) {
  using framework::ValueType;
  switch (type) {
    case ValueType::Float:
      return {py::dtype::of<float>(), 1};
    case ValueType::Double:
      return {py::dtype::of<double>(), 1};
    case ValueType::Int32:
      return {py::dtype::of<std::int32_t>(), 1};
    case ValueType::Int64:
      return {py::dtype::of<std::int64_t>(), 1};
    case ValueType::UInt8:
      return {py::dtype::of<std::uint8_t>(), 1};
    case ValueType::Bool:
      return {py::dtype::of<bool>(), 1};
    case ValueType::Vec3:
      return {py::dtype::of<float>(), 3};
  }
  throw std::logic_error("a value type without a NumPy dtype");
}

py::array typedView(framework::ValueType type, void* data, py::ssize_t n, py::ssize_t stride,
                    py::handle owner, bool writable = true) {
  auto [dtype, components] = dtypeOf(type);
  std::vector<py::ssize_t> shape{n}, strides{stride};
  if (components > 1) {
    shape.push_back(components);
    strides.push_back(static_cast<py::ssize_t>(dtype.itemsize()));
  }
  py::array a(dtype, shape, strides, data, owner);
  if (!writable) py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

}  // namespace

py::array columnView(framework::AgentPopulation& population, const std::string& variable, py::handle owner) {
  const int v = population.requireVariable(variable);
  const framework::ValueType type = population.description().variables()[v].type;
  const auto n = static_cast<py::ssize_t>(population.size());
  return typedView(type, population.columnData(v), n, static_cast<py::ssize_t>(framework::storageSize(type)),
                   owner);
}

std::vector<std::string> variableNames(const framework::AgentPopulation& population) {
  std::vector<std::string> names;
  for (const auto& v : population.description().variables()) names.push_back(v.name);
  return names;
}

py::array idsView(const framework::AgentPopulation& population, py::handle owner) {
  static_assert(sizeof(framework::AgentId) == sizeof(std::uint64_t), "ids are viewed as uint64");
  auto* data = const_cast<framework::AgentId*>(population.ids().data());
  return viewArray(reinterpret_cast<std::uint64_t*>(data), {static_cast<py::ssize_t>(population.size())},
                   {sizeof(std::uint64_t)}, owner, false);
}

py::dict sensorColumns(framework::SensorStore& sensors, const std::string& kind, py::handle owner) {
  const std::uint16_t k = sensors.kindIndex(kind);
  const framework::RecordLayout& layout = sensors.layout(k);
  const std::size_t n = sensors.sizeOfKind(k);
  std::vector<std::uint32_t> owners(n);
  std::vector<framework::Vec3> positions(n);
  for (std::size_t s = 0; s < sensors.size(); ++s)
    if (sensors.kinds()[s] == k) {
      owners[sensors.slots()[s]] = sensors.owners()[s];
      positions[sensors.slots()[s]] = sensors.positions()[s];
    }
  py::dict out;
  out["owner"] = ownedArray<std::uint32_t>(std::move(owners), {static_cast<py::ssize_t>(n)});
  out["position"] = ownedArray<float>(std::move(positions), {static_cast<py::ssize_t>(n), 3});
  std::byte* table = sensors.records(k).data();
  const auto stride = static_cast<py::ssize_t>(layout.recordSize());
  for (std::size_t f = 0; f < layout.fields().size(); ++f)
    out[py::str(layout.fields()[f].name)] = typedView(layout.fields()[f].type, table + layout.offset(f),
                                                      static_cast<py::ssize_t>(n), stride, owner);
  return out;
}

void defineAgentsView(py::module_& m) {
  py::class_<AgentsView>(m, "Agents",
                         "The agents of one type: their variables as NumPy views of the columns.")
      .def("__len__", [](const AgentsView& v) { return v.population->size(); })
      .def(
          "__getitem__",
          [](const AgentsView& v, const std::string& variable) {
            return columnView(*v.population, variable, v.owner);
          },
          "A view of a variable's column (vec3: n x 3 float32): writing it writes the agents. Valid until "
          "the "
          "number of agents changes (births, deaths, add): read it again after such a step.")
      .def("keys", [](const AgentsView& v) { return variableNames(*v.population); })
      .def_property_readonly(
          "ids", [](const AgentsView& v) { return idsView(*v.population, v.owner); },
          "The agents' ids (uint64, read-only), in population order (increasing).");
}

}  // namespace ala_python
