#pragma once
// sw.oracle: the ALA shadow and irradiance oracles of a deployed swarm, asked over arrays.

#include <pybind11/pybind11.h>

namespace ala_python {

namespace py = pybind11;

void defineOracles(py::module_& m);
// The oracles of the swarm `swarm` (an ala.Swarm), which the returned object keeps alive.
py::object oracleOf(py::object swarm);

}  // namespace ala_python
