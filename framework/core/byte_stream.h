#pragma once
// A plain byte stream for checkpoints and for the blobs MPI ranks exchange: trivially copyable
// values and vectors of them, written in this machine's byte order (a checkpoint is read back
// on the machine kind that wrote it; ranks run the same build). Reading past the end throws
// std::runtime_error naming what was read.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace framework {

class ByteWriter {
 public:
  template <typename T>
  ByteWriter& put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    putBytes(&value, sizeof(T));
    return *this;
  }
  void putBytes(const void* data, std::size_t size) {
    if (size == 0) return;
    std::size_t at = bytes_.size();
    bytes_.resize(at + size);
    std::memcpy(bytes_.data() + at, data, size);
  }
  template <typename T>
  ByteWriter& putVector(std::span<const T> values) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(values.size());
    putBytes(values.data(), values.size() * sizeof(T));
    return *this;
  }
  template <typename T>
  ByteWriter& putVector(const std::vector<T>& values) {
    return putVector(std::span<const T>(values));
  }
  void putString(const std::string& s) { putVector(std::span<const char>(s.data(), s.size())); }
  const std::vector<std::byte>& bytes() const { return bytes_; }

 private:
  std::vector<std::byte> bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(std::span<const std::byte> bytes, std::string what = "a blob from another rank")
      : bytes_(bytes), what_(std::move(what)) {}
  template <typename T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    getBytes(&value, sizeof(T));
    return value;
  }
  void getBytes(void* out, std::size_t size) {
    if (size > bytes_.size() - at_)
      throw std::runtime_error(what_ + ": truncated at byte " + std::to_string(at_));
    if (size > 0) std::memcpy(out, bytes_.data() + at_, size);
    at_ += size;
  }
  template <typename T>
  std::vector<T> getVector() {
    auto n = get<std::uint64_t>();
    if (n > (bytes_.size() - at_) / sizeof(T))
      throw std::runtime_error(what_ + ": truncated at byte " + std::to_string(at_));
    std::vector<T> out(static_cast<std::size_t>(n));
    getBytes(out.data(), out.size() * sizeof(T));
    return out;
  }
  // Appends a vector's elements to `into` (so that the blobs of several ranks join in order).
  template <typename T>
  void appendVector(std::vector<T>& into) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto n = get<std::uint64_t>();
    if (n > (bytes_.size() - at_) / (sizeof(T) > 0 ? sizeof(T) : 1))
      throw std::runtime_error(what_ + ": truncated at byte " + std::to_string(at_));
    const std::size_t old = into.size();
    into.resize(old + static_cast<std::size_t>(n));
    getBytes(into.data() + old, static_cast<std::size_t>(n) * sizeof(T));
  }
  std::string getString() {
    std::vector<char> c = getVector<char>();
    return std::string(c.begin(), c.end());
  }
  bool atEnd() const { return at_ == bytes_.size(); }
  bool done() const { return atEnd(); }
  [[noreturn]] void fail(const std::string& message) const {
    throw std::runtime_error(what_ + ": " + message);
  }

 private:
  std::span<const std::byte> bytes_;
  std::size_t at_ = 0;
  std::string what_;
};

}  // namespace framework
