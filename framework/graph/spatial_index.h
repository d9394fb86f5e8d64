#pragma once
// Spatial queries over agent positions: k nearest and within radius, through an exact kd-tree
// (kd_tree.h). Results are indices into the point set, ordered by distance and then by agent id,
// so equal distances never make the membership or the order depend on the tree's layout.
// Queries are const and thread-safe; build once, query from many threads.

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "framework/core/agent_id.h"
#include "framework/graph/kd_tree.h"
#include "framework/model/value_type.h"

namespace framework {

// Throws std::invalid_argument when a point has a NaN or infinite coordinate, naming `what`
// (e.g. "agent 'Bird', variable 'position'"), the agent id and the point: a kd-tree over such
// points answers queries with fewer neighbours than asked (no distance to NaN is ever smaller).
void requireFinitePositions(std::span<const Vec3> points, std::span<const AgentId> ids,
                            std::string_view what);

// The indices of `points` in Morton (Z-curve) order over their bounding box (10 bits per axis,
// ties by index): points near each other in space come out near each other in the order, so a
// table stored in it keeps neighbours in the same cache lines. No random numbers.
std::vector<std::uint32_t> mortonOrder(std::span<const Vec3> points);

class SpatialIndex {
 public:
  using Neighbour = KdNeighbour;

  SpatialIndex();
  ~SpatialIndex();
  SpatialIndex(SpatialIndex&&) noexcept;
  SpatialIndex& operator=(SpatialIndex&&) noexcept;

  // Copies the points; ids[i] is the id of point i (for tie-breaking), ids.size() == points.size().
  // Non-finite points are refused (requireFinitePositions, naming `what`).
  void build(std::span<const Vec3> points, std::span<const AgentId> ids,
             std::string_view what = "spatial index");
  std::size_t size() const { return points_.size(); }
  // Memory held: the copied points and ids, the tree's nodes and the leaf-ordered copy of the
  // points it keeps.
  std::size_t bytes() const;
  const std::vector<Vec3>& points() const { return points_; }

  // The min(k, size()) points nearest to q (q itself included when it is a point).
  std::vector<Neighbour> kNearest(const Vec3& q, std::size_t k) const;
  // The same into `out` (cleared first), which keeps its capacity: no allocation per query once
  // it has grown, for callers that ask millions of times (ALA's shadow oracle, per shadow ray).
  void kNearest(const Vec3& q, std::size_t k, std::vector<Neighbour>& out) const;
  // Every point with distance <= radius from q.
  std::vector<Neighbour> withinRadius(const Vec3& q, float radius) const;
  // For every indexed point, its k nearest other points (itself excluded), ordered as above:
  // a row-major table of size() rows of rowLength = min(k, size() - 1) indices. Parallel over
  // points with TBB (in the caller's task arena); the result does not depend on the threads.
  std::vector<std::uint32_t> kNearestOfEach(std::size_t k, std::size_t& rowLength,
                                            std::vector<float>* distances2 = nullptr) const;

 private:
  struct Impl;
  // Equal distances are ordered by agent id.
  auto byId() const {
    return [this](std::uint32_t i) { return ids_[i]; };
  }
  std::vector<Vec3> points_;
  std::vector<AgentId> ids_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace framework
