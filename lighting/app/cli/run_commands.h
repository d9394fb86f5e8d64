#pragma once
// What each subcommand of `ala` does once its options are parsed (lighting/app/cli/commands.cpp
// declares them). Every command that writes files decides them through one OutputRules
// (lighting/app/output_rules.h) before any work, and writes them staged, committed together.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "framework/distributed/comm.h"
#include "lighting/app/ludd_map.h"
#include "lighting/app/show.h"
#include "lighting/app/simulate.h"

namespace lighting::cli {

struct RenderArgs {
  std::string scene, output, statsPath, aov;
  std::optional<std::string> integrator;
  std::optional<int> spp, width, height, maxDepth;
  std::optional<std::int64_t> photons, agents;
  std::optional<std::string> seed;  // parsed by parseSeed: CLI11 saturates out-of-range integers
  std::optional<std::string> crop;  // parsed by parseCrop (lighting/render/crop.h)
  int threads = 0;
  bool quiet = false;
};

// --seed of `ala render`: decimal digits only, at most 2^63 - 1 (as the scene's render.seed).
// "-1", "1e23" and 2^64 are refused rather than wrapped or saturated.
std::uint64_t parseSeed(const std::string& text);

// `ala render`: the EXR, its PNG, the stats and the AOV PNGs; under mpirun the ranks share the
// work and rank 0 writes. Returns 128 + the signal when interrupted.
int runRender(const RenderArgs& args, const framework::Comm& world);

struct CompareArgs {
  std::string test, reference, diff;
  std::optional<double> maxRelmse, scale;
};
int runCompare(const CompareArgs& args);

int runInfo(const std::string& scenePath);
int runSimulate(const std::string& scenePath, const SimulateOptions& options);
int runShow(const std::string& scenePath, const ShowOptions& options);
int runLudd(const std::string& scenePath, const LuddMapOptions& options);

// "a,b,c" as {"a", "b", "c"} (--format, --criteria).
std::vector<std::string> splitCommas(const std::string& list);

}  // namespace lighting::cli
