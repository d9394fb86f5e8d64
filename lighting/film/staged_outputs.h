#pragma once
// The output files of one run, committed together or not at all (issue 12, item 4). Each
// target gets a temporary file beside it, created when the set is staged (so an unwritable
// place is found before any work); the caller writes the temporaries, then commit() renames
// them all with the interrupt signals blocked. A set that is destroyed uncommitted (an
// exception) removes its temporaries and the directories it created; a SIGINT, SIGTERM or
// SIGHUP does the same from a signal handler (installSignalCleanup) before the process dies.

#include <atomic>
#include <string>
#include <vector>

namespace lighting {

class StagedOutputs {
 public:
  // Creates the missing parent directories of `targets` and one temporary per target.
  // Throws std::runtime_error naming the target (and the system's reason) when it cannot.
  explicit StagedOutputs(std::vector<std::string> targets);
  StagedOutputs(const StagedOutputs&) = delete;
  StagedOutputs& operator=(const StagedOutputs&) = delete;
  ~StagedOutputs();

  // The temporary to write for targets[i]; it keeps the target's extension, so a writer that
  // picks the format by extension picks the same one.
  const std::string& temporary(std::size_t i) const { return temporaries_[i]; }
  // Renames every temporary onto its target. Throws std::runtime_error with the system's
  // reason if a rename fails (the temporaries not yet renamed are removed).
  void commit();

 private:
  void discard() noexcept;
  std::vector<std::string> targets_, temporaries_, createdDirectories_;
  bool committed_ = false;
};

// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove every staged temporary (and
// the directories staging created) and then die of the same signal. Idempotent.
void installSignalCleanup();
// While `flag` is set here (nullptr to unset), the first SIGINT or SIGTERM only sets *flag and
// remembers the signal (a render stops at a tile boundary and its outputs are written); a
// second one cleans up and dies at once.
void setInterruptFlag(std::atomic<bool>* flag);
// The signal that set the interrupt flag, or 0.
int interruptSignal();

}  // namespace lighting
