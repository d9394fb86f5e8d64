// The options every rendering benchmark shares (bench.h).
#include "lighting/app/cli/options.h"
#include "bench/bench.h"
#include "bench/reference.h"

namespace bench {
namespace cli = lighting::cli;  // the named options of both programs

void addCommonOptions(CLI::App* cmd, CommonArgs& args) {
  cli::add(cmd, cli::kSceneFile, args.scene)->required()->check(CLI::ExistingFile);
  cli::add(cmd, cli::kBenchThreads, args.threads);
  cli::add(cmd, cli::kWidth, args.width);
  cli::add(cmd, cli::kHeight, args.height);
}

void addReferenceSppOption(CLI::App* cmd, int& referenceSpp) {
  cli::add(cmd, cli::kReferenceSpp, referenceSpp);
}

CLI::Option* addReferenceIntegratorOption(CLI::App* cmd, std::string& integrator) {
  return cmd
      ->add_option("--reference-integrator", integrator,
                   "Integrator that renders the reference: path, or bdpt or vcm where the path tracer cannot "
                   "converge (docs/benchmarks.md)")
      ->capture_default_str()
      ->check(CLI::IsMember(referenceIntegrators()));
}

void addSeedsOption(CLI::App* cmd, int& seeds) { cli::add(cmd, cli::kSeeds, seeds); }

void addCropOptions(CLI::App* cmd, int& judgeCrops, int& cropSize) {
  CLI::Option* crops = cli::add(cmd, cli::kJudgeCrops, judgeCrops, "none: the whole image");
  cli::add(cmd, cli::kCropSize, cropSize, std::to_string(cropSize))->needs(crops);
}

RunSettings runSettings(const CommonArgs& args) {
  RunSettings settings;
  settings.width = args.width;
  settings.height = args.height;
  settings.threads = args.threads;
  return settings;
}
}  // namespace bench
