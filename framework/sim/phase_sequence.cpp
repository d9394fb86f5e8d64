#include "framework/sim/phase_sequence.h"

#include <chrono>
#include <stdexcept>

namespace framework {

namespace {
std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}
}  // namespace

PhaseSequence& PhaseSequence::add(const std::string& name, Action action) {
  if (completed_ > 0)
    throw std::logic_error("phase '" + name + "': phases are declared before the first runs");
  if (name.empty()) throw std::invalid_argument("a phase needs a name");
  for (const Phase& p : phases_)
    if (p.name == name) throw std::invalid_argument("phase '" + name + "' declared twice");
  if (!action) throw std::invalid_argument("phase '" + name + "' has no action");
  phases_.push_back({name, std::move(action), 0.0});
  return *this;
}

std::size_t PhaseSequence::addObserver(Observer observer) {
  observers_.push_back(std::move(observer));
  return observers_.size() - 1;
}

std::vector<std::string> PhaseSequence::names() const {
  std::vector<std::string> out;
  for (const Phase& p : phases_) out.push_back(p.name);
  return out;
}

std::size_t PhaseSequence::indexOf(const std::string& name) const {
  for (std::size_t i = 0; i < phases_.size(); ++i)
    if (phases_[i].name == name) return i;
  throw std::invalid_argument("no phase '" + name + "' (phases: " + joined(names()) + ")");
}

const std::string& PhaseSequence::next() const {
  if (done()) throw std::logic_error("every phase has run (phases: " + joined(names()) + ")");
  return phases_[completed_].name;
}

bool PhaseSequence::runNext() {
  if (done()) return false;
  Phase& p = phases_[completed_];
  auto t0 = std::chrono::steady_clock::now();
  p.action();
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::size_t index = completed_++;
  for (const Observer& o : observers_) o(p.name, index, p.seconds);
  return true;
}

std::size_t PhaseSequence::runUntil(const std::string& name) {
  const std::size_t target = indexOf(name);
  std::size_t ran = 0;
  while (completed_ <= target && runNext()) ++ran;
  return ran;
}

std::size_t PhaseSequence::run(std::size_t count) {
  std::size_t ran = 0;
  while (ran < count && runNext()) ++ran;
  return ran;
}

}  // namespace framework
