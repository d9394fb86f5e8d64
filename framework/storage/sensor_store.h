#pragma once
// Sensors of one agent type. Per sensor, flat arrays (kind, owner, position, and the slot of
// its record in its kind's table); per kind, one flat table of fixed-size records holding the
// kind's declared fields (RecordLayout). Sensors are grouped by owner in compressed-sparse-row
// form: the sensors of agent i are [offset(i), offset(i + 1)). So a million agents with dozens
// of typed sensors each cost a few flat arrays, not millions of vectors, and a field is read
// or written in O(1) through a SensorField handle.

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/core/byte_stream.h"
#include "framework/model/agent_description.h"
#include "framework/storage/record_layout.h"

namespace framework {

// A typed handle to one field of one sensor kind: resolved once (BehaviourSetup::field, or
// SensorStore::field between steps), then used per sensor.
template <typename T>
struct SensorField {
  std::uint16_t kind = 0;
  std::uint32_t offset = 0;  // in the kind's record
  bool writable = false;
};

// One change requested during a step, applied at its end. Per agent, edits apply in `sequence`
// order: an addition appends a sensor whose fields are the record at `record`; a clear removes
// the agent's sensors of `kind` (or all of them when kind is kAllKinds) that exist at that point.
struct SensorEdit {
  static constexpr std::uint16_t kAllKinds = 0xFFFF;
  std::uint32_t agent;
  std::uint64_t sequence;  // (behaviour rank << 32) | edits so far in the call
  bool clear;
  std::uint16_t kind;
  Vec3 position;
  std::size_t recordOffset = 0;       // in the buffer of the thread that made the edit
  const std::byte* record = nullptr;  // set when the buffers are merged (additions only)
};

// Fills the fields of a sensor being added (the others keep their defaults); valid until the
// next sensor is added to the same buffer.
class SensorWriter {
 public:
  SensorWriter(std::vector<std::byte>* buffer, std::size_t offset, std::uint16_t kind)
      : buffer_(buffer), offset_(offset), kind_(kind) {}
  template <typename T>
  SensorWriter& set(SensorField<T> f, T value) {
    if (f.kind != kind_) throw std::logic_error("SensorWriter: a field of another sensor kind");
    storeField(buffer_->data() + offset_ + f.offset, value);
    return *this;
  }

 private:
  std::vector<std::byte>* buffer_;
  std::size_t offset_;
  std::uint16_t kind_;
};

class SensorStore {
 public:
  SensorStore() = default;
  explicit SensorStore(const std::vector<SensorKindDescription>& kinds);

  std::size_t agentCount() const { return offsets_.size() - 1; }
  std::size_t size() const { return kinds_.size(); }
  std::uint32_t begin(std::size_t agent) const { return offsets_[agent]; }
  std::uint32_t end(std::size_t agent) const { return offsets_[agent + 1]; }
  std::size_t count(std::size_t agent) const { return offsets_[agent + 1] - offsets_[agent]; }

  std::span<const std::uint16_t> kinds() const { return kinds_; }
  std::span<const std::uint32_t> owners() const { return owners_; }
  std::span<const Vec3> positions() const { return positions_; }
  std::span<const std::uint32_t> offsets() const { return offsets_; }

  // The kinds' record layouts (index = kind index of the agent type's declaration).
  std::size_t kindCount() const { return tables_.size(); }
  const RecordLayout& layout(std::uint16_t kind) const { return tables_.at(kind).layout; }
  std::size_t sizeOfKind(std::uint16_t kind) const {
    return tables_.at(kind).records.size() / tables_[kind].layout.recordSize();
  }

  // A field handle for readers of results between steps (writable). Throws std::out_of_range
  // for an unknown kind or field and std::invalid_argument for another type, naming them.
  template <typename T>
  SensorField<T> field(const std::string& kind, const std::string& name) const {
    std::uint16_t k = kindIndex(kind);
    return {k, tables_[k].layout.template offsetOf<T>(name), true};
  }
  std::uint16_t kindIndex(const std::string& kind) const;  // throws std::out_of_range
  // A kind's record table (sizeOfKind(kind) records of layout(kind).recordSize() bytes) and each
  // sensor's slot in its kind's table: for readers of every sensor of a kind at once (the Python
  // module's NumPy views of a field). Writing a record writes its sensor's fields.
  std::span<std::byte> records(std::uint16_t kind) { return tables_.at(kind).records; }
  std::span<const std::uint32_t> slots() const { return slots_; }

  // O(1): one load of the slot, one of the field. The kind is checked, because a field of
  // another kind would read another record's bytes.
  template <typename T>
  T get(SensorField<T> f, std::uint32_t sensor) const {
    return loadField<T>(recordOf(f.kind, sensor) + f.offset);
  }
  template <typename T>
  void set(SensorField<T> f, std::uint32_t sensor, T value) {
    storeField(recordOf(f.kind, sensor) + f.offset, value);
  }
  Value get(std::uint32_t sensor, std::size_t field) const;  // any field, by index (exports)

  void appendAgents(std::size_t count);  // new agents carry no sensors
  // Applies edits (any order; sorted here by agent then sequence), drops the sensors of agents
  // not in `survivors` (old indices, ascending) and renumbers owners; then appends `born` agents.
  void update(std::vector<SensorEdit> edits, const std::vector<std::uint32_t>* survivors, std::size_t born);
  // Direct addition outside a step (initial set-up), fields at their defaults until set through
  // the writer; agent must be the last agent or later agents must carry no sensors yet.
  SensorWriter add(std::uint32_t agent, std::uint16_t kind, Vec3 position);

  // Bytes allocated by the store's containers (capacities, not sizes: what the process holds):
  // the four per-sensor arrays, the offsets and every kind's record table.
  std::size_t bytes() const;

  // The whole store as bytes, and back (a checkpoint; the kinds must be the same).
  void saveState(ByteWriter& out) const;
  void loadState(ByteReader& in);

  // The sensors of agents [first, last) as bytes (their kinds, positions and records, agent by
  // agent), and back: loadRange appends them to agents [first, last) of this store, whose agents
  // from `first` on must carry no sensors yet (as add() requires). Stores deployed apart, each
  // over a range of the agents, are joined by clear() and then loadRange of every range in
  // agent order: the same sensors, in the same order, as one store deployed over all agents.
  void saveRange(ByteWriter& out, std::size_t first, std::size_t last) const;
  void loadRange(ByteReader& in);
  // Removes every sensor; the agents stay (carrying none).
  void clear();

 private:
  struct KindTable {
    std::string name;
    RecordLayout layout;
    std::vector<std::byte> records;
  };
  const std::byte* recordOf(std::uint16_t kind, std::uint32_t sensor) const {
    if (kinds_[sensor] != kind) failKind(kind, sensor);
    const KindTable& t = tables_[kind];
    return t.records.data() + std::size_t{slots_[sensor]} * t.layout.recordSize();
  }
  std::byte* recordOf(std::uint16_t kind, std::uint32_t sensor) {
    if (kinds_[sensor] != kind) failKind(kind, sensor);
    KindTable& t = tables_[kind];
    return t.records.data() + std::size_t{slots_[sensor]} * t.layout.recordSize();
  }
  [[noreturn]] void failKind(std::uint16_t kind, std::uint32_t sensor) const;

  std::vector<std::uint16_t> kinds_;
  std::vector<std::uint32_t> owners_;
  std::vector<Vec3> positions_;
  std::vector<std::uint32_t> slots_;  // record index within its kind's table
  std::vector<std::uint32_t> offsets_{0};
  std::vector<KindTable> tables_;
};

}  // namespace framework
