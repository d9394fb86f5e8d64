#pragma once
// The byte layout of one message graph's messages (a RecordLayout of its declared fields), so
// messages live in flat byte buffers and fields are read by offset.

#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/core/agent_id.h"
#include "framework/model/message_graph_description.h"
#include "framework/storage/record_layout.h"

namespace framework {

// A typed field handle: resolved once (BehaviourSetup::field), then used per message.
template <typename T>
struct MessageField {
  std::uint32_t offset = 0;
};

class MessageLayout : public RecordLayout {
 public:
  MessageLayout() = default;
  explicit MessageLayout(const MessageGraphDescription& description)
      : RecordLayout("message graph '" + description.name() + "'", description.fields()) {}

  template <typename T>
  MessageField<T> field(const std::string& name) const {
    return {offsetOf<T>(name)};
  }
};

// A received message: who sent it and its fields (valid during the step it is read in).
class MessageView {
 public:
  MessageView(AgentId sender, const std::byte* record, const MessageLayout* layout)
      : sender_(sender), record_(record), layout_(layout) {}
  AgentId sender() const { return sender_; }
  template <typename T>
  T get(MessageField<T> f) const {
    return loadField<T>(record_ + f.offset);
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
    storeField(buffer_->data() + offset_ + f.offset, value);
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
