#pragma once
// Sensors of one agent type in flat arrays (kind, owner, position, value), grouped by owner in
// compressed-sparse-row form: the sensors of agent i are [offset(i), offset(i + 1)). So a
// million agents with dozens of sensors each cost a few flat arrays, not millions of vectors.

#include <cstdint>
#include <span>
#include <vector>

#include "framework/model/value_type.h"

namespace framework {

// One change requested during a step, applied at its end. Per agent, edits apply in `sequence`
// order: an addition appends a sensor, a clear removes the agent's sensors of `kind` (or all of
// them when kind is kAllKinds) that exist at that point.
struct SensorEdit {
  static constexpr std::uint16_t kAllKinds = 0xFFFF;
  std::uint32_t agent;
  std::uint64_t sequence;  // (behaviour rank << 32) | edits so far in the call
  bool clear;
  std::uint16_t kind;
  Vec3 position;
  float value;
};

class SensorStore {
 public:
  std::size_t agentCount() const { return offsets_.size() - 1; }
  std::size_t size() const { return kinds_.size(); }
  std::uint32_t begin(std::size_t agent) const { return offsets_[agent]; }
  std::uint32_t end(std::size_t agent) const { return offsets_[agent + 1]; }
  std::size_t count(std::size_t agent) const { return offsets_[agent + 1] - offsets_[agent]; }

  std::span<const std::uint16_t> kinds() const { return kinds_; }
  std::span<const std::uint32_t> owners() const { return owners_; }
  std::span<const Vec3> positions() const { return positions_; }
  std::span<const float> values() const { return values_; }
  std::span<float> values() { return values_; }  // in place: each agent writes its own range
  std::span<const std::uint32_t> offsets() const { return offsets_; }

  void appendAgents(std::size_t count);  // new agents carry no sensors
  // Applies edits (any order; sorted here by agent then sequence), drops the sensors of agents
  // not in `survivors` (old indices, ascending) and renumbers owners; then appends `born` agents.
  void update(std::vector<SensorEdit> edits, const std::vector<std::uint32_t>* survivors, std::size_t born);
  // Direct addition outside a step (initial set-up); agent must be the last agent or later
  // agents must carry no sensors yet.
  void add(std::uint32_t agent, std::uint16_t kind, Vec3 position, float value);

 private:
  std::vector<std::uint16_t> kinds_;
  std::vector<std::uint32_t> owners_;
  std::vector<Vec3> positions_;
  std::vector<float> values_;
  std::vector<std::uint32_t> offsets_{0};
};

}  // namespace framework
