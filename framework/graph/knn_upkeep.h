#pragma once
// Incremental upkeep of a k-nearest-neighbour table over points that move a little between
// calls, exact: every update gives the table SpatialIndex::kNearestOfEach would give over a
// fresh index of the same points (rows ordered by distance, then id).
//
// At a rebuild it keeps, per point, its m > k nearest others (the candidates) and the distance
// of the m-th, R; the positions then are the reference. At an update, with d_i how far point i
// moved from its reference and D the largest d, any point that is not a candidate of i is now
// at least R_i - d_i - D away from i. So if the k-th nearest candidate (at the current
// positions) is nearer than that, the k nearest candidates are the k nearest points: the row is
// verified from m distances. Otherwise the row is recomputed from a radius query of the
// reference index (every point now within the k-th candidate's distance was within that plus
// D of i's current position at the reference time). When more than a tenth of the rows needed
// that, the reference is renewed (a rebuild). Any change of the ids is a rebuild.

#include <cstdint>
#include <span>
#include <vector>

#include "framework/core/agent_id.h"
#include "framework/graph/spatial_index.h"
#include "framework/model/value_type.h"

namespace framework {

class KnnUpkeep {
 public:
  struct Counts {
    std::size_t rebuilds = 0, updates = 0;
    std::size_t verified = 0, requeried = 0;  // rows, over all updates
  };

  // k neighbours per point, `extra` more candidates kept (0: max(4, k)).
  explicit KnnUpkeep(std::size_t k, std::size_t extra = 0);

  // The table for the current points: row i holds rowLength() indices of i's nearest others,
  // and distances2() their squared distances. Parallel with TBB (in the caller's arena); the
  // result does not depend on the threads.
  // Non-finite points are refused (requireFinitePositions, naming `what`).
  void update(std::span<const Vec3> points, std::span<const AgentId> ids,
              std::string_view what = "kNN upkeep");
  void reset() { ids_.clear(); }  // the next update rebuilds

  const std::vector<std::uint32_t>& table() const { return table_; }
  const std::vector<float>& distances2() const { return d2_; }
  std::size_t rowLength() const { return row_; }
  const Counts& counts() const { return counts_; }

 private:
  void rebuild(std::span<const Vec3> points, std::span<const AgentId> ids, std::string_view what);

  std::size_t k_, m_;
  std::vector<AgentId> ids_;
  std::vector<Vec3> reference_;
  SpatialIndex index_;                     // over the reference positions
  std::vector<std::uint32_t> candidates_;  // per point, mRow_ nearest others at the reference
  std::vector<double> bound_;              // per point: distance of its farthest candidate
  std::size_t mRow_ = 0, row_ = 0;
  std::vector<std::uint32_t> table_;
  std::vector<float> d2_;
  Counts counts_;
};

}  // namespace framework
