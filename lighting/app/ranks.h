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
// the exit status 1. Over several ranks, once a collective has run, it ends them all
// (MPI_Abort), since the others may be waiting for this one inside a collective; before the
// first one (input checks, which every rank makes alike) each rank ends normally. A rank that
// alone fails before the first collective (a memory guard on a smaller node) leaves the
// others waiting: docs/distributed.md.
int reportError(const framework::Comm& world, const std::exception& e);

}  // namespace lighting
