#include "framework/io/reduction_log.h"

#include <charconv>
#include <stdexcept>

namespace framework {

ReductionLog::ReductionLog(const std::string& path) : path_(path), out_(path, std::ios::binary) {
  if (!out_) throw std::runtime_error(path + ": cannot open file for writing");
}

std::vector<std::string> ReductionLog::header(const ModelDescription& model) {
  std::vector<std::string> h{"step"};
  for (const auto& a : model.agents()) {
    h.push_back(a.name() + ".count");
    for (const auto& v : a.variables()) {
      if (v.type == ValueType::Vec3) {
        for (const char* c : {".x", ".y", ".z"}) h.push_back(a.name() + "." + v.name + c + ".mean");
      } else {
        h.push_back(a.name() + "." + v.name + ".mean");
      }
    }
  }
  return h;
}

std::vector<double> ReductionLog::row(const Simulation& sim) {
  std::vector<double> r{static_cast<double>(sim.stepCount())};
  for (const auto& a : sim.model().agents()) {
    const AgentPopulation& pop = sim.population(a.name());
    const double n = static_cast<double>(pop.size());
    r.push_back(n);
    for (std::size_t v = 0; v < a.variables().size(); ++v) {
      int c = static_cast<int>(v);
      auto mean = [&](auto column, auto component) {
        double sum = 0;
        for (const auto& x : column) sum += static_cast<double>(component(x));
        return n > 0 ? sum / n : 0.0;
      };
      auto id = [](auto x) { return x; };
      switch (a.variables()[v].type) {
        case ValueType::Float:
          r.push_back(mean(pop.column<float>(c), id));
          break;
        case ValueType::Double:
          r.push_back(mean(pop.column<double>(c), id));
          break;
        case ValueType::Int32:
          r.push_back(mean(pop.column<std::int32_t>(c), id));
          break;
        case ValueType::Int64:
          r.push_back(mean(pop.column<std::int64_t>(c), id));
          break;
        case ValueType::UInt8:
        case ValueType::Bool:
          r.push_back(mean(pop.column<std::uint8_t>(c), id));
          break;
        case ValueType::Vec3: {
          auto col = pop.column<Vec3>(c);
          r.push_back(mean(col, [](const Vec3& p) { return p.x; }));
          r.push_back(mean(col, [](const Vec3& p) { return p.y; }));
          r.push_back(mean(col, [](const Vec3& p) { return p.z; }));
          break;
        }
      }
    }
  }
  return r;
}

void ReductionLog::attach(Simulation& sim) {
  record(sim);
  sim.addObserver([this](const Simulation& s) { record(s); });
}

void ReductionLog::record(const Simulation& sim) {
  if (!headerWritten_) {
    std::string line;
    for (const auto& h : header(sim.model())) line += (line.empty() ? "" : ",") + h;
    out_ << line << "\n";
    headerWritten_ = true;
  }
  std::string line;
  char buf[32];
  for (double x : row(sim)) {
    if (!line.empty()) line += ',';
    auto res = std::to_chars(buf, buf + sizeof buf, x);
    line.append(buf, res.ptr);
  }
  out_ << line << "\n";
  out_.flush();
  if (!out_) throw std::runtime_error(path_ + ": write failed");
}

}  // namespace framework
