#pragma once
// The byte layout of a fixed-size record of typed fields (a message of a message graph, the
// data of a sensor of one kind): each declared field at a fixed offset, so records live in
// flat byte buffers and a field is read or written by offset, with no per-record allocation.

#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

#include "framework/model/agent_description.h"

namespace framework {

class RecordLayout {
 public:
  RecordLayout() = default;
  // `owner` names the record type in errors ("message graph 'contacts'", "sensor kind 'probe'").
  RecordLayout(std::string owner, std::vector<VariableDescription> fields);

  const std::string& owner() const { return owner_; }
  std::size_t recordSize() const { return recordSize_; }
  const std::vector<VariableDescription>& fields() const { return fields_; }
  std::size_t offset(std::size_t field) const { return offsets_[field]; }
  int fieldIndex(const std::string& name) const;  // -1 when absent
  // The offset of a field viewed as T; throws std::out_of_range (no such field) or
  // std::invalid_argument (declared with another type), naming the owner.
  template <typename T>
  std::uint32_t offsetOf(const std::string& name) const {
    int i = fieldIndex(name);
    if (i < 0) failNoField(name);
    if (!accessibleAs<T>(fields_[i].type)) failType(name, fields_[i].type, ValueTypeOf<T>::value);
    return static_cast<std::uint32_t>(offsets_[i]);
  }

  // Writes the declared defaults into a fresh record (padding bytes zero).
  void initialise(std::byte* record) const;
  Value get(const std::byte* record, std::size_t field) const;

 private:
  [[noreturn]] void failNoField(const std::string& name) const;
  [[noreturn]] void failType(const std::string& name, ValueType declared, ValueType asked) const;

  std::string owner_;
  std::vector<VariableDescription> fields_;
  std::vector<std::size_t> offsets_;
  std::size_t recordSize_ = 0;
};

// Typed loads and stores at a byte offset (memcpy: records are not aligned for every type).
template <typename T>
T loadField(const std::byte* at) {
  StorageOf<T> v;
  std::memcpy(&v, at, sizeof v);
  return static_cast<T>(v);
}
template <typename T>
void storeField(std::byte* at, T value) {
  StorageOf<T> v = static_cast<StorageOf<T>>(value);
  std::memcpy(at, &v, sizeof v);
}

}  // namespace framework
