// The shape of the tree: no source file over 500 lines in framework/, lighting/, bench/ and python/, and
// no function over 80 lines outside the option tables. A function is found by a brace-matching
// scan of each .cpp and .h file (comments, string and character literals and preprocessor lines
// set aside): its body is a `{` at the depth of a namespace or a class that follows a `)` (or a
// constructor's initializer list), measured from the line of that `{` to the line of its
// matching `}`. Every offender is printed with its file, line and length.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

constexpr int kMaxFileLines = 500;
constexpr int kMaxFunctionLines = 80;

// Functions that are option tables (a list of declarations, one per option) may be longer:
// "file:function".
const std::set<std::string> kOptionTables = {};

// Files and functions allowed over the limits for a while ("file" or "file:function"): empty.
// An entry whose file or function is back within the limit fails the test until it is removed,
// and a new offender fails it at once.
const std::set<std::string> kNotYetSplit = {};

struct Function {
  std::string name;
  int line = 0;    // of its opening brace
  int length = 0;  // lines, from the opening brace to the closing one
};

// `text` with comments, string and character literals and preprocessor lines blanked out
// (newlines kept), so that the braces left are the code's.
std::string codeOnly(const std::string& text) {
  std::string s = text;
  const std::size_t n = s.size();
  auto blank = [&](std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to && k < n; ++k)
      if (s[k] != '\n') s[k] = ' ';
  };
  bool lineStart = true;
  for (std::size_t i = 0; i < n;) {
    const char c = s[i];
    if (lineStart && c == '#') {  // a preprocessor line, with its continuations
      std::size_t e = i;
      while (e < n && !(s[e] == '\n' && (e == 0 || s[e - 1] != '\\'))) ++e;
      blank(i, e);
      i = e;
      continue;
    }
    if (c == '\n') {
      lineStart = true;
      ++i;
      continue;
    }
    if (c != ' ' && c != '\t') lineStart = false;
    if (c == '/' && i + 1 < n && s[i + 1] == '/') {
      std::size_t e = s.find('\n', i);
      e = e == std::string::npos ? n : e;
      blank(i, e);
      i = e;
    } else if (c == '/' && i + 1 < n && s[i + 1] == '*') {
      std::size_t e = s.find("*/", i + 2);
      e = e == std::string::npos ? n : e + 2;
      blank(i, e);
      i = e;
    } else if (c == 'R' && i + 1 < n && s[i + 1] == '"' &&
               (i == 0 || !std::isalnum(static_cast<unsigned char>(s[i - 1])))) {
      const std::size_t open = s.find('(', i + 2);
      const std::string close = ")" + s.substr(i + 2, open - i - 2) + "\"";
      std::size_t e = s.find(close, open);
      e = e == std::string::npos ? n : e + close.size();
      blank(i, e);
      i = e;
    } else if (c == '"' || (c == '\'' && !(i > 0 && std::isalnum(static_cast<unsigned char>(s[i - 1]))))) {
      std::size_t e = i + 1;
      while (e < n && s[e] != c && s[e] != '\n') e += s[e] == '\\' ? 2 : 1;
      blank(i, e + 1);
      i = e + 1;
    } else {
      ++i;
    }
  }
  return s;
}

// The functions of one file's text, in order, by the rule of the header comment.
std::vector<Function> functionsOf(const std::string& text) {
  enum class Scope { Namespace, Class, Function, Other };
  struct Open {
    Scope scope;
    int line;
    std::string name;
  };
  static const std::regex namespaceHead(R"(\b(namespace|extern)\b)");
  static const std::regex classHead(R"(\b(class|struct|union)\b[^()]*$)");
  static const std::regex enumHead(R"(\benum\b)");
  // After the `)`: qualifiers, a trailing return type, or an initializer list.
  static const std::regex functionHead(
      R"(\)\s*(const|noexcept|override|final|mutable|&|\s)*(->[^{;=]*)?$|\)\s*:[^;]*[)}]\s*$)");
  static const std::regex nameBeforeParen(R"(([A-Za-z_~][\w:~]*(operator\s*[^\s(]+)?)\s*\()");
  const std::string code = codeOnly(text);
  std::vector<Function> out;
  std::vector<Open> stack;
  std::string head;  // the code since the last statement or scope boundary
  int line = 1;
  auto scope = [&] { return stack.empty() ? Scope::Namespace : stack.back().scope; };
  for (char c : code) {
    if (c == '\n') ++line;
    if (c == '{') {
      Scope s = Scope::Other;
      std::string name;
      if (scope() == Scope::Namespace || scope() == Scope::Class) {
        std::smatch m;
        if (std::regex_search(head, namespaceHead))
          s = Scope::Namespace;
        else if (std::regex_search(head, enumHead))
          s = Scope::Other;
        else if (std::regex_search(head, classHead))
          s = Scope::Class;
        else if (std::regex_search(head, functionHead)) {
          s = Scope::Function;
          if (std::regex_search(head, m, nameBeforeParen)) name = m[1];
        }
      }
      stack.push_back({s, line, name});
      if (s != Scope::Other)
        head.clear();
      else
        head += c;
    } else if (c == '}') {
      if (stack.empty()) continue;
      const Open open = stack.back();
      stack.pop_back();
      if (open.scope == Scope::Function) out.push_back({open.name, open.line, line - open.line + 1});
      if (open.scope != Scope::Other)
        head.clear();
      else
        head += c;
    } else if (c == ';') {
      if (scope() != Scope::Other) head.clear();
    } else {
      head += c;
    }
  }
  return out;
}

