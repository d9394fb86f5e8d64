#include "framework/expr/expression_program.h"

#include <muParser.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace framework::expr {

namespace {

// The functions muparser does not have. uniform() and normal() draw from the agent's
// counter-based stream: the n-th draw of an agent in a step is the same on any thread.
double uniformDraw(void* stream) {
  CounterRng* rng = *static_cast<CounterRng**>(stream);
  return rng ? rng->nextDouble() : 0.5;
}
double normalDraw(void* stream) {
  CounterRng* rng = *static_cast<CounterRng**>(stream);
  if (!rng) return 0.0;
  // Box-Muller from two draws; 1 - u keeps the logarithm's argument in (0, 1].
  double u1 = 1.0 - rng->nextDouble(), u2 = rng->nextDouble();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}
double floorOf(double x) { return std::floor(x); }
double ceilOf(double x) { return std::ceil(x); }
double clampOf(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }
// Floored modulo: mod(-1, 10) = 9, so positions wrap into [0, L) with mod(x, L).
double modOf(double x, double y) { return y == 0 ? 0 : x - y * std::floor(x / y); }

}  // namespace

void Program::finish() {
  agentSlots.clear();
  inputSlots.assign(inputs.size(), {});
  refreshAfterUpdate.clear();
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const Slot& s = slots[i];
    if (!s.used) continue;
    if (s.kind == SlotKind::Aggregate)
      inputSlots[static_cast<std::size_t>(s.index)].push_back(static_cast<int>(i));
    else if (s.kind != SlotKind::Let && s.kind != SlotKind::Bare)
      agentSlots.push_back(static_cast<int>(i));
    if (s.kind == SlotKind::Variable)
      for (const Assignment& u : updates)
        if (u.target == s.index) refreshAfterUpdate.push_back(static_cast<int>(i));
  }
}

std::unique_ptr<mu::Parser> makeParser(const Program& program, std::size_t i, std::vector<double>& slots,
                                       CounterRng** rng) {
  const Expression& e = program.expressions[i];
  auto p = std::make_unique<mu::Parser>();
  p->DefineNameChars(kNameChars);
  p->DefineFunUserData("uniform", uniformDraw, static_cast<void*>(rng), false);
  p->DefineFunUserData("normal", normalDraw, static_cast<void*>(rng), false);
  p->DefineFun("floor", floorOf);
  p->DefineFun("ceil", ceilOf);
  p->DefineFun("clamp", clampOf);
  p->DefineFun("mod", modOf);
  for (const auto& [name, value] : program.constants) p->DefineConst(name, value);
  for (const auto& [name, slot] : program.names) {
    const Slot& s = program.slots[static_cast<std::size_t>(slot)];
    if (s.kind == SlotKind::Let) {
      auto letIndex = static_cast<std::size_t>(
          std::find(program.letSlots.begin(), program.letSlots.end(), slot) - program.letSlots.begin());
      if (letIndex >= e.visibleLets) continue;
    }
    p->DefineVar(name, &slots[static_cast<std::size_t>(slot)]);
  }
  p->SetExpr(e.text);
  return p;
}

Evaluator::Evaluator(const Program& p) : program(&p), slots(p.slots.size(), 0.0) {
  for (std::size_t i = 0; i < p.expressions.size(); ++i) parsers.push_back(makeParser(p, i, slots, &rng));
}

Evaluator::~Evaluator() = default;

double Evaluator::eval(int expression) { return parsers[static_cast<std::size_t>(expression)]->Eval(); }

double Evaluator::eval(int expression, int component) {
  const Expression& e = program->expressions[static_cast<std::size_t>(expression)];
  for (int b : e.bare) {
    const Slot& s = program->slots[static_cast<std::size_t>(b)];
    slots[static_cast<std::size_t>(b)] = slots[static_cast<std::size_t>(s.index + component)];
  }
  return eval(expression);
}

}  // namespace framework::expr
