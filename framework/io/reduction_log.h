#pragma once
// Per-step reductions as CSV, one row per step: for every agent type its count and the mean of
// every variable (vec3 per component; bool as the fraction true), e.g.
//   step,Person.count,Person.state.mean,Person.position.x.mean,...
// Sums run serially in id order in double precision, so the log is the same for any threads.

#include <fstream>
#include <string>
#include <vector>

#include "framework/sim/simulation.h"

namespace framework {

class ReductionLog {
 public:
  explicit ReductionLog(const std::string& path);  // throws std::runtime_error
  // Adds an observer to `sim` that records a row after each of its steps (the log must outlive
  // the simulation's stepping), and records the current state as a first row.
  void attach(Simulation& sim);
  void record(const Simulation& sim);
  static std::vector<std::string> header(const ModelDescription& model);
  static std::vector<double> row(const Simulation& sim);  // matches header(); step first

 private:
  std::string path_;
  std::ofstream out_;
  bool headerWritten_ = false;
};

}  // namespace framework
