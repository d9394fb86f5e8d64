#include "framework/graph/graph_builders.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace framework {

std::vector<GraphEdge> buildKnnEdges(const SpatialIndex& index, std::span<const AgentId> ids, std::size_t k,
                                     bool directed) {
  if (ids.size() != index.size()) throw std::invalid_argument("buildKnnEdges: index and ids differ in size");
  std::size_t row = 0;
  std::vector<float> d2;
  std::vector<std::uint32_t> table = index.kNearestOfEach(k, row, &d2);
  std::vector<GraphEdge> edges;
  edges.reserve(table.size());
  for (std::size_t i = 0; i < ids.size(); ++i)
    for (std::size_t j = 0; j < row; ++j) {
      std::size_t t = i * row + j;
      AgentId a = ids[i], b = ids[table[t]];
      if (!directed && b < a) std::swap(a, b);
      edges.push_back({a, b, std::sqrt(d2[t])});
    }
  if (!directed) {
    // A mutual pair was found from both ends: keep it once.
    std::sort(edges.begin(), edges.end(), [](const GraphEdge& x, const GraphEdge& y) {
      return x.from != y.from ? x.from < y.from : x.to < y.to;
    });
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  }
  return edges;
}

std::vector<GraphEdge> buildChainEdges(std::span<const AgentId> ids, std::span<const std::int64_t> group,
                                       std::span<const double> order) {
  if (group.size() != ids.size() || order.size() != ids.size())
    throw std::invalid_argument("buildChainEdges: keys and ids differ in size");
  std::vector<std::uint32_t> perm(ids.size());
  std::iota(perm.begin(), perm.end(), 0u);
  std::sort(perm.begin(), perm.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (group[a] != group[b]) return group[a] < group[b];
    if (order[a] != order[b]) return order[a] < order[b];
    return ids[a] < ids[b];
  });
  std::vector<GraphEdge> edges;
  for (std::size_t i = 1; i < perm.size(); ++i)
    if (group[perm[i - 1]] == group[perm[i]]) edges.push_back({ids[perm[i - 1]], ids[perm[i]], 1.0f});
  return edges;
}

}  // namespace framework
