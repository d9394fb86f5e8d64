#include "framework/core/strict_json.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>

#include <cmath>
#include <sstream>

namespace framework::json {

namespace {
std::string describeType(const nlohmann::json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  return "an object";
}

std::string childPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}
std::string elementPath(const std::string& parent, std::size_t i) {
  return (parent.empty() ? std::string("<root>") : parent) + "[" + std::to_string(i) + "]";
}

std::string formatNumber(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}
}  // namespace

InputError::InputError(std::string file, std::string path, std::string message)
    : std::runtime_error(file + ": " + (path.empty() ? std::string("<root>") : path) + ": " + message),
      file_(std::move(file)),
      path_(std::move(path)),
      message_(std::move(message)) {}

Node::Node(const nlohmann::json* value, std::string path, std::shared_ptr<detail::Context> ctx)
    : value_(value), path_(std::move(path)), ctx_(std::move(ctx)) {
  markRead();
}

void Node::markRead() const { ctx_->read.insert(value_); }

void Node::fail(const std::string& message) const { throw InputError(ctx_->file, path_, message); }

void Node::requireObject() const {
  if (!value_->is_object()) fail("expected an object, got " + describeType(*value_));
}
void Node::requireArray() const {
  if (!value_->is_array()) fail("expected an array, got " + describeType(*value_));
}

bool Node::has(const std::string& key) const {
  requireObject();
  return value_->contains(key);
}

Node Node::at(const std::string& key) const {
  requireObject();
  auto it = value_->find(key);
  if (it == value_->end()) fail("missing required key '" + key + "'");
  return Node(&*it, childPath(path_, key), ctx_);
}

std::optional<Node> Node::find(const std::string& key) const {
  requireObject();
  auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return Node(&*it, childPath(path_, key), ctx_);
}

std::vector<std::string> Node::keys() const {
  requireObject();
  std::vector<std::string> out;
  for (auto it = value_->begin(); it != value_->end(); ++it) out.push_back(it.key());
  return out;
}

std::size_t Node::size() const {
  requireArray();
  return value_->size();
}

Node Node::at(std::size_t index) const {
  requireArray();
  if (index >= value_->size())
    fail("index " + std::to_string(index) + " out of range (size " + std::to_string(value_->size()) + ")");
  return Node(&(*value_)[index], elementPath(path_, index), ctx_);
}

std::vector<Node> Node::elements() const {
  requireArray();
  std::vector<Node> out;
  out.reserve(value_->size());
  for (std::size_t i = 0; i < value_->size(); ++i) out.push_back(at(i));
  return out;
}

double Node::number() const {
  if (!value_->is_number()) fail("expected a number, got " + describeType(*value_));
  double x = value_->get<double>();
  if (!std::isfinite(x)) fail("expected a finite number");
  return x;
}

double Node::numberInRange(double lo, double hi, const char* what) const {
  double x = number();
  if (!(x >= lo && x <= hi))
    fail(std::string("expected ") + what + " in [" + formatNumber(lo) + ", " + formatNumber(hi) + "], got " +
         formatNumber(x));
  return x;
}

double Node::positive() const {
  double x = number();
  if (!(x > 0)) fail("expected a number > 0, got " + formatNumber(x));
  return x;
}

double Node::nonNegative() const {
  double x = number();
  if (!(x >= 0)) fail("expected a number >= 0, got " + formatNumber(x));
  return x;
}

std::int64_t Node::integer() const {
  if (value_->is_number_unsigned() && value_->get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX))
    fail("expected an integer, got " + std::to_string(value_->get<std::uint64_t>()) +
         ", which is > 2^63 - 1");
  if (value_->is_number_integer()) return value_->get<std::int64_t>();
  if (value_->is_number_float()) {
    double x = value_->get<double>();
    if (std::isfinite(x) && x == std::floor(x) && std::fabs(x) < 9.0e15) return static_cast<std::int64_t>(x);
    fail("expected an integer, got " + formatNumber(x));
  }
  fail("expected an integer, got " + describeType(*value_));
}

std::int64_t Node::integerInRange(std::int64_t lo, std::int64_t hi) const {
  std::int64_t x = integer();
  if (x < lo || x > hi)
    fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
         std::to_string(x));
  return x;
}

