#include "framework/graph/message_layout.h"

namespace framework {

MessageLayout::MessageLayout(const MessageGraphDescription& description)
    : graph_(description.name()), fields_(&description.fields()) {
  // Fields at offsets aligned to their size (at most 8), in declaration order.
  std::size_t at = 0;
  for (const auto& f : description.fields()) {
    std::size_t size = storageSize(f.type);
    std::size_t align = f.type == ValueType::Vec3 ? alignof(float) : size;
    at = (at + align - 1) / align * align;
    offsets_.push_back(at);
    at += size;
  }
  recordSize_ = (at + 7) / 8 * 8;
}

int MessageLayout::fieldIndex(const std::string& name) const {
  for (std::size_t i = 0; i < fields_->size(); ++i)
    if ((*fields_)[i].name == name) return static_cast<int>(i);
  return -1;
}

void MessageLayout::initialise(std::byte* record) const {
  std::memset(record, 0, recordSize_);
  for (std::size_t i = 0; i < fields_->size(); ++i) {
    const Value& v = (*fields_)[i].initial;
    std::visit(
        [&](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          StorageOf<T> s = static_cast<StorageOf<T>>(x);
          std::memcpy(record + offsets_[i], &s, sizeof s);
        },
        v);
  }
}

Value MessageLayout::get(const std::byte* record, std::size_t field) const {
  const ValueType t = (*fields_)[field].type;
  Value out = defaultValue(t);
  std::visit(
      [&](auto& x) {
        using T = std::decay_t<decltype(x)>;
        StorageOf<T> s;
        std::memcpy(&s, record + offsets_[field], sizeof s);
        x = static_cast<T>(s);
      },
      out);
  return out;
}

}  // namespace framework
