#pragma once
// Exports of a simulation's state after any step: every agent (id, variables, sensors) and
// every message graph as JSON; agents (and optionally one graph's edges) or sensors as ASCII
// PLY point clouds, which any mesh viewer opens. Output is a pure function of the state, so
// equal states give equal bytes (the thread-count determinism tests compare these).

#include <nlohmann/json.hpp>
#include <string>

#include "framework/sim/simulation.h"

namespace framework {

nlohmann::json snapshotJson(const Simulation& sim);
std::string snapshotText(const Simulation& sim);  // snapshotJson, dumped with indent 1
void writeSnapshotJson(const Simulation& sim, const std::string& path);

// Vertices are the agents of `agentType` at their position variable, with the id and every
// other variable as properties; with `graph`, its edges become PLY edge elements; with
// `colorBy` (a scalar variable), red, green, blue properties from a blue-to-red ramp over that
// variable's range (stated in a header comment), which viewers show as the points' colour.
// An unknown or vec3 `colorBy` throws std::invalid_argument naming the scalar variables.
std::string agentsPly(const Simulation& sim, const std::string& agentType, const std::string& graph = "",
                      const std::string& colorBy = "");
void writeAgentsPly(const Simulation& sim, const std::string& agentType, const std::string& path,
                    const std::string& graph = "", const std::string& colorBy = "");
// Vertices are the sensors of `agentType`, with kind, owner id and every field of every kind
// (property <kind>_<field>, 0 for sensors of other kinds) as properties.
std::string sensorsPly(const Simulation& sim, const std::string& agentType);
void writeSensorsPly(const Simulation& sim, const std::string& agentType, const std::string& path);

// Writes `text` to `path`, throwing std::runtime_error naming the path on failure.
void writeTextFile(const std::string& path, const std::string& text);

}  // namespace framework
