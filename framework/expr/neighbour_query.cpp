#include "framework/expr/neighbour_query.h"

#include <stdexcept>

#include "framework/expr/expression_program.h"
#include "framework/graph/graph_builders.h"
#include "framework/sim/simulation.h"

namespace framework::expr {

void NeighbourState::prepare(const Program& p, const Simulation& sim, int ownType) {
  sets_.resize(p.neighbours.size());
  for (std::size_t k = 0; k < p.neighbours.size(); ++k) {
    const NeighbourSet& n = p.neighbours[k];
    const std::vector<int>& used = p.neighbourSlots[k];
    Copy& c = sets_[k];
    const AgentPopulation& pop = sim.population(n.agentType);
    c.values.resize(used.size());
    for (std::size_t u = 0; u < used.size(); ++u) {
      const Slot& s = p.slots[static_cast<std::size_t>(used[u])];
      std::vector<double>& out = c.values[u];
      out.clear();
      if (s.op == AggregateOp::Count) continue;
      withType(s.type, [&](auto tag) {
        using T = decltype(tag);
        std::span<const StorageOf<T>> column = pop.column<T>(static_cast<int>(s.offset));
        out.resize(column.size());
        for (std::size_t i = 0; i < column.size(); ++i)
          out[i] = toNumber(static_cast<T>(column[i]), s.component);
      });
    }
    if (n.graph >= 0) {
      c.graph = &sim.graph(sim.model().graphs()[static_cast<std::size_t>(n.graph)].name());
      continue;
    }
    // A radius set: a kd-tree over the neighbours' positions now, queried at the agents'.
    const std::string& position = pop.description().positionVariable();
    c.index.build(pop.column<Vec3>(position), pop.ids(),
                  "neighbours '" + n.name + "': agent '" + pop.typeName() + "', variable '" + position + "'");
    const AgentPopulation& own = sim.population(ownType);
    std::span<const Vec3> queries = own.column<Vec3>(own.description().positionVariable());
    requireFinitePositions(queries, own.ids(),
                           "neighbours '" + n.name + "': agent '" + own.typeName() + "', variable '" +
                               own.description().positionVariable() + "'");
    c.queries.assign(queries.begin(), queries.end());
    c.sameType = n.agentType == ownType;
  }
}

void NeighbourState::aggregate(const Program& p, std::size_t set, std::uint32_t index, double* slots) const {
  const NeighbourSet& n = p.neighbours[set];
  const Copy& c = sets_[set];
  const std::vector<int>& used = p.neighbourSlots[set];
  // The neighbours' indices in their population, ascending (so in ascending id): sums add in
  // that order on any thread.
  std::vector<std::uint32_t> members;
  if (n.graph >= 0) {
    const MessageGraph::Csr& g = c.graph->csr();
    const std::uint32_t vertex = c.graph->receiverBase() + index;
    if (vertex >= boost::num_vertices(g))
      throw std::logic_error("neighbours '" + n.name + "': graph not bound to the population");
    for (auto [e, end] = boost::in_edges(vertex, g); e != end; ++e) members.push_back(boost::source(*e, g));
  } else {
    for (const SpatialIndex::Neighbour& m :
         withinRadiusPeriodic(c.index, c.queries[index], n.radius, n.period))
      if (!c.sameType || m.index != index) members.push_back(m.index);
  }
  aggregateSlots(
      p.slots, used, members.size(), [&](std::size_t m, std::size_t k) { return c.values[k][members[m]]; },
      slots);
}

}  // namespace framework::expr
