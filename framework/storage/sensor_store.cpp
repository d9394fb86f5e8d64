#include "framework/storage/sensor_store.h"

#include <algorithm>
#include <stdexcept>

namespace framework {

void SensorStore::appendAgents(std::size_t count) { offsets_.insert(offsets_.end(), count, offsets_.back()); }

void SensorStore::add(std::uint32_t agent, std::uint16_t kind, Vec3 position, float value) {
  if (agent >= agentCount()) throw std::out_of_range("SensorStore::add: no such agent");
  for (std::size_t a = agent + 1; a < agentCount(); ++a)
    if (count(a) != 0) throw std::logic_error("SensorStore::add: later agents already carry sensors");
  kinds_.push_back(kind);
  owners_.push_back(agent);
  positions_.push_back(position);
  values_.push_back(value);
  for (std::size_t a = agent + 1; a < offsets_.size(); ++a) ++offsets_[a];
}

void SensorStore::update(std::vector<SensorEdit> edits, const std::vector<std::uint32_t>* survivors,
                         std::size_t born) {
  if (edits.empty() && !survivors) {
    appendAgents(born);
    return;
  }
  std::sort(edits.begin(), edits.end(), [](const SensorEdit& a, const SensorEdit& b) {
    return a.agent != b.agent ? a.agent < b.agent : a.sequence < b.sequence;
  });
  std::size_t oldAgents = agentCount();
  std::vector<std::uint16_t> kinds;
  std::vector<std::uint32_t> owners;
  std::vector<Vec3> positions;
  std::vector<float> values;
  std::vector<std::uint32_t> offsets{0};
  kinds.reserve(kinds_.size());
  owners.reserve(kinds_.size());
  positions.reserve(kinds_.size());
  values.reserve(kinds_.size());
  offsets.reserve((survivors ? survivors->size() : oldAgents) + born + 1);

  std::size_t e = 0, s = 0;
  for (std::uint32_t a = 0; a < oldAgents; ++a) {
    bool keep = !survivors || (s < survivors->size() && (*survivors)[s] == a);
    if (survivors && keep) ++s;
    std::size_t first = kinds.size();
    std::uint32_t owner = static_cast<std::uint32_t>(offsets.size() - 1);
    if (keep)
      for (std::uint32_t j = begin(a); j < end(a); ++j) {
        kinds.push_back(kinds_[j]);
        owners.push_back(owner);
        positions.push_back(positions_[j]);
        values.push_back(values_[j]);
      }
    for (; e < edits.size() && edits[e].agent == a; ++e) {
      if (!keep) continue;  // a dead agent's edits die with it
      const SensorEdit& ed = edits[e];
      if (!ed.clear) {
        kinds.push_back(ed.kind);
        owners.push_back(owner);
        positions.push_back(ed.position);
        values.push_back(ed.value);
        continue;
      }
      std::size_t w = first;
      for (std::size_t r = first; r < kinds.size(); ++r)
        if (!(ed.kind == SensorEdit::kAllKinds || kinds[r] == ed.kind)) {
          kinds[w] = kinds[r];
          positions[w] = positions[r];
          values[w] = values[r];
          ++w;
        }
      kinds.resize(w);
      owners.resize(w);
      positions.resize(w);
      values.resize(w);
    }
    if (keep) offsets.push_back(static_cast<std::uint32_t>(kinds.size()));
  }
  kinds_ = std::move(kinds);
  owners_ = std::move(owners);
  positions_ = std::move(positions);
  values_ = std::move(values);
  offsets_ = std::move(offsets);
  appendAgents(born);
}

}  // namespace framework
