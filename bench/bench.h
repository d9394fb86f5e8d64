#pragma once
// Each benchmark registers one subcommand of ala-bench and prints one JSON object on stdout.
#include <CLI/CLI.hpp>

#include <stdexcept>
#include <string>

#include "bench/run.h"

namespace bench {
void registerRays(CLI::App& app);       // ala-bench rays SCENE
void registerFramework(CLI::App& app);  // ala-bench framework
void registerPm(CLI::App& app);         // ala-bench pm SCENE
void registerAla(CLI::App& app);        // ala-bench ala SCENE
void registerErrorTime(CLI::App& app);  // ala-bench error-time SCENE
void registerPaper(CLI::App& app);      // ala-bench paper SCENE
void registerScaling(CLI::App& app);    // ala-bench scaling SCENE
void registerMpi(CLI::App& app);        // ala-bench mpi SCENE

// Thrown after a benchmark has printed its JSON when it refuses to judge a result (an error
// below 5 x the reference floor, reference_floor.h): ala-bench exits with kRefusedExitCode.
class RefusedJudgement : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
constexpr int kRefusedExitCode = 3;

// The options every rendering benchmark shares, checked the same way everywhere.
struct CommonArgs {
  std::string scene;
  int width = 256, height = 256, threads = 2;
};
void addCommonOptions(CLI::App* cmd, CommonArgs& args);
// --reference-spp, the same flag, range and text in every benchmark that judges images.
void addReferenceSppOption(CLI::App* cmd, int& referenceSpp);
// --reference-integrator path|bdpt|vcm of error-time and paper (CurveSettings::referenceIntegrator):
// what renders the reference. Returns the option, so that a caller can tell whether it was given.
CLI::Option* addReferenceIntegratorOption(CLI::App* cmd, std::string& integrator);
// --seeds S of error-time and paper (CurveSettings::seeds), in [1, 64].
void addSeedsOption(CLI::App* cmd, int& seeds);
// --judge-crops N and --crop-size S of error-time and paper (CurveSettings::judgeCrops,
// cropSize); --crop-size needs --judge-crops.
void addCropOptions(CLI::App* cmd, int& judgeCrops, int& cropSize);
// The run settings of those options (size and threads; the rest RunSettings' defaults).
RunSettings runSettings(const CommonArgs& args);
}  // namespace bench
