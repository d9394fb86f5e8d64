#pragma once
// The byte layout of one message graph's messages: each declared field at a fixed offset in a
// fixed-size record, so messages live in flat byte buffers and fields are read by offset.

#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/core/agent_id.h"
#include "framework/model/message_graph_description.h"

namespace framework {

// A typed field handle: resolved once (BehaviourSetup::field), then used per message.
template <typename T>
struct MessageField {
  std::uint32_t offset = 0;
};

class MessageLayout {
 public:
  MessageLayout() = default;
  explicit MessageLayout(const MessageGraphDescription& description);

  std::size_t recordSize() const { return recordSize_; }
  const std::vector<VariableDescription>& fields() const { return *fields_; }
  std::size_t offset(std::size_t field) const { return offsets_[field]; }
  int fieldIndex(const std::string& name) const;

  template <typename T>
  MessageField<T> field(const std::string& name) const {
    int i = fieldIndex(name);
    if (i < 0) throw std::out_of_range("message graph '" + graph_ + "': no field '" + name + "'");
    if (!accessibleAs<T>((*fields_)[i].type))
      throw std::invalid_argument("message graph '" + graph_ + "': field '" + name + "' is " +
                                  std::string(typeName((*fields_)[i].type)));
    return {static_cast<std::uint32_t>(offsets_[i])};
  }
  // Writes the declared defaults into a fresh record.
  void initialise(std::byte* record) const;
  Value get(const std::byte* record, std::size_t field) const;

 private:
  std::string graph_;
  const std::vector<VariableDescription>* fields_ = nullptr;
  std::vector<std::size_t> offsets_;
  std::size_t recordSize_ = 0;
};

// A received message: who sent it and its fields (valid during the step it is read in).
class MessageView {
 public:
  MessageView(AgentId sender, const std::byte* record, const MessageLayout* layout)
      : sender_(sender), record_(record), layout_(layout) {}
  AgentId sender() const { return sender_; }
  template <typename T>
  T get(MessageField<T> f) const {
    StorageOf<T> v;
    std::memcpy(&v, record_ + f.offset, sizeof v);
    return static_cast<T>(v);
  }
  template <typename T>
  T get(const std::string& name) const {
    return get(layout_->field<T>(name));
  }

 private:
  AgentId sender_;
  const std::byte* record_;
  const MessageLayout* layout_;
};

// Fills one outgoing message; valid until the next message is started.
class MessageWriter {
 public:
  MessageWriter(std::vector<std::byte>* buffer, std::size_t offset, const MessageLayout* layout)
      : buffer_(buffer), offset_(offset), layout_(layout) {}
  template <typename T>
  MessageWriter& set(MessageField<T> f, T value) {
    StorageOf<T> v = static_cast<StorageOf<T>>(value);
    std::memcpy(buffer_->data() + offset_ + f.offset, &v, sizeof v);
    return *this;
  }
  template <typename T>
  MessageWriter& set(const std::string& name, T value) {
    return set(layout_->field<T>(name), value);
  }

 private:
  std::vector<std::byte>* buffer_;
  std::size_t offset_;
  const MessageLayout* layout_;
};

}  // namespace framework
