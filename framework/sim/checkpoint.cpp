// Simulation::saveState and loadState: the state between steps as bytes (a checkpoint).
#include <cstring>
#include <stdexcept>

#include "framework/core/byte_stream.h"
#include "framework/sim/simulation.h"

namespace framework {

namespace {

constexpr char kMagic[8] = {'A', 'L', 'A', 'C', 'K', 'P', 'T', '1'};

std::string fields(const std::vector<VariableDescription>& list) {
  std::string s = "(";
  for (const auto& v : list) s += v.name + ":" + std::string(typeName(v.type)) + ",";
  return s + ")";
}

}  // namespace

std::string Simulation::signature() const {
  std::string s = "model " + model_->name() + "\n";
  for (const auto& a : model_->agents()) {
    s += "agent " + a.name() + fields(a.variables());
    for (const auto& k : a.sensorKinds()) s += " sensor " + k.name + fields(k.fields);
    s += "\n";
  }
  for (const auto& g : model_->graphs())
    s += "graph " + g.name() + " of " + g.agentType() + (g.betweenTypes() ? " to " + g.receiverType() : "") +
         " " + std::string(topologyName(g.topology())) + fields(g.fields()) +
         (g.delivery() == MessageDelivery::SameStep ? " same_step" : "") + "\n";
  s += "environment";
  for (const auto& p : model_->environment().properties())
    s += " " + p.name + ":" + std::string(typeName(p.type));
  s += "\nbehaviours";
  for (const auto& b : model_->behaviours()) s += " " + b.agentType() + "." + b.name();
  return s + "\n";
}

std::vector<std::byte> Simulation::saveState() {
  if (!initialised_) initialise();
  ByteWriter out;
  out.putBytes(kMagic, sizeof kMagic);
  out.putString(signature());
  out.put<std::uint64_t>(step_);
  out.put<std::uint64_t>(config_.seed);
  out.put<std::uint64_t>(ids_.issued());
  for (const auto& p : model_->environment().properties())
    withType(p.type, [&](auto tag) {
      using T = decltype(tag);
      out.put<StorageOf<T>>(static_cast<StorageOf<T>>(environment_->get<T>(p.name)));
    });
  for (std::size_t t = 0; t < populations_.size(); ++t) {
    AgentPopulation& pop = populations_[t];
    out.putVector(std::vector<AgentId>(pop.ids().begin(), pop.ids().end()));
    for (std::size_t v = 0; v < pop.description().variables().size(); ++v) {
      std::size_t bytes = storageSize(pop.description().variables()[v].type) * pop.size();
      out.put<std::uint64_t>(bytes);
      out.putBytes(pop.columnData(static_cast<int>(v)), bytes);
    }
    pop.sensors().saveState(out);
  }
  for (std::size_t g = 0; g < graphs_.size(); ++g) {
    // Field by field: a GraphEdge has padding, whose bytes are not part of the state.
    std::vector<AgentId> from, to;
    std::vector<float> weight;
    for (const GraphEdge& e : graphs_[g].edges()) {
      from.push_back(e.from);
      to.push_back(e.to);
      weight.push_back(e.weight);
    }
    out.putVector(from);
    out.putVector(to);
    out.putVector(weight);
    mailboxes_[g].saveState(out);
  }
  return out.bytes();
}

void Simulation::loadState(std::span<const std::byte> bytes, const std::string& what) {
  ByteReader in(bytes, what);
  char magic[sizeof kMagic];
  in.getBytes(magic, sizeof magic);
  if (std::memcmp(magic, kMagic, sizeof magic) != 0) in.fail("not a checkpoint of this program");
  std::string saved = in.getString();
  if (saved != signature())
    in.fail("saved from another model (its declaration:\n" + saved + "this one's:\n" + signature() + ")");
  std::uint64_t step = in.get<std::uint64_t>();
  config_.seed = in.get<std::uint64_t>();
  std::uint64_t issued = in.get<std::uint64_t>();
  for (const auto& p : model_->environment().properties())
    withType(p.type, [&](auto tag) {
      using T = decltype(tag);
      environment_->set<T>(p.name, static_cast<T>(in.get<StorageOf<T>>()));
    });
  for (std::size_t t = 0; t < populations_.size(); ++t) {
    AgentPopulation pop(model_->agents()[t]);
    std::vector<AgentId> ids = in.getVector<AgentId>();
    pop.reserve(ids.size());
    for (AgentId id : ids) {
      if (id.value() >= issued) in.fail("an agent id beyond the ids issued");
      pop.append(id);
    }
    for (std::size_t v = 0; v < pop.description().variables().size(); ++v) {
      std::size_t size = storageSize(pop.description().variables()[v].type) * pop.size();
      if (in.get<std::uint64_t>() != size)
        in.fail("a column of agent '" + pop.typeName() + "' has the wrong size");
      in.getBytes(pop.columnData(static_cast<int>(v)), size);
    }
    pop.sensors().loadState(in);
    if (pop.sensors().agentCount() != pop.size())
      in.fail("sensors of agent '" + pop.typeName() + "' do not match");
    populations_[t] = std::move(pop);
  }
  for (std::size_t g = 0; g < graphs_.size(); ++g) {
    std::vector<AgentId> from = in.getVector<AgentId>(), to = in.getVector<AgentId>();
    std::vector<float> weight = in.getVector<float>();
    if (from.size() != to.size() || from.size() != weight.size()) in.fail("inconsistent graph edges");
    std::vector<GraphEdge> edges;
    for (std::size_t i = 0; i < from.size(); ++i) edges.push_back({from[i], to[i], weight[i]});
    graphs_[g].setEdges(std::move(edges));
    mailboxes_[g].loadState(in);
    int t = model_->agentIndex(model_->graphs()[g].receiverType());
    bindGraph(g);
    if (mailboxes_[g].receivers() != populations_[t].size()) in.fail("a mailbox does not match its agents");
    if (knn_[g]) knn_[g]->reset();
  }
  if (!in.atEnd()) in.fail("trailing bytes");
  ids_ = AgentIdAllocator();
  while (ids_.issued() < issued) ids_.next();
  step_ = step;
  initialised_ = true;
  for (std::size_t t = 0; t < populations_.size(); ++t) {
    dead_[t].assign(populations_[t].size(), 0);
    spatial_[t].reset();
  }
  std::fill(populationChanged_.begin(), populationChanged_.end(), false);
}

}  // namespace framework