std::string Node::string() const {
  if (!value_->is_string()) fail("expected a string, got " + describeType(*value_));
  return value_->get<std::string>();
}

std::string Node::oneOf(const std::vector<std::string>& allowed) const {
  std::string s = string();
  for (const auto& a : allowed)
    if (a == s) return s;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "'" : ", '") + a + "'";
  fail("expected one of " + list + ", got '" + s + "'");
}

bool Node::boolean() const {
  if (!value_->is_boolean()) fail("expected a boolean, got " + describeType(*value_));
  return value_->get<bool>();
}

std::vector<double> Node::numbers(std::size_t count) const {
  requireArray();
  if (value_->size() != count)
    fail("expected an array of " + std::to_string(count) + " numbers, got " + std::to_string(value_->size()) +
         " elements");
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(at(i).number());
  return out;
}

double Node::numberOr(const std::string& key, double fallback) const {
  auto n = find(key);
  return n ? n->number() : fallback;
}
std::int64_t Node::integerOr(const std::string& key, std::int64_t fallback) const {
  auto n = find(key);
  return n ? n->integer() : fallback;
}
bool Node::booleanOr(const std::string& key, bool fallback) const {
  auto n = find(key);
  return n ? n->boolean() : fallback;
}
std::string Node::stringOr(const std::string& key, const std::string& fallback) const {
  auto n = find(key);
  return n ? n->string() : fallback;
}

void Node::markSubtreeRead() const {
  // Iterative and by address: linear in the size of the subtree (a path string per value
  // made it quadratic in the depth).
  std::vector<const nlohmann::json*> pending{value_};
  while (!pending.empty()) {
    const nlohmann::json* v = pending.back();
    pending.pop_back();
    ctx_->read.insert(v);
    if (v->is_structured())
      for (const auto& child : *v) pending.push_back(&child);
  }
}

Document::Document(nlohmann::json value, std::string name)
    : value_(std::make_shared<nlohmann::json>(std::move(value))), ctx_(std::make_shared<detail::Context>()) {
  ctx_->file = std::move(name);
}

Document Document::fromFile(const std::string& filePath) {
  if (filePath.empty()) throw InputError("\"\"", "", "an empty file name");
  // Opened without blocking (a FIFO would wait for a writer) and checked on the descriptor, so
  // that what is checked is what is read.
  int fd = ::open(filePath.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(filePath, "", "cannot open file for reading");
  std::unique_ptr<int, void (*)(int*)> owner(&fd, [](int* f) { ::close(*f); });
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))
    throw InputError(filePath, "",
                     S_ISDIR(st.st_mode) ? "is a directory, not a JSON file" : "is not a regular file");
  if (static_cast<std::uintmax_t>(st.st_size) > kMaxFileBytes)
    throw InputError(filePath, "",
                     "the file has " + std::to_string(st.st_size) + " bytes, more than the " +
                         std::to_string(kMaxFileBytes >> 20) + " MiB a JSON file may have");
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got != text.size()) throw InputError(filePath, "", "cannot read the file");
  return fromString(text, filePath);
}

