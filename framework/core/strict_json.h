#pragma once
// Strict reading of JSON documents (scene files, model files). Every access goes through a
// Node that knows its JSON path ("materials[2].ior"), so every error names the file and the
// path. Every key read is recorded; Document::requireAllRead() then rejects any key that
// nothing read, which catches typos ("radius" spelled "raduis") instead of ignoring them.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_set>
#include <vector>

namespace framework::json {

// An input error; what() is "<file>: <json path>: <message>".
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string path, std::string message);
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_, path_, message_;
};

// Limits every document is held to, checked while parsing, before the document is built
// (docs/reliability.md): a deeper nesting or a larger file is refused with the file's name.
inline constexpr std::size_t kMaxDepth = 256;                 // nested objects and arrays
inline constexpr std::uintmax_t kMaxFileBytes = 64ull << 20;  // 64 MiB

namespace detail {
struct Context {
  std::string file;
  // The values read, by address inside the document (stable: a document is never modified),
  // so that recording a read costs O(1) whatever the depth of the value.
  std::unordered_set<const nlohmann::json*> read;
};
}  // namespace detail

class Node {
 public:
  Node(const nlohmann::json* value, std::string path, std::shared_ptr<detail::Context> ctx);

  const std::string& path() const { return path_; }
  const std::string& file() const { return ctx_->file; }
  const nlohmann::json& raw() const { return *value_; }

  bool isObject() const { return value_->is_object(); }
  bool isArray() const { return value_->is_array(); }
  bool isString() const { return value_->is_string(); }
  bool isNumber() const { return value_->is_number(); }

  // Object access. at() requires the key; find() returns nullopt when it is absent.
  bool has(const std::string& key) const;
  Node at(const std::string& key) const;
  std::optional<Node> find(const std::string& key) const;
  std::vector<std::string> keys() const;  // in document order; requires an object

  // Array access.
  std::size_t size() const;  // requires an array
  Node at(std::size_t index) const;
  std::vector<Node> elements() const;

  // Typed values. Each checks the JSON type and fails with the path on a mismatch.
  double number() const;
  double numberInRange(double lo, double hi, const char* what) const;  // lo <= x <= hi
  double positive() const;                                             // x > 0
  double nonNegative() const;                                          // x >= 0
  std::int64_t integer() const;
  std::int64_t integerInRange(std::int64_t lo, std::int64_t hi) const;
  std::string string() const;
  std::string oneOf(const std::vector<std::string>& allowed) const;
  bool boolean() const;
  std::vector<double> numbers(std::size_t count) const;  // array of exactly `count` numbers

  // Convenience for optional keys with defaults.
  double numberOr(const std::string& key, double fallback) const;
  std::int64_t integerOr(const std::string& key, std::int64_t fallback) const;
  bool booleanOr(const std::string& key, bool fallback) const;
  std::string stringOr(const std::string& key, const std::string& fallback) const;

  // Marks this node and everything under it as read (for values handed on verbatim).
  void markSubtreeRead() const;

  [[noreturn]] void fail(const std::string& message) const;

 private:
  void requireObject() const;
  void requireArray() const;
  void markRead() const;

  const nlohmann::json* value_;
  std::string path_;
  std::shared_ptr<detail::Context> ctx_;
};

// Owns a parsed document and the record of what was read.
class Document {
 public:
  // Throws InputError when the file cannot be opened, is not a regular file (a directory, a
  // FIFO, /dev/zero) or is larger than kMaxFileBytes, and for every parse error below.
  static Document fromFile(const std::string& filePath);
  // Throws InputError on malformed JSON (with line and column), on a number that overflows a
  // double, on a duplicate key and on nesting deeper than kMaxDepth (with the JSON path).
  static Document fromString(const std::string& text, const std::string& name);
  // A document over an already parsed value that sits at `rootPath` inside file `name` (e.g.
  // the parameters object of one behaviour), so errors name the full path in that file.
  static Document fromValue(nlohmann::json value, const std::string& name, const std::string& rootPath);

  Node root() const;
  const std::string& file() const { return ctx_->file; }

  // Throws InputError naming the first key (in document order) that nothing read.
  void requireAllRead() const;

 private:
  Document(nlohmann::json value, std::string name);
  std::shared_ptr<nlohmann::json> value_;
  std::string rootPath_;
  std::shared_ptr<detail::Context> ctx_;
};

}  // namespace framework::json
