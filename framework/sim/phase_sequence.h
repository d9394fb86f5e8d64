#pragma once
// A run made of named phases in a fixed order, stepped one at a time (for a model whose stages are
// not repetitions of one step: set-up, a pass that builds structures, a deployment step, ...).
// Phases are declared first, then run; each runs once. Stepping past the end does nothing and
// says so (runNext returns false), so a phase is never run twice; asking for a phase that does
// not exist is an error naming the phases there are. Observers are called after every phase,
// in the order added, with its name, index and duration.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace framework {

class PhaseSequence {
 public:
  using Action = std::function<void()>;
  using Observer = std::function<void(const std::string& phase, std::size_t index, double seconds)>;

  // Declares the next phase. Throws std::invalid_argument for an empty or repeated name, and
  // std::logic_error once the first phase has run.
  PhaseSequence& add(const std::string& name, Action action);
  std::size_t addObserver(Observer observer);

  std::size_t size() const { return phases_.size(); }
  const std::string& name(std::size_t i) const { return phases_.at(i).name; }
  std::vector<std::string> names() const;
  // The index of the phase called `name`; throws std::invalid_argument naming the phases.
  std::size_t indexOf(const std::string& name) const;
  std::size_t completed() const { return completed_; }  // phases run so far
  bool done() const { return completed_ == phases_.size(); }
  // The name of the phase runNext() would run; throws std::logic_error when done.
  const std::string& next() const;
  // Seconds phase `i` took (0 until it has run).
  double seconds(std::size_t i) const { return phases_.at(i).seconds; }
  double seconds(const std::string& name) const { return seconds(indexOf(name)); }

  // Runs the next phase and returns true; returns false, running nothing, when every phase has
  // run. An exception from a phase propagates and the phase counts as not run.
  bool runNext();
  // Runs phases up to and including `name` (none if it has run already); returns how many ran.
  std::size_t runUntil(const std::string& name);
  // Runs at most `count` phases; returns how many ran.
  std::size_t run(std::size_t count);
  std::size_t runAll() { return run(phases_.size()); }

 private:
  struct Phase {
    std::string name;
    Action action;
    double seconds = 0;
  };
  std::vector<Phase> phases_;
  std::vector<Observer> observers_;
  std::size_t completed_ = 0;
};

}  // namespace framework