namespace {
// "line L, column C" of byte `offset` of `text` (what an editor shows).
std::string lineAndColumn(const std::string& text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i + 1 < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// Builds the document as nlohmann's own DOM parser does, and checks on the way what the DOM
// cannot tell afterwards: duplicate keys (the last one would silently win) and the depth of
// the nesting (refused before it costs memory or stack). It keeps the JSON path of the value
// being parsed, so that both errors name it.
class CheckingSax {
 public:
  using Json = nlohmann::json;
  CheckingSax(Json& root, const std::string& file) : dom_(root, true), file_(file) {}

  bool null() { return value() && dom_.null(); }
  bool boolean(bool v) { return value() && dom_.boolean(v); }
  bool number_integer(Json::number_integer_t v) { return value() && dom_.number_integer(v); }
  bool number_unsigned(Json::number_unsigned_t v) { return value() && dom_.number_unsigned(v); }
  bool number_float(Json::number_float_t v, const Json::string_t& s) {
    return value() && dom_.number_float(v, s);
  }
  bool string(Json::string_t& v) { return value() && dom_.string(v); }
  bool binary(Json::binary_t& v) { return value() && dom_.binary(v); }
  bool start_object(std::size_t n) { return open(true) && dom_.start_object(n); }
  bool start_array(std::size_t n) { return open(false) && dom_.start_array(n); }
  bool end_object() {
    frames_.pop_back();
    return dom_.end_object();
  }
  bool end_array() {
    frames_.pop_back();
    return dom_.end_array();
  }
  bool key(Json::string_t& k) {
    Frame& f = frames_.back();
    if (!f.keys.insert(k).second) throw InputError(file_, path(k), "duplicate key (a key may appear once)");
    f.key = k;
    return dom_.key(k);
  }
  template <class Exception>
  bool parse_error(std::size_t position, const std::string&, const Exception& e) {
    error_ = position;
    throw e;  // its own type (parse_error, out_of_range), which fromString tells apart
  }
  std::size_t errorPosition() const { return error_; }

 private:
  struct Frame {
    bool object;
    std::size_t index = 0;  // the next element of an array
    std::string key;        // the current key of an object
    std::unordered_set<std::string> keys;
  };

  // Called before every value: counts the elements of the enclosing array.
  bool value() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
    return true;
  }
  bool open(bool object) {
    value();
    if (frames_.size() >= kMaxDepth)
      throw InputError(file_, path(""),
                       "nested deeper than " + std::to_string(kMaxDepth) + " objects and arrays");
    frames_.push_back(Frame{object, 0, {}, {}});
    return true;
  }
  // The path of the current value (plus `key` inside the innermost object, if given).
  std::string path(const std::string& key) const {
    std::string p;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      if (f.object)
        p = childPath(p, i + 1 == frames_.size() && !key.empty() ? key : f.key);
      else
        p = elementPath(p, f.index - 1);
    }
    return p;
  }

  nlohmann::detail::json_sax_dom_parser<Json> dom_;
  const std::string& file_;
  std::vector<Frame> frames_;
  std::size_t error_ = 0;
};
}  // namespace

Document Document::fromString(const std::string& text, const std::string& name) {
  nlohmann::json value;
  CheckingSax sax(value, name);
  try {
    nlohmann::json::sax_parse(text, &sax);
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    auto pos = what.find("syntax error");
    throw InputError(name, "",
                     "malformed JSON at " + lineAndColumn(text, e.byte) + ": " +
                         (pos == std::string::npos ? what : what.substr(pos)));
  } catch (const nlohmann::json::out_of_range& e) {
    // A number that overflows a double (1e400): nlohmann reports it as out_of_range.406.
    std::string what = e.what();
    auto pos = what.find("number overflow");
    throw InputError(name, "",
                     "malformed JSON at " + lineAndColumn(text, sax.errorPosition()) + ": " +
                         (pos == std::string::npos ? what : what.substr(pos)) + " (not a finite double)");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(name, "", std::string("malformed JSON: ") + e.what());
  }
  return Document(std::move(value), name);
}

Document Document::fromValue(nlohmann::json value, const std::string& name, const std::string& rootPath) {
  Document d(std::move(value), name);
  d.rootPath_ = rootPath;
  return d;
}

Node Document::root() const { return Node(value_.get(), rootPath_, ctx_); }

namespace {
void findUnread(const nlohmann::json& v, const std::string& path, const detail::Context& ctx,
                std::optional<std::string>& first) {
  if (first) return;
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end() && !first; ++it) {
      std::string p = childPath(path, it.key());
      if (!ctx.read.count(&*it)) {
        first = p;
        return;
      }
      findUnread(*it, p, ctx, first);
    }
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size() && !first; ++i) {
      std::string p = elementPath(path, i);
      if (!ctx.read.count(&v[i])) {
        first = p;
        return;
      }
      findUnread(v[i], p, ctx, first);
    }
  }
}
}  // namespace

void Document::requireAllRead() const {
  std::optional<std::string> first;
  findUnread(*value_, rootPath_, *ctx_, first);
  if (first) throw InputError(ctx_->file, *first, "unknown key (nothing reads it; check the spelling)");
}

}  // namespace framework::json
