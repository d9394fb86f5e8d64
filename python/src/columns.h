#pragma once
// NumPy views of a population's columns (framework/storage/agent_population.h) and of its
// sensors' fields (sensor_store.h): the simulation's own memory, kept alive by `owner`.

#include <pybind11/numpy.h>

#include <string>
#include <vector>

#include "framework/storage/agent_population.h"

namespace ala_python {

namespace py = pybind11;

// The agents of one type of a simulation (ala.framework.Agents), by variable:
// sim.agents["Person"]["state"], swarm.agents["position"].
struct AgentsView {
  py::object owner;  // the Simulation or Swarm, kept alive by the views
  framework::AgentPopulation* population;
};
void defineAgentsView(py::module_& m);

// A variable's column: n values of its type (bool as numpy bool, vec3 as n x 3 float32).
py::array columnView(framework::AgentPopulation& population, const std::string& variable, py::handle owner);
std::vector<std::string> variableNames(const framework::AgentPopulation& population);
// The agents' ids as uint64, read-only.
py::array idsView(const framework::AgentPopulation& population, py::handle owner);
// The sensors of one kind, as a dict: "owner" (the agents' indices, uint32) and "position"
// (n x 3), copies gathered in the kind's record order, then every declared field of the kind as a
// strided view of its record table (writable: writing it writes the sensors).
py::dict sensorColumns(framework::SensorStore& sensors, const std::string& kind, py::handle owner);

}  // namespace ala_python
