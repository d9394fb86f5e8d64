#include "framework/core/strict_json.h"

#include <cmath>
#include <fstream>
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

void Node::markRead() const { ctx_->readPaths.insert(path_); }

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
  markRead();
  if (value_->is_object()) {
    for (auto it = value_->begin(); it != value_->end(); ++it)
      Node(&*it, childPath(path_, it.key()), ctx_).markSubtreeRead();
  } else if (value_->is_array()) {
    for (std::size_t i = 0; i < value_->size(); ++i)
      Node(&(*value_)[i], elementPath(path_, i), ctx_).markSubtreeRead();
  }
}

Document::Document(nlohmann::json value, std::string name)
    : value_(std::make_shared<nlohmann::json>(std::move(value))), ctx_(std::make_shared<detail::Context>()) {
  ctx_->file = std::move(name);
}

Document Document::fromFile(const std::string& filePath) {
  std::ifstream in(filePath, std::ios::binary);
  if (!in) throw InputError(filePath, "", "cannot open file for reading");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return fromString(buffer.str(), filePath);
}

Document Document::fromString(const std::string& text, const std::string& name) {
  try {
    return Document(nlohmann::json::parse(text), name);
  } catch (const nlohmann::json::parse_error& e) {
    // Turn the byte offset into line:column, which is what an editor shows.
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string what = e.what();
    auto pos = what.find("syntax error");
    throw InputError(name, "",
                     "malformed JSON at line " + std::to_string(line) + ", column " + std::to_string(column) +
                         ": " + (pos == std::string::npos ? what : what.substr(pos)));
  }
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
      if (!ctx.readPaths.count(p)) {
        first = p;
        return;
      }
      findUnread(*it, p, ctx, first);
    }
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size() && !first; ++i) {
      std::string p = elementPath(path, i);
      if (!ctx.readPaths.count(p)) {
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
