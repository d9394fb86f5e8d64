#pragma once
// The text side of expression behaviours: the rewriting of message aggregates
// (`mean(neighbours.velocity)`) into identifiers muparser can bind, the refusal of muparser's
// assignment operator, and muparser's errors turned into "<what> at column N".

#include <cstddef>
#include <string>
#include <vector>

namespace framework::expr {

// The characters of a name in an expression: C identifiers plus '.', so that `velocity.x`,
// `env.dt` and the rewritten aggregates are single names.
inline constexpr const char* kNameChars = "0123456789_abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ.";

enum class AggregateOp { Count, Sum, Mean, Min, Max };

// One aggregate found in an expression: `op(graph)` or `op(graph.field)` or
// `op(graph.field.c)`, replaced in the text by `name`, padded with spaces to the same length
// (so that the columns of everything after it do not move).
struct AggregateUse {
  AggregateOp op;
  std::string graph, field, component;  // field and component may be empty
  std::string name;                     // the identifier it became, e.g. "mean_g.f_"
  std::string original;                 // the text it replaced, e.g. "mean(g.f)"
  std::size_t column;                   // 1-based
};

// Rewrites every `count|sum|mean|min|max( graph[.field[.c]] )` whose first name is in `graphs`;
// other calls (muparser's own min(a, b), max, sum of numbers) are left alone.
std::string rewriteAggregates(const std::string& text, const std::vector<std::string>& graphs,
                              std::vector<AggregateUse>* uses);

// The 1-based column of the first `=` that is an assignment (not ==, <=, >=, !=), or 0.
std::size_t assignmentColumn(const std::string& text);

// The 1-based column of the first occurrence of `name` as a whole name, or 0.
std::size_t nameColumn(const std::string& text, const std::string& name);

// muparser's error as our message: "unknown variable 'velocty' at column 12",
// "unknown function 'foo' at column 3", "missing parenthesis at column 7", ...
// `uses` maps rewritten aggregate names back to the user's text.
std::string describeParserError(int code, const std::string& token, int position, const std::string& message,
                                const std::string& text, const std::vector<AggregateUse>& uses);

}  // namespace framework::expr
