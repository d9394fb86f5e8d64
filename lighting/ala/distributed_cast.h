#pragma once
// The ALA casting split over the ranks of a run (docs/distributed.md): each rank casts a
// contiguous range of the cast indices (in blocks of kCastShareBlock), and the ranks' agents are
// joined in rank order on every rank, so that every rank holds the agents one process casts,
// in the same (path, crossings) order. The deployment that follows is replicated (every rank
// deploys every agent's sensors), so the oracles are the same on every rank.

#include "framework/distributed/comm.h"
#include "lighting/ala/casting.h"

namespace lighting {

// Casts per share unit (a multiple of the casting's own parallel block).
inline constexpr std::int64_t kCastShareBlock = 1024;

// castAgents over `comm`: the same result on every rank, equal to castAgents(scene, options)
// in one process. Ignores options.first and options.end (the ranks choose their ranges).
CastResult castAgentsOver(const framework::Comm& comm, const Scene& scene, const CastOptions& options);

}  // namespace lighting
