#pragma once
// The stats' "ranks" list of a render over several ranks (docs/distributed.md), written once for
// every integrator that splits its work: each rank's threads and times, gathered on rank 0.

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

#include "framework/distributed/comm.h"

namespace lighting {

// Every rank's times, on rank 0 (the others get null): the stats' "ranks" list. comm_s is the
// time inside the collectives, waiting for the slowest rank included; `phases` are the
// integrator's own (TileIntegrator::rankPhaseTimes), the same names on every rank. A collective:
// every rank calls it.
nlohmann::json rankTimes(const framework::Comm& comm, int threads, double prepareSeconds,
                         double renderSeconds, double commSeconds,
                         const std::vector<std::pair<std::string, double>>& phases);

}  // namespace lighting
