#pragma once
// `ala run MODEL.json --steps N`: runs a framework model file (expression behaviours, or the
// ALA behaviours) for N steps in all, with the means of resuming and of collecting per agent:
//   --checkpoint FILE --every K   a checkpoint (framework/io/checkpoint.h) after every K-th step
//                                 and after the last, written atomically;
//   --resume FILE                 start from a checkpoint of the same model (its step count, seed
//                                 and state) and run on to step N;
//   --collect AGENT[:V1,V2,...]   per-agent CSV of the chosen variables (all when none) to -o,
//   --collect-every K, -o CSV     every K steps; the model's own "collect" files are written too;
//   --snapshot FILE               the final JSON snapshot (framework/io/snapshot.h), staged and
//                                 written at the end.
// No output may be the model, the checkpoint resumed from, or another output (checked before
// any work). The outputs are staged (lighting/film/staged_outputs.h): the CSV files are written
// into their temporaries as the run goes (a resumed run continues a copy of the file it resumes)
// and committed at the end with the snapshot; the checkpoint is replaced atomically each time.
// The first SIGINT or SIGTERM stops the run after the step under way: the CSV files are
// committed with the rows up to that step, the snapshot is not written, and the exit status is
// 128 + the signal (resume from the last checkpoint to go on).
// Resumed, the CSV files drop the rows written after the checkpoint by the run that stopped and
// continue from there, so an interrupted run resumed from its last checkpoint leaves the same
// bytes (CSV, snapshot, checkpoint) as an uninterrupted one.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "framework/model/behaviour_registry.h"

namespace lighting {

struct RunModelOptions {
  std::string file;
  std::uint64_t steps = 0;            // the step count to reach (a resumed run counts from step 0 too)
  std::optional<std::uint64_t> seed;  // default 0; a resumed run takes the checkpoint's
  int threads = 0;
  std::string checkpoint;
  std::uint64_t every = 1;
  std::string resume;
  std::string collect;  // AGENT[:V1,V2,...]
  std::uint64_t collectEvery = 1;
  std::string output;  // the --collect CSV
  std::string snapshot;
};

// The behaviours `ala run` loads a model file with: the expression and ALA behaviours, then
// whatever `moreBehaviours` registers (Python's ala.framework.Model.load uses it too).
framework::BehaviourRegistry runRegistry(
    const std::function<void(framework::BehaviourRegistry&)>& moreBehaviours = {});

// Throws std::runtime_error naming the flag or the file for bad input. The registry holds the
// expression and ALA behaviours, and whatever `moreBehaviours` registers (the `ala` program
// adds the C++ behaviours of the shipped examples, framework/examples/sir/).
int runModel(const RunModelOptions& options,
             const std::function<void(framework::BehaviourRegistry&)>& moreBehaviours = {});

}  // namespace lighting
