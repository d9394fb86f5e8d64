#pragma once
// The named command-line options of the `ala` and `ala-bench` programs: each flag with its help
// text and the values it accepts, written once here and declared by every subcommand that
// takes it (lighting/app/cli/commands.cpp, bench/). An option that means the same thing in two
// subcommands, or in both programs, is one entry: its range and its text cannot drift apart.
// A range keeps the type CLI11 reads the value as (int, std::int64_t, std::uint64_t, double):
// that type is part of what `--help` prints ("INT in [1 - 16384]") and of what is refused.
//
// Only the two programs include this header (it needs CLI11, which the libraries do not).
#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

namespace lighting::cli {

template <typename T>
struct Range {
  T lo, hi;  // inclusive
};

// An option without a range: its flags ("-o,--output", "scene" for a positional) and help.
struct Option {
  const char* flags;
  const char* help;
};

// An option whose values are checked against a range.
template <typename T>
struct RangedOption {
  const char* flags;
  const char* help;
  Range<T> range;
};

// Declares `option` on `cmd`, bound to `variable`. A non-empty `defaultIs` is the command's own
// default, appended to the help text as " (default: <defaultIs>)".
template <typename V>
CLI::Option* add(CLI::App* cmd, const Option& option, V& variable, const std::string& defaultIs = "") {
  std::string help = option.help;
  if (!defaultIs.empty()) help += " (default: " + defaultIs + ")";
  return cmd->add_option(option.flags, variable, help);
}

template <typename T, typename V>
CLI::Option* add(CLI::App* cmd, const RangedOption<T>& option, V& variable,
                 const std::string& defaultIs = "") {
  return add(cmd, Option{option.flags, option.help}, variable, defaultIs)
      ->check(CLI::Range(option.range.lo, option.range.hi));
}

// The ranges, each written once.
inline constexpr Range<int> kPixels{1, 16384};                       // an image side
inline constexpr Range<int> kThreadsOrAllCores{0, 4096};             // 0: every core
inline constexpr Range<int> kThreadCount{1, 4096};                   // the benchmarks' fixed counts
inline constexpr Range<int> kSamples{1, 1 << 20};                    // samples per pixel
inline constexpr Range<int> kBenchSamples{1, 1 << 16};               // the benchmarks' ladders
inline constexpr Range<std::int64_t> kCount{1, 2000000000};          // photons, agents
inline constexpr Range<std::int64_t> kBenchAgents{1, 100000000};     // ala-bench ala's agent counts
inline constexpr Range<std::uint64_t> kStepCount{0, 1000000000};     // ala run --steps
inline constexpr Range<std::uint64_t> kStepInterval{1, 1000000000};  // every K steps
inline constexpr Range<int> kSweepSteps{0, 100000000};               // ala sweep --steps
inline constexpr Range<int> kSweepRuns{1, 1000000};                  // ala sweep --runs
inline constexpr Range<int> kPathSegments{1, 1024};                  // --max-depth
inline constexpr Range<int> kPointSide{1, 64};                       // ala show --point-size
inline constexpr Range<int> kReferenceSamples{2, 1 << 22};           // --reference-spp
inline constexpr Range<int> kSeedsPerRung{1, 64};                    // --seeds
inline constexpr Range<int> kCropCount{1, 4096};                     // --judge-crops
inline constexpr Range<double> kSeconds{0.0, 1e6};                   // ala-bench pm --seconds
inline constexpr Range<std::int64_t> kEmbreeRays{1000, std::int64_t{1} << 40};  // ala-bench rays

// Options shared by several subcommands, or by both programs.
inline constexpr Option kSceneFile{"scene", "Scene file"};
inline constexpr RangedOption<int> kWidth{"--width", "Image width in pixels", kPixels};
inline constexpr RangedOption<int> kHeight{"--height", "Image height in pixels", kPixels};
inline constexpr RangedOption<int> kSpp{"--spp", "Samples per pixel", kSamples};
inline constexpr RangedOption<int> kThreads{"--threads", "Worker threads, 0 for all cores",
                                            kThreadsOrAllCores};
inline constexpr RangedOption<std::int64_t> kAgentsCast{"--agents", "Agent rays cast from the lights",
                                                        kCount};
inline constexpr Option kSceneSeed{"--seed", "Random seed (default: the scene's)"};
inline constexpr Option kPngOutput{"-o,--output", "Output picture, ending in .png"};

// ala render
inline constexpr Option kRenderScene{"scene", "Scene file (JSON, see docs/scene-format.md)"};
inline constexpr Option kRenderSeed{"--seed", "Random seed in [0, 2^63 - 1] (default: the scene's)"};
inline constexpr RangedOption<int> kMaxDepth{"--max-depth", "Maximum path length in segments", kPathSegments};
inline constexpr RangedOption<std::int64_t> kRenderPhotons{
    "--photons", "Photons to trace (pm; ala's caustic map)", kCount};
inline constexpr RangedOption<std::int64_t> kRenderAgents{
    "--agents", "Agent rays cast from the lights (ALA integrator)", kCount};
inline constexpr Option kCrop{"--crop",
                              "x0,y0,x1,y1: render only the pixels x0 <= x < x1, y0 <= y < y1 of the film, "
                              "into an image of their size (default: the scene's render.crop, else the "
                              "whole film)"};
inline constexpr Option kExrOutput{"-o,--output", "Output image, ending in .exr"};
inline constexpr Option kStats{"--stats", "Write statistics (times, memory, rays, skipped stages) as JSON"};
inline constexpr Option kAov{"--aov",
                             "Extra layers in the EXR, and a PNG of each: albedo, normal, depth, oracle "
                             "(comma-separated) or all (docs/watching.md)"};

// ala compare
inline constexpr Option kMaxRelmse{"--max-relmse", "Exit with status 1 if relMSE exceeds this"};
inline constexpr Option kDiff{
    "--diff",
    "Write the signed luminance difference (test - reference) as a PNG: blue below, "
    "red above, with a colour bar from -scale to +scale below the picture"};
inline constexpr Option kDiffScale{"--scale",
                                   "The difference that saturates the colours (default: the largest)"};

// ala simulate
inline constexpr Option kPhases{"--steps", "Phases to run (default: all)"};
inline constexpr Option kUntil{"--until", "Run up to and including this phase: cast, network, deploy"};
inline constexpr Option kSnapshots{"--snapshots", "Directory for the snapshots (created)"};
inline constexpr Option kFormats{"--format", "Comma-separated: ply, json, csv (default: all three)"};
inline constexpr Option kPlyColour{"--color-by",
                                   "Agent variable the PLY points are coloured by (default: crossings)"};

// ala show
inline constexpr Option kWhat{"--what", "agents, sensors, network, photons or light-paths"};
inline constexpr Option kShowColour{"--color-by",
                                    "An agent variable (default crossings); sensors: kind or value; photons: "
                                    "map or power"};
inline constexpr RangedOption<int> kBackgroundSpp{"--spp", "Samples per pixel of the background render",
                                                  kSamples};
inline constexpr RangedOption<std::int64_t> kShowPhotons{"--photons", "Photons emitted for --what photons",
                                                         kCount};
inline constexpr RangedOption<int> kPointSize{"--point-size", "Side of each drawn point, pixels", kPointSide};

// ala ludd
inline constexpr Option kMap{"--map", "global, caustic, radiance or agents"};
inline constexpr Option kCriteria{"--criteria",
                                  "Comma-separated; photons: power, direction; radiance: irradiance, normal; "
                                  "agents: scalar variables (default: the map's, docs/watching.md)"};
inline constexpr Option kRadius{"--radius", "Sphere radius, scene radii (default 0.05)"};
inline constexpr RangedOption<std::int64_t> kLuddPhotons{"--photons", "Photons emitted (photon maps)",
                                                         kCount};
inline constexpr Option kLuddScale{"--scale",
                                   "The LUDD at the top of the colour bar (default: the 99th percentile)"};

// ala sweep
inline constexpr Option kSweepFile{"file", "Scene or framework model file (JSON)"};
inline constexpr Option kParam{"--param", "PATH=v1,v2,...: a JSON path into the file and its values"};
inline constexpr RangedOption<int> kRuns{"--runs", "Runs of each combination, seeds base, base+1, ...",
                                         kSweepRuns};
inline constexpr Option kSweepSeed{"--seed", "Base seed (default: the scene's, or 0 for a model)"};
inline constexpr Option kSweepReference{"--reference", "EXR: each render's relMSE against it"};
inline constexpr Option kCsvOutput{"-o,--output", "CSV file (default: standard output)"};
inline constexpr RangedOption<int> kThreadsPerRank{"--threads", "Worker threads per rank, 0 for all cores",
                                                   kThreadsOrAllCores};
inline constexpr RangedOption<int> kSimulationSteps{"--steps", "Steps of each simulation (model files)",
                                                    kSweepSteps};

// ala run
inline constexpr Option kModelFile{"model", "Model file (JSON, docs/framework.md)"};
inline constexpr RangedOption<std::uint64_t> kStepsToReach{
    "--steps", "Step count to reach (a resumed run counts from step 0 too)", kStepCount};
inline constexpr Option kModelSeed{"--seed", "Random seed (default 0; a resumed run keeps the checkpoint's)"};
inline constexpr Option kCheckpoint{"--checkpoint",
                                    "Checkpoint file, written every --every steps and at the end"};
inline constexpr RangedOption<std::uint64_t> kEvery{"--every", "Steps between checkpoints (default 1)",
                                                    kStepInterval};
inline constexpr Option kResume{"--resume", "Checkpoint to start from (of the same model)"};
inline constexpr Option kCollect{"--collect",
                                 "AGENT[:V1,V2,...]: per-agent CSV of these variables (all when none)"};
inline constexpr RangedOption<std::uint64_t> kCollectEvery{
    "--collect-every", "Steps between collected rows (default 1)", kStepInterval};
inline constexpr Option kCollectOutput{"-o,--output", "The --collect CSV file"};
inline constexpr Option kSnapshot{"--snapshot", "Final JSON snapshot"};

// ala-bench
inline constexpr RangedOption<int> kBenchThreads{"--threads", "Threads for every render", kThreadCount};
inline constexpr RangedOption<int> kReferenceSpp{
    "--reference-spp", "Samples per pixel of the cached reference, both halves together (even)",
    kReferenceSamples};
inline constexpr RangedOption<int> kSeeds{
    "--seeds", "Seeds per rung (1, 2, ...): each point, its phase times and memory are the mean of theirs",
    kSeedsPerRung};
inline constexpr RangedOption<int> kJudgeCrops{
    "--judge-crops",
    "Judge every run on N crops stratified over the image (the reference is rendered only there; "
    "docs/benchmarks.md)",
    kCropCount};
inline constexpr RangedOption<int> kCropSize{"--crop-size", "Side of each --judge-crops crop in pixels",
                                             kPixels};
inline constexpr RangedOption<std::int64_t> kAlaBenchAgents{"--agents", "Agents cast (rays from the lights)",
                                                            kBenchAgents};
inline constexpr RangedOption<std::int64_t> kAlaBenchPhotons{
    "--photons", "Photons of pm's first run and of ALA's caustic map (default: the scene's)", kCount};
inline constexpr RangedOption<int> kAlaBenchSpp{"--spp", "Samples per pixel of ala and pm", kBenchSamples};
inline constexpr RangedOption<std::int64_t> kAgentCurve{
    "--curve", "Further agent counts, each rendered alone: a time-error curve for ALA", kBenchAgents};
inline constexpr RangedOption<std::int64_t> kPmPhotons{
    "--photons", "Photons (default: the scene's render.photons)", kCount};
inline constexpr RangedOption<int> kPmSpp{"--spp", "Photon mapper samples per pixel", kBenchSamples};
inline constexpr RangedOption<double> kPmSeconds{
    "--seconds", "Path tracer budget in seconds (default: the photon mapper's time)", kSeconds};
inline constexpr RangedOption<int> kRaysThreads{"--threads", "Threads for both measurements", kThreadCount};
inline constexpr RangedOption<int> kRaysSpp{"--spp", "Path tracer samples per pixel", kBenchSamples};
inline constexpr RangedOption<std::int64_t> kEmbreeRayCount{
    "--embree-rays", "Random rays for the Embree measurement", kEmbreeRays};
inline constexpr RangedOption<int> kScalingThreads{"--threads", "Threads of the count and pixel series",
                                                   kThreadCount};

}  // namespace lighting::cli
