#pragma once
// The `ala` program over the ranks of an mpirun (docs/distributed.md): which commands split
// their work, and how an error ends every rank.

#include <exception>
#include <string>

#include "framework/distributed/comm.h"

namespace lighting {

// Throws std::runtime_error when the program runs as several ranks and `command` does not
// split its work (only render and sweep do), or when a launcher started several ranks of a
// build without MPI (each would do the whole work and write the same files).
void checkRanks(const framework::Comm& world, const std::string& command);

// Prints `e` ("ala: error: ...", "ala: rank N: error: ..." on the other ranks) and returns
// the exit status 1; over several ranks it ends them all (MPI_Abort), since the others may be
// waiting for this one in a collective.
int reportError(const framework::Comm& world, const std::exception& e);

}  // namespace lighting
