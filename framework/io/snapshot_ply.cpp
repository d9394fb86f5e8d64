#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "framework/io/snapshot.h"

namespace framework {

namespace {
// Shortest text that reads back to the same value: exact, and the same bytes on every run.
template <typename T>
void put(std::string& out, T x) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, r.ptr);
}

const char* plyType(ValueType t) {
  switch (t) {
    case ValueType::Float:
      return "float";
    case ValueType::Double:
    case ValueType::Int64:
      return "double";  // PLY has no 64-bit integers
    case ValueType::Int32:
      return "int";
    case ValueType::UInt8:
    case ValueType::Bool:
      return "uchar";
    case ValueType::Vec3:
      return "float";
  }
  return "float";
}

void putValue(std::string& out, const Value& v) {
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Vec3>) {
          put(out, x.x);
          out += ' ';
          put(out, x.y);
          out += ' ';
          put(out, x.z);
        } else if constexpr (std::is_same_v<T, bool>) {
          out += x ? '1' : '0';
        } else if constexpr (std::is_same_v<T, std::uint8_t>) {
          put(out, static_cast<unsigned>(x));
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          put(out, static_cast<double>(x));
        } else {
          put(out, x);
        }
      },
      v);
}
double scalarOf(const Value& v) {
  return std::visit(
      [](const auto& x) -> double {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Vec3>)
          return 0.0;
        else
          return static_cast<double>(x);
      },
      v);
}

// A blue-cyan-green-yellow-red ramp of t in [0, 1], as 0..255 components.
void putRamp(std::string& out, double t) {
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  double r = std::clamp(std::min(4 * t - 1.5, -4 * t + 4.5), 0.0, 1.0);
  double g = std::clamp(std::min(4 * t - 0.5, -4 * t + 3.5), 0.0, 1.0);
  double b = std::clamp(std::min(4 * t + 0.5, -4 * t + 2.5), 0.0, 1.0);
  for (double c : {r, g, b}) {
    out += ' ';
    put(out, static_cast<unsigned>(std::lround(255 * c)));
  }
}
}  // namespace

std::string agentsPly(const Simulation& sim, const std::string& agentType, const std::string& graphName,
                      const std::string& colorBy) {
  const AgentPopulation& pop = sim.population(agentType);
  const AgentDescription& type = pop.description();
  std::string position = type.positionVariable();
  if (position.empty())
    throw std::logic_error("PLY export: agent '" + agentType + "' has no position variable");
  int posIndex = type.variableIndex(position);
  const MessageGraph* graph = graphName.empty() ? nullptr : &sim.graph(graphName);
  if (graph && (graph->description().agentType() != agentType || graph->description().betweenTypes()))
    throw std::logic_error("PLY export: graph '" + graphName + "' does not connect '" + agentType +
                           "' agents");

  int colorIndex = -1;
  double lo = 0, hi = 0;
  if (!colorBy.empty()) {
    colorIndex = type.variableIndex(colorBy);
    if (colorIndex < 0 || type.variables()[colorIndex].type == ValueType::Vec3) {
      std::string names;
      for (const auto& v : type.variables())
        if (v.type != ValueType::Vec3) names += (names.empty() ? "" : ", ") + v.name;
      throw std::invalid_argument("PLY export: cannot colour by '" + colorBy + "': agent '" + agentType +
                                  "' has no such scalar variable (scalar variables: " + names + ")");
    }
    for (std::size_t i = 0; i < pop.size(); ++i) {
      double x = scalarOf(pop.get(i, colorIndex));
      lo = i == 0 ? x : std::min(lo, x);
      hi = i == 0 ? x : std::max(hi, x);
    }
  }
  std::string out = "ply\nformat ascii 1.0\ncomment model " + sim.model().name() + " step " +
                    std::to_string(sim.stepCount()) + " agents " + agentType + "\n";
  if (colorIndex >= 0) {
    out += "comment colour by " + colorBy + " from ";
    put(out, lo);
    out += " (blue) to ";
    put(out, hi);
    out += " (red)\n";
  }
  out += "element vertex " + std::to_string(pop.size()) + "\n";
  out += "property float x\nproperty float y\nproperty float z\nproperty double id\n";
  for (const auto& v : type.variables()) {
    if (v.name == position) continue;
    if (v.type == ValueType::Vec3) {
      for (const char* c : {"_x", "_y", "_z"}) out += "property float " + v.name + c + "\n";
    } else {
      out += std::string("property ") + plyType(v.type) + " " + v.name + "\n";
    }
  }
  if (colorIndex >= 0) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  if (graph) {
    for (const auto& e : graph->edges()) {
      auto a = pop.indexOf(e.from), b = pop.indexOf(e.to);
      if (a && b) edges.emplace_back(*a, *b);
    }
    out += "element edge " + std::to_string(edges.size()) + "\nproperty int vertex1\nproperty int vertex2\n";
  }
  out += "end_header\n";
  for (std::size_t i = 0; i < pop.size(); ++i) {
    putValue(out, pop.get(i, posIndex));
    out += ' ';
    put(out, static_cast<double>(pop.id(i).value()));
    for (std::size_t v = 0; v < type.variables().size(); ++v) {
      if (static_cast<int>(v) == posIndex) continue;
      out += ' ';
      putValue(out, pop.get(i, static_cast<int>(v)));
    }
    if (colorIndex >= 0) putRamp(out, hi > lo ? (scalarOf(pop.get(i, colorIndex)) - lo) / (hi - lo) : 0.5);
    out += '\n';
  }
  for (const auto& [a, b] : edges) {
    put(out, a);
    out += ' ';
    put(out, b);
    out += '\n';
  }
  return out;
}

