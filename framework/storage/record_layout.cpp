#include "framework/storage/record_layout.h"

#include <algorithm>
#include <stdexcept>

namespace framework {

namespace {
std::size_t alignmentOf(ValueType t) { return t == ValueType::Vec3 ? alignof(float) : storageSize(t); }
}  // namespace

RecordLayout::RecordLayout(std::string owner, std::vector<VariableDescription> fields)
    : owner_(std::move(owner)), fields_(std::move(fields)) {
  // Fields at offsets aligned to their size, in declaration order; the record size is rounded
  // up to the largest alignment, so consecutive records keep every field aligned.
  std::size_t at = 0, align = 1;
  for (const auto& f : fields_) {
    std::size_t a = alignmentOf(f.type);
    align = std::max(align, a);
    at = (at + a - 1) / a * a;
    offsets_.push_back(at);
    at += storageSize(f.type);
  }
  recordSize_ = (at + align - 1) / align * align;
}

int RecordLayout::fieldIndex(const std::string& name) const {
  for (std::size_t i = 0; i < fields_.size(); ++i)
    if (fields_[i].name == name) return static_cast<int>(i);
  return -1;
}

void RecordLayout::failNoField(const std::string& name) const {
  throw std::out_of_range(owner_ + ": no field '" + name + "'");
}

void RecordLayout::failType(const std::string& name, ValueType declared, ValueType asked) const {
  throw std::invalid_argument(owner_ + ": field '" + name + "' is " + std::string(typeName(declared)) +
                              ", not " + std::string(typeName(asked)));
}

void RecordLayout::initialise(std::byte* record) const {
  // A layout without fields (a message that carries nothing) has no bytes, and its record may be
  // the null data() of an empty buffer: memset on a null pointer is undefined even for 0 bytes.
  if (recordSize_ == 0) return;
  std::memset(record, 0, recordSize_);
  for (std::size_t i = 0; i < fields_.size(); ++i)
    std::visit([&](const auto& x) { storeField(record + offsets_[i], x); }, fields_[i].initial);
}

Value RecordLayout::get(const std::byte* record, std::size_t field) const {
  Value out = defaultValue(fields_[field].type);
  std::visit([&](auto& x) { x = loadField<std::decay_t<decltype(x)>>(record + offsets_[field]); }, out);
  return out;
}

}  // namespace framework
