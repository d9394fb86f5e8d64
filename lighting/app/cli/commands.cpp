// The option tables of the `ala` subcommands. Each subcommand declares its options from the
// named options of lighting/app/cli/options.h (flag, help text and range written once there),
// in the order `ala <command> --help` lists them, and binds the function that runs it.
#include "lighting/app/cli/commands.h"

#include <memory>
#include <string>

#include "lighting/ala/ala_settings.h"
#include "lighting/app/cli/options.h"
#include "lighting/app/cli/run_commands.h"
#include "lighting/app/registry.h"
#include "lighting/app/run_model.h"
#include "lighting/app/sweep.h"

namespace lighting::cli {

namespace {

// The default agent count the help texts state: the scene's render.agents, else the ALA
// integrator's default (lighting/app/render_setup.h, swarmOptions).
std::string defaultAgents() { return "the scene's, else " + std::to_string(kDefaultAlaAgents); }

Command declareRender(CLI::App& app, const framework::Comm& world) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* c =
      app.add_subcommand("render", "Render a JSON scene to a linear EXR (and an sRGB PNG beside it)");
  add(c, kRenderScene, a->scene)->required();
  c->add_option("--integrator", a->integrator,
                "Integrator: " + knownIntegrators() + " (default: the scene's)");
  add(c, kSpp, a->spp, "the scene's");
  add(c, kWidth, a->width, "the scene's");
  add(c, kHeight, a->height, "the scene's");
  add(c, kThreads, a->threads);
  add(c, kRenderSeed, a->seed);
  add(c, kMaxDepth, a->maxDepth);
  add(c, kCrop, a->crop);
  add(c, kRenderPhotons, a->photons);
  add(c, kRenderAgents, a->agents);
  add(c, kExrOutput, a->output)->required();
  add(c, kStats, a->statsPath);
  add(c, kAov, a->aov);
  c->add_flag("-q,--quiet", a->quiet, "No progress bar or summary");
  return {c, [a, &world] { return runRender(*a, world); }};
}

Command declareCompare(CLI::App& app) {
  auto a = std::make_shared<CompareArgs>();
  CLI::App* c = app.add_subcommand("compare",
                                   "Compare two images: prints {rmse, relmse, nonfinite_pixels} as JSON; "
                                   "--diff writes a difference image");
  c->add_option("test", a->test, "Image to judge")->required();
  c->add_option("reference", a->reference, "Reference image")->required();
  add(c, kMaxRelmse, a->maxRelmse);
  add(c, kDiff, a->diff);
  add(c, kDiffScale, a->scale);
  return {c, [a] { return runCompare(*a); }};
}

Command declareInfo(CLI::App& app) {
  auto scene = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand(
      "info", "Validate a scene and print a summary (with its content fingerprint) as JSON");
  add(c, kSceneFile, *scene)->required();
  return {c, [scene] { return runInfo(*scene); }};
}

Command declareSimulate(CLI::App& app) {
  struct Args {
    std::string scene, formats = "ply,json,csv";
    SimulateOptions o;
  };
  auto a = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand("simulate",
                                   "Run the ALA swarm phase by phase (cast, network, deploy), writing a "
                                   "snapshot after each (PLY, JSON, CSV); "
                                   "prints the per-phase counts as JSON");
  add(c, kSceneFile, a->scene)->required();
  add(c, kAgentsCast, a->o.agents, defaultAgents());
  add(c, kSceneSeed, a->o.seed);
  add(c, kThreads, a->o.threads);
  CLI::Option* steps = add(c, kPhases, a->o.steps);
  add(c, kUntil, a->o.until)->excludes(steps);
  add(c, kSnapshots, a->o.snapshots)->required();
  add(c, kFormats, a->formats);
  add(c, kPlyColour, a->o.colorBy);
  return {c, [a] {
            a->o.formats = splitCommas(a->formats);
            return runSimulate(a->scene, a->o);
          }};
}

Command declareShow(CLI::App& app) {
  auto scene = std::make_shared<std::string>();
  auto o = std::make_shared<ShowOptions>();
  CLI::App* c = app.add_subcommand("show",
                                   "Draw agents, sensors, networks, light paths or photons over a quick "
                                   "render of the scene, depth-tested, "
                                   "coloured with a colour bar; prints what was drawn as JSON");
  add(c, kSceneFile, *scene)->required();
  add(c, kWhat, o->what)->check(CLI::IsMember({"agents", "sensors", "network", "photons", "light-paths"}));
  add(c, kShowColour, o->colorBy);
  add(c, kPngOutput, o->output)->required();
  add(c, kWidth, o->width, "the scene's");
  add(c, kHeight, o->height, "the scene's");
  add(c, kBackgroundSpp, o->spp);
  add(c, kAgentsCast, o->agents, defaultAgents());
  add(c, kShowPhotons, o->photons);
  add(c, kSceneSeed, o->seed);
  add(c, kThreads, o->threads);
  add(c, kPointSize, o->pointSize);
  return {c, [scene, o] { return runShow(*scene, *o); }};
}

Command declareLudd(CLI::App& app) {
  struct Args {
    std::string scene, criteria;
    LuddMapOptions o;
  };
  auto a = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand("ludd",
                                   "The local useful data density (paper Eq. 1-2) of photons or agents at "
                                   "each pixel's first hit, in false "
                                   "colour with a colour bar; prints the mean LUDD as JSON");
  add(c, kSceneFile, a->scene)->required();
  add(c, kMap, a->o.map)->check(CLI::IsMember({"global", "caustic", "radiance", "agents"}));
  add(c, kCriteria, a->criteria);
  add(c, kRadius, a->o.radius);
  add(c, kPngOutput, a->o.output)->required();
  add(c, kWidth, a->o.width, "the scene's");
  add(c, kHeight, a->o.height, "the scene's");
  add(c, kLuddPhotons, a->o.photons);
  add(c, kAgentsCast, a->o.agents, defaultAgents());
  add(c, kLuddScale, a->o.scale);
  add(c, kSceneSeed, a->o.seed);
  add(c, kThreads, a->o.threads);
  return {c, [a] {
            a->o.criteria = splitCommas(a->criteria);
            return runLudd(a->scene, a->o);
          }};
}

Command declareSweep(CLI::App& app, const framework::Comm& world) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* c = app.add_subcommand(
      "sweep",
      "A parameter study: every combination of the --param values, --runs times each, as whole renders "
      "(scene) "
      "or simulations (model file), spread over the ranks of mpirun; one CSV row per member "
      "(docs/distributed.md)");
  add(c, kSweepFile, o->file)->required();
  add(c, kParam, o->params)->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)->required();
  add(c, kRuns, o->runs);
  add(c, kSweepSeed, o->seed);
  add(c, kSweepReference, o->reference);
  add(c, kCsvOutput, o->output);
  add(c, kThreadsPerRank, o->threads);
  add(c, kSimulationSteps, o->steps);
  return {c, [o, &world] { return runSweep(*o, world); }};
}

