#pragma once
// Checkpoint files: Simulation::saveState's bytes in a file, and back. A run resumed from a
// checkpoint continues to the same bytes as the uninterrupted run (docs/framework.md, Resume).

#include <string>

#include "framework/sim/simulation.h"

namespace framework {

// Writes the state after the last step (initialising first if needed); throws
// std::runtime_error naming the path on failure.
void writeCheckpoint(Simulation& sim, const std::string& path);  // atomically (temporary, then rename)
// Loads a checkpoint into a simulation made from the same model; throws std::runtime_error
// naming the path (unreadable, truncated, of another model). After an error the simulation's
// state is unspecified: make a new one.
void readCheckpoint(Simulation& sim, const std::string& path);

}  // namespace framework
