#pragma once
// `ala sweep FILE --param PATH=v1,v2,... --runs K`: a parameter study (an ensemble, as FLAME
// GPU 2's) whose members are spread over the ranks of an mpirun, round robin by member index
// (docs/distributed.md). The members are the cartesian product of the --param lists (the last
// list varying fastest), each run K times with seeds base + 0, ..., base + K - 1 (the same seeds
// for every combination: common random numbers). FILE is a scene (a member is a whole render)
// or a framework model file (a member is a whole simulation of `steps` steps). PATH is a JSON
// path into FILE: keys and array indices separated by dots (`render.agents`,
// `shapes.3.material`), an array of named objects also by name (`behaviours.steer.parameters.
// cohesion`); it must exist, and each value must have its JSON type (an array value is written
// as JSON: `materials.red.albedo=[0.5,0.1,0.1],[0.6,0.1,0.1]`). Every member is checked
// (its file loaded) before any runs. Rank 0 writes one CSV row per member, in member order.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "framework/distributed/comm.h"

namespace lighting {

struct SweepOptions {
  std::string file;
  std::vector<std::string> params;  // "PATH=v1,v2,..."
  int runs = 1;
  std::optional<std::uint64_t> seed;  // base seed (default: the scene's render.seed, models 0)
  std::string reference;              // EXR: relMSE of each render against it (scenes only)
  std::string output;                 // CSV (default: standard output)
  int threads = 0;                    // per rank
  int steps = 10;                     // simulation steps of a model member
};

// Runs the study; every rank calls it. Returns the CSV (on rank 0; empty on the others).
// Throws std::runtime_error naming the flag, the file and the JSON path for bad input.
std::string sweep(const SweepOptions& options, const framework::Comm& comm);
// `ala sweep`: sweep(), then rank 0 writes the CSV to options.output (or standard output).
int runSweep(const SweepOptions& options, const framework::Comm& comm);

}  // namespace lighting
