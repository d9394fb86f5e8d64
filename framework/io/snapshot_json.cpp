#include <fstream>
#include <stdexcept>

#include "framework/io/snapshot.h"

namespace framework {

namespace {
nlohmann::json toJson(const Value& v) {
  return std::visit(
      [](const auto& x) -> nlohmann::json {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Vec3>)
          return nlohmann::json::array({x.x, x.y, x.z});
        else if constexpr (std::is_same_v<T, std::uint8_t>)
          return static_cast<unsigned>(x);
        else
          return x;
      },
      v);
}
}  // namespace

nlohmann::json snapshotJson(const Simulation& sim) {
  nlohmann::json out;
  out["model"] = sim.model().name();
  out["step"] = sim.stepCount();
  out["seed"] = sim.seed();
  out["ids_issued"] = sim.idsIssued();
  nlohmann::json agents = nlohmann::json::object();
  for (const auto& type : sim.model().agents()) {
    const AgentPopulation& pop = sim.population(type.name());
    const SensorStore& sensors = pop.sensors();
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t i = 0; i < pop.size(); ++i) {
      nlohmann::json a = nlohmann::json::object();
      a["id"] = pop.id(i).value();
      for (std::size_t v = 0; v < type.variables().size(); ++v)
        a[type.variables()[v].name] = toJson(pop.get(i, static_cast<int>(v)));
      if (!type.sensorKinds().empty()) {
        nlohmann::json s = nlohmann::json::array();
        for (std::uint32_t j = sensors.begin(i); j < sensors.end(i); ++j) {
          Vec3 p = sensors.positions()[j];
          const SensorKindDescription& kind = type.sensorKinds()[sensors.kinds()[j]];
          nlohmann::json one = {{"kind", kind.name}, {"position", {p.x, p.y, p.z}}};
          for (std::size_t f = 0; f < kind.fields.size(); ++f)
            one[kind.fields[f].name] = toJson(sensors.get(j, f));
          s.push_back(std::move(one));
        }
        a["sensors"] = std::move(s);
      }
      list.push_back(std::move(a));
    }
    agents[type.name()] = std::move(list);
  }
  out["agents"] = std::move(agents);
  nlohmann::json graphs = nlohmann::json::object();
  for (const auto& d : sim.model().graphs()) {
    const MessageGraph& g = sim.graph(d.name());
    nlohmann::json edges = nlohmann::json::array();
    for (const auto& e : g.edges()) edges.push_back({e.from.value(), e.to.value(), e.weight});
    graphs[d.name()] = {{"agent", d.agentType()},
                        {"topology", std::string(topologyName(d.topology()))},
                        {"directed", d.directed()},
                        {"edges", std::move(edges)},
                        {"messages_delivered", sim.mailbox(d.name()).delivered()}};
    if (d.betweenTypes()) graphs[d.name()]["to"] = d.receiverType();
  }
  out["graphs"] = std::move(graphs);
  return out;
}

std::string snapshotText(const Simulation& sim) { return snapshotJson(sim).dump(1); }

void writeTextFile(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot open file for writing");
  f << text;
  if (!f) throw std::runtime_error(path + ": write failed");
}

void writeSnapshotJson(const Simulation& sim, const std::string& path) {
  writeTextFile(path, snapshotText(sim) + "\n");
}

}  // namespace framework
