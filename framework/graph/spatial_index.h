#pragma once
// Spatial queries over agent positions or agent state of any dimension: k nearest and within
// radius. Two kinds of index:
//   exact  the project's kd-tree (kd_tree.h), 3-D or any dimension: the true k nearest, equal
//          distances ordered by agent id, so neither membership nor order depends on the tree
//   flann  FLANN's randomized kd-trees (flann_trees.h): approximate k nearest, with the number
//          of leaves a query checks calibrated at build time so that a sample of queries finds
//          at least the declared share (precision) of the true k nearest; random choices drawn
//          from the given seed, so the same seed gives the same answers for any thread count
// Results are indices into the point set, ordered by distance and then by agent id (the flann
// index's distances recomputed as the exact one computes them). Queries are const and
// thread-safe; build once, query from many threads.

#include <cstdint>
#include <limits>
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

class FlannTrees;

enum class SpatialIndexKind { Exact, Flann };
std::string_view spatialIndexName(SpatialIndexKind kind);  // "exact", "flann"

struct SpatialIndexOptions {
  SpatialIndexKind kind = SpatialIndexKind::Exact;
  // flann: the share of the true k nearest a query is to find, in (0, 1], for queries of k
  // neighbours besides the point itself (kNearestOfEach(k)); and the seed of its random trees
  // and of the sample its checks are calibrated on.
  double precision = 0.9;
  std::size_t k = 8;
  std::uint64_t seed = 0;
};

// n points of `dimensions` floats each, row-major (n = coordinates.size() / dimensions).
struct PointRows {
  std::span<const float> coordinates;
  std::size_t dimensions = 3;
  std::size_t size() const { return dimensions ? coordinates.size() / dimensions : 0; }
};

// As requireFinitePositions, for rows of any dimension: every coordinate finite and within
// +-1e18 * sqrt(3 / dimensions), so that squared distances fit a float.
void requireFiniteRows(PointRows rows, std::span<const AgentId> ids, std::string_view what);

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
  void build(std::span<const Vec3> points, std::span<const AgentId> ids, std::string_view what,
             const SpatialIndexOptions& options);
  // Points of any dimension (1 to 1000), e.g. 16 float variables of agent state; 3-D rows
  // give the same index as the Vec3 build. Non-finite rows are refused (requireFiniteRows).
  void build(PointRows rows, std::span<const AgentId> ids, std::string_view what,
             const SpatialIndexOptions& options = {});
  std::size_t size() const { return ids_.size(); }
  std::size_t dimensions() const { return dims_; }
  SpatialIndexKind kind() const { return kind_; }
  // flann: the leaves a query checks, as calibrated, and the recall measured on the calibration
  // sample with them (0 and 1 for the exact index).
  int flannChecks() const;
  double calibratedRecall() const { return recall_; }
  // Memory held: the copied points and ids, and the tree's nodes and its own copy of the
  // points (or FLANN's trees).
  std::size_t bytes() const;
  // The points of a 3-D index (empty for other dimensions); row(i): point i's coordinates.
  const std::vector<Vec3>& points() const { return points_; }
  const float* row(std::size_t i) const { return dims_ == 3 ? &points_[i].x : &coords_[i * dims_]; }

  // The min(k, size()) points nearest to q (q itself included when it is a point); q has
  // dimensions() coordinates.
  std::vector<Neighbour> kNearest(const Vec3& q, std::size_t k) const;
  // The same into `out` (cleared first), which keeps its capacity: no allocation per query once
  // it has grown, for callers that ask millions of times (ALA's shadow oracle, per shadow ray).
  void kNearest(const Vec3& q, std::size_t k, std::vector<Neighbour>& out) const;
  void kNearest(const float* q, std::size_t k, std::vector<Neighbour>& out) const;
  // Every point with distance <= radius from q (the exact index only: std::logic_error for flann).
  std::vector<Neighbour> withinRadius(const Vec3& q, float radius) const;
  std::vector<Neighbour> withinRadius(const float* q, float radius) const;
  // For every indexed point, its k nearest other points (itself excluded), ordered as above:
  // a row-major table of size() rows of rowLength = min(k, size() - 1) indices. Parallel over
  // points with TBB (in the caller's task arena); the result does not depend on the threads.
  // With the flann index, each row holds the approximate nearest others, in the same order.
  std::vector<std::uint32_t> kNearestOfEach(std::size_t k, std::size_t& rowLength,
                                            std::vector<float>* distances2 = nullptr) const;

 private:
  struct Impl;
  // Equal distances are ordered by agent id.
  auto byId() const {
    return [this](std::uint32_t i) { return ids_[i]; };
  }
  void buildIndex(const SpatialIndexOptions& options);
  void calibrate(const SpatialIndexOptions& options);
  double recallOf(std::span<const std::uint32_t> sample, std::span<const std::uint32_t> exact,
                  std::size_t k) const;
  // The row of point i among its `want` nearest (with itself), without i: rowLength entries.
  void rowOf(std::size_t i, std::size_t want, std::size_t rowLength, std::vector<Neighbour>& found,
             std::vector<Neighbour>& row) const;
  // The same row from `found`, the nearest of point i (with itself when the search found it).
  static void rowFrom(std::size_t i, const std::vector<Neighbour>& found, std::size_t rowLength,
                      std::vector<Neighbour>& row);

  std::size_t dims_ = 3;
  SpatialIndexKind kind_ = SpatialIndexKind::Exact;
  double recall_ = 1;
  std::vector<Vec3> points_;   // a 3-D index
  std::vector<float> coords_;  // any other dimension, row-major
  std::vector<AgentId> ids_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace framework
