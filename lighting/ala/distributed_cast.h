#pragma once
// The ALA swarm's per-agent phases split over the ranks of a run (docs/distributed.md).
//   casting     each rank casts a contiguous range of the cast indices (in blocks of
//               kCastShareBlock); the ranks' agents are joined in rank order on every rank, so
//               that every rank holds the agents one process casts, in the same (path,
//               crossings) order.
//   deployment  each rank runs the gold miner's step over a contiguous range of the agents (in
//               blocks of kDeployShareBlock; Simulation::stepSlice); the ranks' agents (their
//               variables and sensors) are joined in rank order on every rank, so that every
//               rank holds the sensors one process deploys, in the same order, and the oracles
//               built from them are the same on every rank.

#include <string>

#include "framework/distributed/comm.h"
#include "framework/sim/simulation.h"
#include "lighting/ala/casting.h"

namespace lighting {

// Casts per share unit (a multiple of the casting's own parallel block).
inline constexpr std::int64_t kCastShareBlock = 1024;
// Agents per deployment share unit (the scheduler's parallel block).
inline constexpr std::int64_t kDeployShareBlock = 256;

// castAgents over `comm`: the same result on every rank, equal to castAgents(scene, options)
// in one process. Ignores options.first and options.end (the ranks choose their ranges).
CastResult castAgentsOver(const framework::Comm& comm, const Scene& scene, const CastOptions& options);

// sim.step() over `comm`, for a step whose behaviours of `agentType` change only their own
// agent's variables and sensors (the gold miner): each rank steps its share of the agents, then
// every rank holds every agent's variables and sensors as one process's step() leaves them.
void stepAgentsOver(const framework::Comm& comm, framework::Simulation& sim, const std::string& agentType);

}  // namespace lighting
