#pragma once
// Per-agent data collection to CSV (Mesa's agent reporters, Agents.jl's adata): one row per
// agent of a type, with the chosen variables, every n steps (and for the state when attached):
//   step,id,energy,position.x,position.y,position.z
//   0,0,1,0.25,3.5,1
// Rows are in id order; numbers are written as the shortest text that reads back to the same
// value (float variables as float, double as double), so the file is the same for any thread
// count. Declared in a model file under "collect" ({"agent", "variables"?, "every"?, "file"})
// or built here from C++.

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "framework/sim/simulation.h"

namespace framework {

class AgentLog {
 public:
  // Throws std::invalid_argument for an unknown agent type or variable (naming it) or every
  // < 1, std::runtime_error naming the path when the file cannot be written.
  AgentLog(const ModelDescription& model, const ModelDescription::Collection& collection,
           const std::string& path);
  // Adds an observer that records after every step whose count is a multiple of `every`, and
  // records the current state now (the log must outlive the simulation's stepping).
  void attach(Simulation& sim);
  void record(const Simulation& sim);  // one row per agent, now
  const std::string& path() const { return path_; }

 private:
  ModelDescription::Collection collection_;
  std::vector<int> columns_;
  std::string path_;
  std::ofstream out_;
};

// One attached AgentLog per collection the model declares, its file relative to `directory`
// (absolute file names are kept). Keep the result alive while stepping.
std::vector<std::unique_ptr<AgentLog>> attachCollections(Simulation& sim, const std::string& directory);

}  // namespace framework
