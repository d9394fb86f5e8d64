#include "framework/graph/graph_builders.h"
#include "framework/core/huge_pages.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

namespace framework {

std::vector<GraphEdge> buildKnnEdges(const SpatialIndex& index, std::span<const AgentId> ids, std::size_t k,
                                     bool directed) {
  if (ids.size() != index.size()) throw std::invalid_argument("buildKnnEdges: index and ids differ in size");
  std::size_t row = 0;
  std::vector<float> d2;
  std::vector<std::uint32_t> table = index.kNearestOfEach(k, row, &d2);
  return knnEdgesFromTable(table, row, d2, ids, directed);
}

namespace {

// The undirected edges of a kNN table whose ids ascend with the index: each pair {i, j} goes to
// the bucket of its smaller index (a counting sort by source), each bucket is sorted by target
// and a mutual pair, found from both ends with the same distance, kept once. The same list as
// sorting every edge by (from, to) and dropping the duplicates, in linear time and in parallel.
std::vector<GraphEdge> undirectedByBuckets(std::span<const std::uint32_t> table, std::size_t row,
                                           std::span<const float> d2, std::span<const AgentId> ids) {
  const std::size_t n = ids.size();
  // Over the rows: entry t = i * row + j joins i and table[t].
  auto eachEntry = [&](auto&& body) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 2048), [&](const auto& range) {
      for (std::size_t i = range.begin(); i != range.end(); ++i)
        for (std::size_t t = i * row; t != (i + 1) * row; ++t) {
          const auto a = static_cast<std::uint32_t>(i), b = table[t];
          body(t, std::min(a, b), std::max(a, b));
        }
    });
  };
  std::vector<std::atomic<std::uint32_t>> fill(n);
  eachEntry([&](std::size_t, std::uint32_t low, std::uint32_t) {
    fill[low].fetch_add(1, std::memory_order_relaxed);
  });
  std::vector<std::uint32_t> start(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    start[i + 1] = start[i] + fill[i].load(std::memory_order_relaxed);
    fill[i].store(start[i], std::memory_order_relaxed);
  }
  // Each slot: (the other end, the entry); a bucket's order is fixed by the sort below, not by
  // the scatter.
  std::vector<std::uint64_t> slot = hugePageVector<std::uint64_t>(table.size());
  eachEntry([&](std::size_t t, std::uint32_t low, std::uint32_t high) {
    slot[fill[low].fetch_add(1, std::memory_order_relaxed)] = (std::uint64_t{high} << 32) | t;
  });
  std::vector<std::uint32_t> kept(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 2048), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      auto first = slot.begin() + start[i], last = slot.begin() + start[i + 1];
      std::sort(first, last);
      kept[i] = static_cast<std::uint32_t>(
          std::unique(first, last, [](std::uint64_t a, std::uint64_t b) { return (a >> 32) == (b >> 32); }) -
          first);
    }
  });
  std::vector<std::size_t> out(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) out[i + 1] = out[i] + kept[i];
  std::vector<GraphEdge> edges = hugePageVector<GraphEdge>(out[n]);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 2048), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i)
      for (std::size_t e = 0; e < kept[i]; ++e) {
        const std::uint64_t s = slot[start[i] + e];
        edges[out[i] + e] = {ids[i], ids[s >> 32], std::sqrt(d2[s & 0xFFFFFFFFu])};
      }
  });
  return edges;
}

}  // namespace

std::vector<GraphEdge> knnEdgesFromTable(std::span<const std::uint32_t> table, std::size_t row,
                                         std::span<const float> d2, std::span<const AgentId> ids,
                                         bool directed) {
  if (table.size() != ids.size() * row || d2.size() != table.size())
    throw std::invalid_argument("knnEdgesFromTable: table, distances and ids differ in size");
  const bool ascending =
      std::adjacent_find(ids.begin(), ids.end(), [](AgentId a, AgentId b) { return !(a < b); }) == ids.end();
  if (!directed && ascending && row > 0 && table.size() < std::numeric_limits<std::uint32_t>::max())
    return undirectedByBuckets(table, row, d2, ids);
  std::vector<GraphEdge> edges = hugePageVector<GraphEdge>(table.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ids.size(), 4096), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i)
      for (std::size_t j = 0; j < row; ++j) {
        std::size_t t = i * row + j;
        AgentId a = ids[i], b = ids[table[t]];
        if (!directed && b < a) std::swap(a, b);
        edges[t] = {a, b, std::sqrt(d2[t])};
      }
  });
  if (!directed) {
    // A mutual pair was found from both ends, with the same distance (the squared differences
    // do not depend on the direction): keep it once.
    tbb::parallel_sort(edges.begin(), edges.end(), [](const GraphEdge& x, const GraphEdge& y) {
      return x.from != y.from ? x.from < y.from : x.to < y.to;
    });
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  }
  return edges;
}

