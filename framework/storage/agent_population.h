#pragma once
// The agents of one type, stored as structure of arrays: one contiguous vector per variable,
// plus the ids and the sensors (SensorStore). Agents are kept in increasing id order (initial
// agents and births are appended with fresh, larger ids; deaths compact stably), so the index
// order is the id order, lookups by id are binary searches, and every loop over a population
// visits agents in the same order whatever the thread count.

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "framework/core/agent_id.h"
#include "framework/model/agent_description.h"
#include "framework/storage/sensor_store.h"

namespace framework {

static_assert(sizeof(Vec3) == 3 * sizeof(float), "Vec3 columns are viewed as float triples");

class AgentPopulation {
 public:
  using ColumnData = std::variant<std::vector<float>, std::vector<double>, std::vector<std::int32_t>,
                                  std::vector<std::int64_t>, std::vector<std::uint8_t>, std::vector<Vec3>>;

  explicit AgentPopulation(const AgentDescription& description);

  const AgentDescription& description() const { return *description_; }
  const std::string& typeName() const { return description_->name(); }
  std::size_t size() const { return ids_.size(); }
  std::span<const AgentId> ids() const { return ids_; }
  AgentId id(std::size_t index) const { return ids_[index]; }
  std::optional<std::size_t> indexOf(AgentId id) const;  // binary search

  // Typed column views; T must match the declared type (bool columns as bool or uint8_t).
  template <typename T>
  std::span<StorageOf<T>> column(const std::string& name) {
    return column<T>(requireVariable(name));
  }
  template <typename T>
  std::span<const StorageOf<T>> column(const std::string& name) const {
    return const_cast<AgentPopulation*>(this)->column<T>(requireVariable(name));
  }
  template <typename T>
  std::span<StorageOf<T>> column(int variable) {
    checkType<T>(variable);
    auto& v = std::get<std::vector<StorageOf<T>>>(columns_[variable]);
    return {v.data(), v.size()};
  }
  template <typename T>
  std::span<const StorageOf<T>> column(int variable) const {
    return const_cast<AgentPopulation*>(this)->column<T>(variable);
  }
  void* columnData(int variable);  // untyped base pointer (the scheduler's fast path)

  Value get(std::size_t index, int variable) const;
  void set(std::size_t index, int variable, const Value& value);  // value of the declared type

  SensorStore& sensors() { return sensors_; }
  const SensorStore& sensors() const { return sensors_; }

  // Bytes allocated for the ids and the variable columns (capacities); sensors().bytes() for
  // the sensors, bytes() for both.
  std::size_t variableBytes() const;
  std::size_t bytes() const { return variableBytes() + sensors_.bytes(); }

  // Appends an agent with default values; ids must increase. Returns its index.
  std::size_t append(AgentId id);
  void reserve(std::size_t count);
  // Keeps the agents at the given old indices (ascending), in order.
  void compact(const std::vector<std::uint32_t>& survivors);

  int requireVariable(const std::string& name) const;  // index, or std::out_of_range

  // The agents [first, last) as bytes (their ids, every variable and their sensors), and back:
  // loadRange overwrites the variables of the same agents (the ids must match) and appends their
  // sensors (SensorStore::loadRange). Populations whose step ran apart, each over a range of the
  // agents (Simulation::stepSlice), are joined this way.
  void saveRange(ByteWriter& out, std::size_t first, std::size_t last) const;
  void loadRange(ByteReader& in);

 private:
  template <typename T>
  void checkType(int variable) const {
    if (variable < 0 || static_cast<std::size_t>(variable) >= columns_.size())
      throw std::out_of_range("agent '" + typeName() + "': no variable #" + std::to_string(variable));
    if (!accessibleAs<T>(description_->variables()[variable].type))
      throw std::invalid_argument("agent '" + typeName() + "': variable '" +
                                  description_->variables()[variable].name + "' is " +
                                  std::string(framework::typeName(description_->variables()[variable].type)) +
                                  ", not " + std::string(framework::typeName(ValueTypeOf<T>::value)));
  }

  const AgentDescription* description_;
  std::vector<AgentId> ids_;
  std::vector<ColumnData> columns_;
  SensorStore sensors_;
};

}  // namespace framework
