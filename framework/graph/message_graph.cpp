#include "framework/graph/message_graph.h"
#include "framework/core/huge_pages.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <stdexcept>

namespace framework {

MessageGraph::MessageGraph(const MessageGraphDescription& description) : description_(&description) {}

void MessageGraph::normalise() const {
  if (sorted_) return;
  auto byTarget = [](const GraphEdge& a, const GraphEdge& b) { return a.to < b.to; };
  if (std::is_sorted(edges_.begin(), edges_.end(),
                     [](const GraphEdge& a, const GraphEdge& b) { return a.from < b.from; })) {
    // Sources already in order (a kNN table's edges, row by row): each run of one source sorted
    // by target is what a stable sort of the whole list by (source, target) gives. The runs are
    // shared out by where they start.
    const std::size_t n = edges_.size();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1 << 16), [&](const auto& range) {
      std::size_t i = range.begin();
      while (i > 0 && i < n && edges_[i].from == edges_[i - 1].from) ++i;
      while (i < range.end()) {
        std::size_t end = i + 1;
        while (end < n && edges_[end].from == edges_[i].from) ++end;
        // Short runs (a row of k) by a stable insertion sort: std::stable_sort would allocate a
        // buffer per run.
        if (end - i > 32)
          std::stable_sort(edges_.begin() + static_cast<std::ptrdiff_t>(i),
                           edges_.begin() + static_cast<std::ptrdiff_t>(end), byTarget);
        else
          for (std::size_t a = i + 1; a < end; ++a)
            for (std::size_t b = a; b > i && byTarget(edges_[b], edges_[b - 1]); --b)
              std::swap(edges_[b], edges_[b - 1]);
        i = end;
      }
    });
  } else {
    std::stable_sort(edges_.begin(), edges_.end(), [](const GraphEdge& a, const GraphEdge& b) {
      return a.from != b.from ? a.from < b.from : a.to < b.to;
    });
  }
  edges_.erase(std::unique(edges_.begin(), edges_.end()), edges_.end());
  sorted_ = true;
}

void MessageGraph::setEdges(std::vector<GraphEdge> edges) {
  // addEdge's checks and orientation, over the list in place.
  bool sorted = true;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    GraphEdge& e = edges[i];
    if (e.from == e.to || !e.from.valid() || !e.to.valid()) {
      // The edges before it are kept, as adding them one by one would; addEdge reports it.
      const GraphEdge bad = e;
      edges.resize(i);
      edges_ = std::move(edges);
      sorted_ = sorted;
      dirty_ = true;
      addEdge(bad.from, bad.to, bad.weight);
    }
    if (!directed() && e.to < e.from) std::swap(e.from, e.to);
    if (i > 0 && sorted) {
      const GraphEdge& last = edges[i - 1];
      sorted = last.from < e.from || (last.from == e.from && last.to < e.to);
    }
  }
  edges_ = std::move(edges);
  sorted_ = sorted;
  dirty_ = true;
}

void MessageGraph::addEdge(AgentId from, AgentId to, float weight) {
  if (from == to)
    throw std::invalid_argument("message graph '" + name() + "': self loop on agent " + from.toString());
  if (!from.valid() || !to.valid())
    throw std::invalid_argument("message graph '" + name() + "': edge with an invalid id");
  if (!directed() && to < from) std::swap(from, to);
  if (!edges_.empty() && sorted_) {
    const GraphEdge& last = edges_.back();
    sorted_ = last.from < from || (last.from == from && last.to < to);
  }
  edges_.push_back({from, to, weight});
  dirty_ = true;
}

void MessageGraph::clear() {
  edges_.clear();
  sorted_ = true;
  dirty_ = true;
}

const std::vector<GraphEdge>& MessageGraph::edges() const {
  normalise();
  return edges_;
}

namespace {
// The index of `id` in ascending `ids`, or -1. When the ids are also consecutive (no deaths
// yet) it is a subtraction, otherwise a binary search.
struct IdIndex {
  std::span<const AgentId> ids;
  bool dense = !ids.empty() && ids.back().value() - ids.front().value() + 1 == ids.size();
  std::int64_t operator()(AgentId id) const {
    if (dense) {
      if (id < ids.front() || ids.back() < id) return -1;
      return static_cast<std::int64_t>(id.value() - ids.front().value());
    }
    auto it = std::lower_bound(ids.begin(), ids.end(), id);
    return it != ids.end() && *it == id ? it - ids.begin() : -1;
  }
};
}  // namespace

