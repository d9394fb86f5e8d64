#include "lighting/app/run_model.h"

#include <atomic>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "framework/io/agent_log.h"
#include "framework/io/checkpoint.h"
#include "framework/io/model_json.h"
#include "framework/io/snapshot.h"
#include "framework/sim/simulation.h"
#include "lighting/ala/gold_miner.h"
#include "lighting/app/output_rules.h"
#include "lighting/film/staged_outputs.h"

namespace lighting {

namespace {

// "AGENT[:V1,V2,...]" as a collection of the model, checked against it.
framework::ModelDescription::Collection parseCollect(const framework::ModelDescription& model,
                                                     const RunModelOptions& o) {
  framework::ModelDescription::Collection c;
  std::size_t colon = o.collect.find(':');
  c.agentType = o.collect.substr(0, colon);
  const framework::AgentDescription* agent = model.findAgent(c.agentType);
  if (!agent) throw std::runtime_error("--collect: " + o.file + " has no agent type '" + c.agentType + "'");
  if (colon != std::string::npos) {
    std::stringstream list(o.collect.substr(colon + 1));
    for (std::string v; std::getline(list, v, ',');) {
      if (agent->variableIndex(v) < 0)
        throw std::runtime_error("--collect: agent '" + c.agentType + "' has no variable '" + v + "'");
      c.variables.push_back(v);
    }
    if (c.variables.empty()) throw std::runtime_error("--collect: no variable after ':'");
  }
  c.every = o.collectEvery;
  c.file = o.output;
  return c;
}

// The CSV logs of the run (the model's own "collect" files, then --collect's), staged: each is
// written into its temporary as the run goes, and committed at the end, or when the run is
// interrupted, with the rows up to the last step done. A resumed run continues a copy of the
// file it resumes, so the file itself is never half-written.
class StagedLogs {
 public:
  StagedLogs(const framework::ModelDescription& model,
             const std::optional<framework::ModelDescription::Collection>& collect) {
    std::vector<std::string> targets;
    for (const auto& c : model.collections()) {
      collections_.push_back(c);
      targets.push_back(c.file);  // relative to the current directory, as the rules checked it
    }
    if (collect) {
      collections_.push_back(*collect);
      targets.push_back(collect->file);
    }
    targets_ = targets;
    staged_.emplace(std::move(targets));
  }

  void attach(framework::Simulation& sim, std::optional<std::uint64_t> resumedAt) {
    for (std::size_t i = 0; i < collections_.size(); ++i) {
      const std::string& temporary = staged_->temporary(i);
      try {
        if (resumedAt && std::filesystem::exists(targets_[i]))
          std::filesystem::copy_file(targets_[i], temporary,
                                     std::filesystem::copy_options::overwrite_existing);
        else if (resumedAt)
          throw std::runtime_error(targets_[i] + ": cannot open the collection to resume (it must exist)");
        logs_.push_back(
            std::make_unique<framework::AgentLog>(sim.model(), collections_[i], temporary, resumedAt));
      } catch (const std::runtime_error& e) {  // name the file, not its temporary
        std::string what = e.what();
        for (std::size_t at; (at = what.find(temporary)) != std::string::npos;)
          what.replace(at, temporary.size(), targets_[i]);
        throw std::runtime_error(what);
      }
      logs_.back()->attach(sim);
    }
  }

  void commit() {
    logs_.clear();  // closes the files
    staged_->commit();
  }

