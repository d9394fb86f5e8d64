#include <charconv>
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
}  // namespace

std::string agentsPly(const Simulation& sim, const std::string& agentType, const std::string& graphName) {
  const AgentPopulation& pop = sim.population(agentType);
  const AgentDescription& type = pop.description();
  std::string position = type.positionVariable();
  if (position.empty())
    throw std::logic_error("PLY export: agent '" + agentType + "' has no position variable");
  int posIndex = type.variableIndex(position);
  const MessageGraph* graph = graphName.empty() ? nullptr : &sim.graph(graphName);
  if (graph && graph->description().agentType() != agentType)
    throw std::logic_error("PLY export: graph '" + graphName + "' does not connect '" + agentType +
                           "' agents");

  std::string out = "ply\nformat ascii 1.0\ncomment model " + sim.model().name() + " step " +
                    std::to_string(sim.stepCount()) + " agents " + agentType + "\n";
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
                    const std::string& graph) {
  writeTextFile(path, agentsPly(sim, agentType, graph));
}

void writeSensorsPly(const Simulation& sim, const std::string& agentType, const std::string& path) {
  writeTextFile(path, sensorsPly(sim, agentType));
}

}  // namespace framework