void MessageGraph::bind(std::span<const AgentId> ids) { bindVertices(ids, ids, false); }

void MessageGraph::bind(std::span<const AgentId> senderIds, std::span<const AgentId> receiverIds) {
  if (!description_->betweenTypes())
    throw std::logic_error("message graph '" + name() +
                           "' connects one agent type: bind it to one population");
  bindVertices(senderIds, receiverIds, true);
}

void MessageGraph::bindVertices(std::span<const AgentId> senderIds, std::span<const AgentId> receiverIds,
                                bool between) {
  normalise();
  const IdIndex senderOf{senderIds}, receiverOf{receiverIds};
  const std::uint32_t base = between ? static_cast<std::uint32_t>(senderIds.size()) : 0;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  std::vector<EdgeWeight> weights;
  reserveHugePages(pairs, edges_.size() * (directed() ? 1 : 2));
  reserveHugePages(weights, pairs.capacity());
  std::size_t kept = 0;
  for (const GraphEdge& e : edges_) {
    std::int64_t u = senderOf(e.from), v = receiverOf(e.to);
    if (u < 0 || v < 0) continue;
    edges_[kept++] = e;
    pairs.emplace_back(static_cast<std::uint32_t>(u), base + static_cast<std::uint32_t>(v));
    weights.push_back({e.weight});
    if (!directed()) {
      pairs.emplace_back(static_cast<std::uint32_t>(v), static_cast<std::uint32_t>(u));
      weights.push_back({e.weight});
    }
  }
  edges_.resize(kept);
  // The unsorted constructor is a stable counting sort by source, so out-edges keep ascending
  // targets and in-edges (built by transposing) ascending sources: the inbox order.
  boundIds_.assign(senderIds.begin(), senderIds.end());
  if (between) boundIds_.insert(boundIds_.end(), receiverIds.begin(), receiverIds.end());
  csr_ = Csr(boost::edges_are_unsorted_multi_pass, pairs.begin(), pairs.end(), weights.begin(),
             static_cast<std::uint32_t>(boundIds_.size()));
  senderCount_ = senderIds.size();
  receiverBase_ = base;
  dirty_ = false;
}

std::size_t MessageGraph::bytes() const {
  // The CSR's edge property vectors are sized exactly to the edge count when it is built
  // (their capacity is not reachable through Boost's interface).
  const auto& fwd = csr_.m_forward;
  const auto& bwd = csr_.m_backward;
  return edges_.capacity() * sizeof(GraphEdge) + boundIds_.capacity() * sizeof(AgentId) +
         (fwd.m_rowstart.capacity() + fwd.m_column.capacity()) * sizeof(std::uint32_t) +
         fwd.m_column.size() * sizeof(EdgeWeight) +
         (bwd.m_rowstart.capacity() + bwd.m_column.capacity()) * sizeof(std::uint32_t) +
         bwd.m_column.size() * sizeof(std::uint32_t);
}

std::vector<AgentId> MessageGraph::sendersTo(AgentId id) const {
  std::vector<AgentId> out;
  std::int64_t r = IdIndex{std::span<const AgentId>(boundIds_).subspan(receiverBase_)}(id);
  if (r < 0) return out;
  auto v = receiverBase_ + static_cast<std::uint32_t>(r);
  for (auto [e, end] = boost::in_edges(v, csr_); e != end; ++e)
    out.push_back(boundIds_[boost::source(*e, csr_)]);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<AgentId> MessageGraph::receiversOf(AgentId id) const {
  std::vector<AgentId> out;
  std::int64_t s = IdIndex{std::span<const AgentId>(boundIds_).first(senderCount_)}(id);
  if (s < 0) return out;
  auto u = static_cast<std::uint32_t>(s);
  for (auto [e, end] = boost::out_edges(u, csr_); e != end; ++e)
    out.push_back(boundIds_[boost::target(*e, csr_)]);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace framework