int lineCount(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n')) +
         (!text.empty() && text.back() != '\n');
}

// "file: 612 lines (at most 500)", "file:120: function 'run' is 95 lines (at most 80)"; with the
// key each offence is allowed by ("file" or "file:function").
struct Offence {
  std::string key, message;
};

std::vector<Offence> offencesOf(const std::string& file, const std::string& text) {
  std::vector<Offence> out;
  const int lines = lineCount(text);
  if (lines > kMaxFileLines)
    out.push_back({file, file + ": " + std::to_string(lines) + " lines (at most " +
                             std::to_string(kMaxFileLines) + ")"});
  for (const Function& f : functionsOf(text))
    if (f.length > kMaxFunctionLines && !kOptionTables.count(file + ":" + f.name))
      out.push_back({file + ":" + f.name, file + ":" + std::to_string(f.line) + ": function '" + f.name +
                                              "' is " + std::to_string(f.length) + " lines (at most " +
                                              std::to_string(kMaxFunctionLines) + ")"});
  return out;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<Offence> treeOffences() {
  std::vector<Offence> out;
  for (const char* top : {"framework", "lighting", "bench", "python"}) {
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(fs::path(ALA_SOURCE_DIR) / top))
      if (e.is_regular_file() && (e.path().extension() == ".h" || e.path().extension() == ".cpp"))
        files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files)
      for (Offence& o : offencesOf(fs::relative(f, ALA_SOURCE_DIR).generic_string(), readText(f)))
        out.push_back(std::move(o));
  }
  return out;
}

std::string lines(int n, const std::string& each) {
  std::string s;
  for (int i = 0; i < n; ++i) s += each + "\n";
  return s;
}

}  // namespace

TEST(Shape, NoFileOrFunctionOverTheLimitsBeyondTheListNotYetSplit) {
  std::string fresh, stale;
  std::set<std::string> seen;
  for (const Offence& o : treeOffences()) {
    seen.insert(o.key);
    if (!kNotYetSplit.count(o.key)) fresh += "  " + o.message + "\n";
  }
  for (const std::string& key : kNotYetSplit)
    if (!seen.count(key)) stale += "  " + key + "\n";
  EXPECT_TRUE(fresh.empty()) << "over the limits:\n" << fresh;
  EXPECT_TRUE(stale.empty()) << "within the limits now: remove from kNotYetSplit:\n" << stale;
}

TEST(Shape, ALongFileIsNamedWithItsLength) {
  auto v = offencesOf("lighting/x.cpp", lines(501, "int a;"));
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].message, "lighting/x.cpp: 501 lines (at most 500)");
  EXPECT_TRUE(offencesOf("lighting/x.cpp", lines(500, "int a;")).empty());
}

TEST(Shape, ALongFunctionIsNamedWithItsLineAndLength) {
  const std::string text = "namespace n {\n\nint run(int x) const {\n" + lines(79, "  x += 1;") + "}\n}\n";
  auto v = offencesOf("framework/y.cpp", text);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].message, "framework/y.cpp:3: function 'run' is 81 lines (at most 80)");
  EXPECT_EQ(v[0].key, "framework/y.cpp:run");
  const std::string within = "int run(int x) {\n" + lines(78, "  x += 1;") + "}\n";
  EXPECT_TRUE(offencesOf("framework/y.cpp", within).empty());
}

TEST(Shape, MembersConstructorsAndBracesInLiteralsAreReadRight) {
  const std::string text =
      "class A : public B {\n public:\n  A(int x) : x_(x), y_{x} {\n    s = \"{{{\";  // }\n    c = '}';\n  "
      "}\n"
      "  void f() const noexcept {\n    auto g = [](int) { return 1; };\n    /* { */ if (x_) { g(1); }\n  }\n"
      "  int x_, y_;\n};\n"
      "const std::vector<int> kTable = {\n  1,\n  2,\n};\n"
      "auto h(int a) -> int {\n  return a;\n}\n"
      "#define M(x) { x }\n"
      "const char* r = R\"(})\";\n"
      "enum class E { a, b };\n";
  auto found = functionsOf(text);
  ASSERT_EQ(found.size(), 3u);
  EXPECT_EQ(found[0].name, "A");
  EXPECT_EQ(found[0].line, 3);
  EXPECT_EQ(found[0].length, 4);
  EXPECT_EQ(found[1].name, "f");
  EXPECT_EQ(found[1].length, 4);
  EXPECT_EQ(found[2].name, "h");
  EXPECT_EQ(found[2].line, 17);
  EXPECT_EQ(found[2].length, 3);
}
