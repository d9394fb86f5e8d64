#include "framework/storage/agent_population.h"

#include <algorithm>

namespace framework {

namespace {
AgentPopulation::ColumnData makeColumn(ValueType t) {
  switch (t) {
    case ValueType::Float:
      return std::vector<float>();
    case ValueType::Double:
      return std::vector<double>();
    case ValueType::Int32:
      return std::vector<std::int32_t>();
    case ValueType::Int64:
      return std::vector<std::int64_t>();
    case ValueType::UInt8:
    case ValueType::Bool:
      return std::vector<std::uint8_t>();
    case ValueType::Vec3:
      return std::vector<Vec3>();
  }
  return std::vector<float>();
}
}  // namespace

AgentPopulation::AgentPopulation(const AgentDescription& description)
    : description_(&description), sensors_(description.sensorKinds()) {
  for (const auto& v : description.variables()) columns_.push_back(makeColumn(v.type));
}

std::optional<std::size_t> AgentPopulation::indexOf(AgentId id) const {
  auto it = std::lower_bound(ids_.begin(), ids_.end(), id);
  if (it == ids_.end() || *it != id) return std::nullopt;
  return static_cast<std::size_t>(it - ids_.begin());
}

int AgentPopulation::requireVariable(const std::string& name) const {
  int i = description_->variableIndex(name);
  if (i < 0) throw std::out_of_range("agent '" + typeName() + "': no variable '" + name + "'");
  return i;
}

void* AgentPopulation::columnData(int variable) {
  return std::visit([](auto& v) -> void* { return v.data(); }, columns_.at(variable));
}

Value AgentPopulation::get(std::size_t index, int variable) const {
  ValueType t = description_->variables().at(variable).type;
  return std::visit(
      [&](const auto& v) -> Value {
        using T = typename std::decay_t<decltype(v)>::value_type;
        if constexpr (std::is_same_v<T, std::uint8_t>) {
          if (t == ValueType::Bool) return v[index] != 0;
        }
        return v[index];
      },
      columns_[variable]);
}

void AgentPopulation::set(std::size_t index, int variable, const Value& value) {
  ValueType t = description_->variables().at(variable).type;
  if (typeOf(value) != t)
    throw std::invalid_argument(
        "agent '" + typeName() + "': variable '" + description_->variables()[variable].name + "' is " +
        std::string(framework::typeName(t)) + ", not " + std::string(framework::typeName(typeOf(value))));
  std::visit(
      [&](auto& v) {
        using T = typename std::decay_t<decltype(v)>::value_type;
        if constexpr (std::is_same_v<T, std::uint8_t>) {
          if (t == ValueType::Bool) {
            v[index] = std::get<bool>(value) ? 1 : 0;
            return;
          }
        }
        v[index] = std::get<T>(value);
      },
      columns_[variable]);
}

std::size_t AgentPopulation::append(AgentId id) {
  if (!ids_.empty() && !(ids_.back() < id))
    throw std::logic_error("agent '" + typeName() + "': ids must be appended in increasing order");
  ids_.push_back(id);
  const auto& vars = description_->variables();
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    std::visit(
        [&](auto& v) {
          using T = typename std::decay_t<decltype(v)>::value_type;
          const Value& init = vars[c].initial;
          if constexpr (std::is_same_v<T, std::uint8_t>) {
            if (vars[c].type == ValueType::Bool) {
              v.push_back(std::get<bool>(init) ? 1 : 0);
              return;
            }
          }
          v.push_back(std::get<T>(init));
        },
        columns_[c]);
  }
  sensors_.appendAgents(1);
  return ids_.size() - 1;
}

std::size_t AgentPopulation::variableBytes() const {
  std::size_t n = ids_.capacity() * sizeof(AgentId);
  for (const auto& c : columns_)
    std::visit(
        [&](const auto& v) { n += v.capacity() * sizeof(typename std::decay_t<decltype(v)>::value_type); },
        c);
  return n;
}

void AgentPopulation::reserve(std::size_t count) {
  ids_.reserve(count);
  for (auto& c : columns_) std::visit([&](auto& v) { v.reserve(count); }, c);
}

void AgentPopulation::compact(const std::vector<std::uint32_t>& survivors) {
  auto keep = [&](auto& v) {
    for (std::size_t i = 0; i < survivors.size(); ++i) v[i] = v[survivors[i]];
    v.resize(survivors.size());
  };
  keep(ids_);
  for (auto& c : columns_) std::visit(keep, c);
  // Sensors are compacted by the caller together with the step's sensor edits.
}

void AgentPopulation::saveRange(ByteWriter& out, std::size_t first, std::size_t last) const {
  if (first > last || last > size())
    throw std::out_of_range("agent '" + typeName() + "': no agents [" + std::to_string(first) + ", " +
                            std::to_string(last) + ")");
  out.put<std::uint64_t>(first).putVector(std::span<const AgentId>(ids_.data() + first, last - first));
  for (const auto& c : columns_)
    std::visit([&](const auto& v) { out.putVector(std::span(v.data() + first, last - first)); }, c);
  sensors_.saveRange(out, first, last);
}

void AgentPopulation::loadRange(ByteReader& in) {
  const auto first = in.get<std::uint64_t>();
  const std::vector<AgentId> ids = in.getVector<AgentId>();
  if (first > size() || ids.size() > size() - first ||
      !std::equal(ids.begin(), ids.end(), ids_.begin() + static_cast<std::ptrdiff_t>(first)))
    in.fail("agent '" + typeName() + "': the range's agents are not this population's");
  for (auto& c : columns_)
    std::visit(
        [&](auto& v) {
          const auto values = in.getVector<typename std::decay_t<decltype(v)>::value_type>();
          if (values.size() != ids.size()) in.fail("agent '" + typeName() + "': inconsistent range");
          std::copy(values.begin(), values.end(), v.begin() + static_cast<std::ptrdiff_t>(first));
        },
        c);
  sensors_.loadRange(in);
}

}  // namespace framework
