#pragma once
// Per-agent data collection to CSV (Mesa's agent reporters, Agents.jl's adata): one row per
// agent of a type, with the chosen variables, every n steps (and for the state when attached):
//   step,id,energy,position.x,position.y,position.z
//   0,0,1,0.25,3.5,1
// Rows are in id order; numbers are written as the shortest text that reads back to the same
// value (float variables as float, double as double), so the file is the same for any thread
// count. Declared in a model file under "collect" ({"agent", "variables"?, "every"?, "file"})
// or built here from C++.

#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "framework/sim/simulation.h"

namespace framework {

class AgentLog {
 public:
  // Throws std::invalid_argument for an unknown agent type or variable (naming it) or every
  // < 1, std::runtime_error naming the path when the file cannot be written.
  // With `resumeAfter` (a run resumed from a checkpoint of that step), the file must exist with
  // the same header: its rows of later steps (written after the checkpoint by the run that was
  // interrupted) are dropped, and rows are appended from there, so an interrupted and resumed
  // run leaves the bytes of an uninterrupted one.
  AgentLog(const ModelDescription& model, const ModelDescription::Collection& collection,
           const std::string& path, std::optional<std::uint64_t> resumeAfter = std::nullopt);
  // Adds an observer that records after every step whose count is a multiple of `every`, and
  // records the current state now unless resuming (the log must outlive the simulation's stepping).
  void attach(Simulation& sim);
  void record(const Simulation& sim);  // one row per agent, now
  const std::string& path() const { return path_; }

 private:
  ModelDescription::Collection collection_;
  std::vector<int> columns_;
  std::string path_;
  std::ofstream out_;
  bool resumed_ = false;
};

// One attached AgentLog per collection the model declares, its file relative to `directory`
// (absolute file names are kept). Keep the result alive while stepping.
// `resumeAfter` as for AgentLog.
std::vector<std::unique_ptr<AgentLog>> attachCollections(
    Simulation& sim, const std::string& directory, std::optional<std::uint64_t> resumeAfter = std::nullopt);

}  // namespace framework
