#include "framework/expr/expression_text.h"

#include <muParserDef.h>

#include <algorithm>
#include <cctype>
#include <regex>

namespace framework::expr {

namespace {

bool isNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; }

AggregateOp opOf(const std::string& s) {
  if (s == "count") return AggregateOp::Count;
  if (s == "sum") return AggregateOp::Sum;
  if (s == "mean") return AggregateOp::Mean;
  if (s == "min") return AggregateOp::Min;
  return AggregateOp::Max;
}

}  // namespace

std::string rewriteAggregates(const std::string& text, const std::vector<std::string>& graphs,
                              std::vector<AggregateUse>* uses) {
  static const std::regex call(
      R"((count|sum|mean|min|max)\s*\(\s*([A-Za-z_][A-Za-z0-9_]*)(?:\.([A-Za-z_][A-Za-z0-9_]*))?(?:\.([A-Za-z_][A-Za-z0-9_]*))?\s*\))");
  std::string out = text;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), call); it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    auto start = static_cast<std::size_t>(m.position(0));
    if (start > 0 && isNameChar(text[start - 1])) continue;  // part of a longer name
    std::string graph = m[2];
    if (std::find(graphs.begin(), graphs.end(), graph) == graphs.end()) continue;
    AggregateUse use{opOf(m[1]), graph, m[3], m[4], "", m.str(0), start + 1};
    use.name = std::string(m[1]) + "_" + graph + (use.field.empty() ? "" : "." + use.field) +
               (use.component.empty() ? "" : "." + use.component) + "_";
    std::string replacement = use.name;
    replacement.resize(static_cast<std::size_t>(m.length(0)), ' ');
    out.replace(start, replacement.size(), replacement);
    uses->push_back(use);
  }
  return out;
}

std::size_t assignmentColumn(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '=') continue;
    bool partOfComparison = (i > 0 && std::string("=<>!").find(text[i - 1]) != std::string::npos) ||
                            (i + 1 < text.size() && text[i + 1] == '=');
    if (!partOfComparison) return i + 1;
  }
  return 0;
}

std::size_t nameColumn(const std::string& text, const std::string& name) {
  for (std::size_t i = text.find(name); i != std::string::npos; i = text.find(name, i + 1)) {
    bool startOk = i == 0 || !isNameChar(text[i - 1]);
    bool endOk = i + name.size() >= text.size() || !isNameChar(text[i + name.size()]);
    if (startOk && endOk) return i + 1;
  }
  return 0;
}

std::string describeParserError(int code, const std::string& token, int position, const std::string& message,
                                const std::string& text, const std::vector<AggregateUse>& uses) {
  std::string at = position < 0 ? ""
                   : static_cast<std::size_t>(position) >= text.size()
                       ? " at the end"
                       : " at column " + std::to_string(position + 1);
  std::string name = token;
  for (const AggregateUse& u : uses)
    if (name.rfind(u.name, 0) == 0) name = u.original;
  // Trailing blanks of the token (muparser's token runs to the end of the text).
  while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back()))) name.pop_back();
  if (code == mu::ecUNASSIGNABLE_TOKEN && !name.empty() && isNameChar(name[0]) &&
      !std::isdigit(static_cast<unsigned char>(name[0]))) {
    std::size_t end = 0;
    while (end < name.size() && isNameChar(name[end])) ++end;
    std::string word = name.substr(0, end);
    std::size_t after = static_cast<std::size_t>(position) + end;
    while (after < text.size() && text[after] == ' ') ++after;
    bool call = after < text.size() && text[after] == '(';
    return std::string(call ? "unknown function '" : "unknown variable '") + word + "'" + at;
  }
  if (code == mu::ecUNASSIGNABLE_TOKEN || code == mu::ecUNEXPECTED_OPERATOR)
    return "unexpected '" + name + "'" + at;
  // muparser's own text without its "at position N" (we give the column, 1-based).
  std::string m =
      std::regex_replace(message, std::regex(R"(\s*(found )?at (expression )?position \d+\.?)"), "");
  while (!m.empty() && (m.back() == '.' || m.back() == ' ')) m.pop_back();
  if (!m.empty()) m[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(m[0])));
  return m + at;
}

}  // namespace framework::expr
