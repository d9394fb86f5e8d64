#include "framework/io/agent_log.h"

#include <charconv>
#include <filesystem>
#include <stdexcept>

namespace framework {

namespace {

template <typename T>
void number(std::string& line, T x) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, x);
  line.append(buf, r.ptr);
}

}  // namespace

AgentLog::AgentLog(const ModelDescription& model, const ModelDescription::Collection& c,
                   const std::string& path, std::optional<std::uint64_t> resumeAfter)
    : collection_(c), path_(path), resumed_(resumeAfter.has_value()) {
  const AgentDescription* a = model.findAgent(c.agentType);
  if (!a) throw std::invalid_argument("agent log: unknown agent type '" + c.agentType + "'");
  if (c.every < 1) throw std::invalid_argument("agent log: every must be at least 1");
  if (c.variables.empty())
    for (std::size_t v = 0; v < a->variables().size(); ++v) columns_.push_back(static_cast<int>(v));
  for (const std::string& name : c.variables) {
    int v = a->variableIndex(name);
    if (v < 0)
      throw std::invalid_argument("agent log: agent '" + c.agentType + "' has no variable '" + name + "'");
    columns_.push_back(v);
  }
  std::string header = "step,id";
  for (int v : columns_) {
    const VariableDescription& d = a->variables()[static_cast<std::size_t>(v)];
    if (d.type == ValueType::Vec3)
      for (const char* x : {".x", ".y", ".z"}) header += "," + d.name + x;
    else
      header += "," + d.name;
  }
  if (!resumeAfter) {
    out_.open(path, std::ios::binary);
    if (!out_) throw std::runtime_error(path + ": cannot open file for writing");
    out_ << header << "\n";
    return;
  }
  // Resuming: keep the header and the rows up to the checkpoint's step, then append.
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the collection to resume (it must exist)");
  std::string line, kept;
  if (!std::getline(in, line) || line != header)
    throw std::runtime_error(path + ": its header is not '" + header + "' (not this collection's file)");
  kept = line + "\n";
  while (std::getline(in, line)) {
    std::uint64_t step = 0;
    auto r = std::from_chars(line.data(), line.data() + line.size(), step);
    if (r.ec != std::errc() || r.ptr == line.data() + line.size() || *r.ptr != ',')
      throw std::runtime_error(path + ": a row does not start with its step");
    if (step > *resumeAfter) break;  // rows are in step order
    kept += line + "\n";
  }
  in.close();
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error(path + ": cannot open file for writing");
  out_ << kept;
  if (!out_) throw std::runtime_error(path + ": write failed");
}

void AgentLog::attach(Simulation& sim) {
  if (!resumed_) record(sim);  // a resumed log holds the state up to its checkpoint already
  sim.addObserver([this](const Simulation& s) {
    if (s.stepCount() % collection_.every == 0) record(s);
  });
}

void AgentLog::record(const Simulation& sim) {
  const AgentPopulation& pop = sim.population(collection_.agentType);
  std::string text, line;
  for (std::size_t i = 0; i < pop.size(); ++i) {
    line.clear();
    number(line, sim.stepCount());
    line += ',';
    number(line, pop.id(i).value());
    for (int v : columns_) {
      line += ',';
      std::visit(
          [&](const auto& x) {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, Vec3>) {
              number(line, x.x);
              line += ',';
              number(line, x.y);
              line += ',';
              number(line, x.z);
            } else if constexpr (std::is_same_v<T, bool>) {
              line += x ? '1' : '0';
            } else if constexpr (std::is_same_v<T, std::uint8_t>) {
              number(line, static_cast<unsigned>(x));
            } else {
              number(line, x);
            }
          },
          pop.get(i, v));
    }
    text += line;
    text += '\n';
  }
  out_ << text;
  out_.flush();
  if (!out_) throw std::runtime_error(path_ + ": write failed");
}

std::vector<std::unique_ptr<AgentLog>> attachCollections(Simulation& sim, const std::string& directory,
                                                         std::optional<std::uint64_t> resumeAfter) {
  std::vector<std::unique_ptr<AgentLog>> logs;
  for (const ModelDescription::Collection& c : sim.model().collections()) {
    std::filesystem::path file(c.file);
    std::string path = file.is_absolute() ? c.file : (std::filesystem::path(directory) / file).string();
    logs.push_back(std::make_unique<AgentLog>(sim.model(), c, path, resumeAfter));
    logs.back()->attach(sim);
  }
  return logs;
}

}  // namespace framework