std::string sensorsPly(const Simulation& sim, const std::string& agentType) {
  const AgentPopulation& pop = sim.population(agentType);
  const SensorStore& s = pop.sensors();
  const auto& kinds = pop.description().sensorKinds();
  std::string out = "ply\nformat ascii 1.0\ncomment model " + sim.model().name() + " step " +
                    std::to_string(sim.stepCount()) + " sensors of " + agentType + "\n";
  for (std::size_t k = 0; k < kinds.size(); ++k)
    out += "comment kind " + std::to_string(k) + " " + kinds[k].name + "\n";
  out += "element vertex " + std::to_string(s.size()) + "\n";
  out +=
      "property float x\nproperty float y\nproperty float z\nproperty ushort kind\nproperty double owner\n";
  // A PLY element has one property list, so every field of every kind is a property named
  // <kind>_<field>; a sensor of another kind writes 0 there.
  for (const auto& k : kinds)
    for (const auto& f : k.fields) {
      if (f.type == ValueType::Vec3) {
        for (const char* c : {"_x", "_y", "_z"}) out += "property float " + k.name + "_" + f.name + c + "\n";
      } else {
        out += std::string("property ") + plyType(f.type) + " " + k.name + "_" + f.name + "\n";
      }
    }
  out += "end_header\n";
  for (std::size_t j = 0; j < s.size(); ++j) {
    putValue(out, s.positions()[j]);
    out += ' ';
    put(out, static_cast<unsigned>(s.kinds()[j]));
    out += ' ';
    put(out, static_cast<double>(pop.id(s.owners()[j]).value()));
    for (std::size_t k = 0; k < kinds.size(); ++k)
      for (std::size_t f = 0; f < kinds[k].fields.size(); ++f) {
        out += ' ';
        putValue(out, k == s.kinds()[j] ? s.get(static_cast<std::uint32_t>(j), f)
                                        : defaultValue(kinds[k].fields[f].type));
      }
    out += '\n';
  }
  return out;
}

void writeAgentsPly(const Simulation& sim, const std::string& agentType, const std::string& path,
                    const std::string& graph, const std::string& colorBy) {
  writeTextFile(path, agentsPly(sim, agentType, graph, colorBy));
}

void writeSensorsPly(const Simulation& sim, const std::string& agentType, const std::string& path) {
  writeTextFile(path, sensorsPly(sim, agentType));
}

}  // namespace framework