std::vector<SpatialIndex::Neighbour> withinRadiusPeriodic(const SpatialIndex& index, const Vec3& p,
                                                          float radius, Vec3 period) {
  // The images of p that can reach into the box: a shift by -L, 0 or +L on each periodic axis
  // where p lies within the radius of the face it would cross.
  float shifts[3][3];
  int counts[3];
  for (int c = 0; c < 3; ++c) {
    counts[c] = 0;
    shifts[c][counts[c]++] = 0;
    if (period[c] > 0) {
      if (p[c] < radius) shifts[c][counts[c]++] = period[c];
      if (p[c] > period[c] - radius) shifts[c][counts[c]++] = -period[c];
    }
  }
  std::vector<SpatialIndex::Neighbour> out;
  for (int a = 0; a < counts[0]; ++a)
    for (int b = 0; b < counts[1]; ++b)
      for (int c = 0; c < counts[2]; ++c) {
        std::vector<SpatialIndex::Neighbour> found =
            index.withinRadius(Vec3(p.x + shifts[0][a], p.y + shifts[1][b], p.z + shifts[2][c]), radius);
        out.insert(out.end(), found.begin(), found.end());
      }
  // One point seen through two images (a box under 2 radii wide is refused, but corners can
  // still meet twice): keep the nearest.
  std::sort(out.begin(), out.end(), [](const SpatialIndex::Neighbour& x, const SpatialIndex::Neighbour& y) {
    return x.index != y.index ? x.index < y.index : x.distance2 < y.distance2;
  });
  out.erase(std::unique(out.begin(), out.end(),
                        [](const SpatialIndex::Neighbour& x, const SpatialIndex::Neighbour& y) {
                          return x.index == y.index;
                        }),
            out.end());
  return out;
}

namespace {
// Rows of edges computed in parallel (one per sender), concatenated and sorted by (from, to).
// A running total stops the rows as soon as they pass `maxEdges` (std::length_error), so a
// radius that takes in everyone is refused before the n^2 edges are allocated.
template <typename Row>
std::vector<GraphEdge> edgesByRow(std::size_t n, std::size_t maxEdges, Row&& row) {
  std::vector<std::vector<GraphEdge>> rows(n);
  std::atomic<std::size_t> total{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      row(i, rows[i]);
      const std::size_t sum = total.fetch_add(rows[i].size(), std::memory_order_relaxed) + rows[i].size();
      if (sum > maxEdges)
        throw std::length_error("more than " + std::to_string(maxEdges) + " edges (the limit), " +
                                std::to_string(sum) + " after " + std::to_string(i + 1) + " of " +
                                std::to_string(n) + " agents' rows");
    }
  });
  std::vector<GraphEdge> edges;
  for (auto& r : rows) edges.insert(edges.end(), r.begin(), r.end());
  std::sort(edges.begin(), edges.end(), [](const GraphEdge& x, const GraphEdge& y) {
    return x.from != y.from ? x.from < y.from : x.to < y.to;
  });
  return edges;
}
}  // namespace

std::vector<GraphEdge> buildRadiusEdges(const SpatialIndex& index, std::span<const AgentId> ids, float radius,
                                        Vec3 period, std::size_t maxEdges) {
  if (ids.size() != index.size())
    throw std::invalid_argument("buildRadiusEdges: index and ids differ in size");
  const std::vector<Vec3>& points = index.points();
  return edgesByRow(points.size(), maxEdges, [&](std::size_t i, std::vector<GraphEdge>& row) {
    for (const SpatialIndex::Neighbour& n : withinRadiusPeriodic(index, points[i], radius, period))
      if (ids[n.index] > ids[i]) row.push_back({ids[i], ids[n.index], std::sqrt(n.distance2)});
  });
}

std::vector<GraphEdge> buildKnnEdgesBetween(std::span<const Vec3> senders, std::span<const AgentId> senderIds,
                                            const SpatialIndex& receivers,
                                            std::span<const AgentId> receiverIds, std::size_t k) {
  if (senders.size() != senderIds.size() || receivers.size() != receiverIds.size())
    throw std::invalid_argument("buildKnnEdgesBetween: points and ids differ in size");
  return edgesByRow(senders.size(), std::numeric_limits<std::size_t>::max(),
                    [&](std::size_t i, std::vector<GraphEdge>& row) {
                      for (const SpatialIndex::Neighbour& n : receivers.kNearest(senders[i], k))
                        row.push_back({senderIds[i], receiverIds[n.index], std::sqrt(n.distance2)});
                    });
}

std::vector<GraphEdge> buildRadiusEdgesBetween(std::span<const Vec3> senders,
                                               std::span<const AgentId> senderIds,
                                               const SpatialIndex& receivers,
                                               std::span<const AgentId> receiverIds, float radius,
                                               Vec3 period, std::size_t maxEdges) {
  if (senders.size() != senderIds.size() || receivers.size() != receiverIds.size())
    throw std::invalid_argument("buildRadiusEdgesBetween: points and ids differ in size");
  return edgesByRow(senders.size(), maxEdges, [&](std::size_t i, std::vector<GraphEdge>& row) {
    for (const SpatialIndex::Neighbour& n : withinRadiusPeriodic(receivers, senders[i], radius, period))
      row.push_back({senderIds[i], receiverIds[n.index], std::sqrt(n.distance2)});
  });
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