Command declareRun(CLI::App& app, std::function<void(framework::BehaviourRegistry&)> moreBehaviours) {
  auto o = std::make_shared<RunModelOptions>();
  CLI::App* c = app.add_subcommand("run",
                                   "Run a framework model file for --steps steps: checkpoints to resume "
                                   "from, per-agent CSV, a final snapshot "
                                   "(docs/framework.md)");
  add(c, kModelFile, o->file)->required();
  add(c, kStepsToReach, o->steps)->required();
  add(c, kModelSeed, o->seed);
  add(c, kThreads, o->threads);
  CLI::Option* checkpoint = add(c, kCheckpoint, o->checkpoint);
  add(c, kEvery, o->every)->needs(checkpoint);
  add(c, kResume, o->resume);
  CLI::Option* collect = add(c, kCollect, o->collect);
  add(c, kCollectEvery, o->collectEvery)->needs(collect);
  add(c, kCollectOutput, o->output)->needs(collect);
  add(c, kSnapshot, o->snapshot);
  return {c, [o, more = std::move(moreBehaviours)] { return runModel(*o, more); }};
}

}  // namespace

std::vector<Command> declareCommands(CLI::App& app, const framework::Comm& world,
                                     std::function<void(framework::BehaviourRegistry&)> moreBehaviours) {
  return {declareRender(app, world), declareCompare(app),
          declareInfo(app),          declareSimulate(app),
          declareShow(app),          declareLudd(app),
          declareSweep(app, world),  declareRun(app, std::move(moreBehaviours))};
}

}  // namespace lighting::cli