 private:
  std::vector<framework::ModelDescription::Collection> collections_;
  std::vector<std::string> targets_;
  std::optional<StagedOutputs> staged_;
  std::vector<std::unique_ptr<framework::AgentLog>> logs_;
};

// Every file of the run, checked before any work (lighting/app/output_rules.h): no output may
// be the model, the checkpoint resumed from, or another output. The model's own "collect"
// files are relative to the current directory.
void checkRunFiles(const RunModelOptions& o, const framework::ModelDescription& model) {
  OutputRules files;
  files.input("model", o.file);
  if (!o.resume.empty()) files.input("--resume", o.resume);
  if (!o.checkpoint.empty()) files.output("--checkpoint", o.checkpoint);
  if (!o.output.empty()) files.output("-o", o.output);
  if (!o.snapshot.empty()) files.output("--snapshot", o.snapshot);
  for (std::size_t i = 0; i < model.collections().size(); ++i)
    files.output(o.file + ": collect[" + std::to_string(i) + "].file", model.collections()[i].file);
  files.check();
}

// Steps to o.steps, writing the checkpoints; returns false when interrupted first (the first
// SIGINT or SIGTERM stops the run after the step under way).
bool stepTo(framework::Simulation& sim, const RunModelOptions& o) {
  if (!o.checkpoint.empty())
    sim.addObserver([&sim, &o](const framework::Simulation&) {
      if (sim.stepCount() % o.every == 0 || sim.stepCount() == o.steps)
        framework::writeCheckpoint(sim, o.checkpoint);
    });
  const bool stepsToRun = sim.stepCount() < o.steps;
  static std::atomic<bool> stop{false};
  setInterruptFlag(&stop);
  while (sim.stepCount() < o.steps && !stop.load()) sim.step();
  setInterruptFlag(nullptr);
  if (stop.load()) return false;
  if (!o.checkpoint.empty() && !stepsToRun) framework::writeCheckpoint(sim, o.checkpoint);
  return true;
}

}  // namespace

framework::BehaviourRegistry runRegistry(
    const std::function<void(framework::BehaviourRegistry&)>& moreBehaviours) {
  framework::BehaviourRegistry registry;
  registerAlaBehaviours(registry);
  if (moreBehaviours) moreBehaviours(registry);
  return registry;
}

int runModel(const RunModelOptions& o,
             const std::function<void(framework::BehaviourRegistry&)>& moreBehaviours) {
  if (o.every < 1) throw std::runtime_error("--every: must be at least 1");
  if (o.collectEvery < 1) throw std::runtime_error("--collect-every: must be at least 1");
  if (!o.collect.empty() && o.output.empty()) throw std::runtime_error("--collect needs -o FILE.csv");
  if (o.collect.empty() && !o.output.empty())
    throw std::runtime_error("-o needs --collect AGENT[:VARIABLES]");
  const framework::BehaviourRegistry registry = runRegistry(moreBehaviours);
  framework::ModelDescription model = framework::loadModelFile(o.file, registry);
  std::optional<framework::ModelDescription::Collection> collect;
  if (!o.collect.empty()) collect = parseCollect(model, o);
  checkRunFiles(o, model);

  framework::Simulation sim(model, {.seed = o.seed.value_or(0), .threads = o.threads});
  std::optional<std::uint64_t> resumedAt;
  if (!o.resume.empty()) {
    framework::readCheckpoint(sim, o.resume);
    resumedAt = sim.stepCount();
    if (*resumedAt > o.steps)
      throw std::runtime_error("--resume: " + o.resume + " is at step " + std::to_string(*resumedAt) +
                               ", past --steps " + std::to_string(o.steps));
  }
  std::optional<StagedOutputs> snapshot;
  if (!o.snapshot.empty()) snapshot.emplace(std::vector<std::string>{o.snapshot});
  StagedLogs logs(model, collect);
  sim.initialise();  // the init behaviours: the rows of step 0 show the agents placed
  logs.attach(sim, resumedAt);
  if (!stepTo(sim, o)) {
    logs.commit();
    std::cerr << "ala: interrupted after step " << sim.stepCount()
              << ": wrote the CSV logs up to it and no snapshot (resume from the last checkpoint)\n";
    return 128 + interruptSignal();
  }
  logs.commit();
  if (snapshot) {
    framework::writeSnapshotJson(sim, snapshot->temporary(0));
    snapshot->commit();
  }
  return 0;
}

}  // namespace lighting
