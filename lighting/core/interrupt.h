#pragma once
// A stop request (RenderOptions::stop, set by the first SIGINT or SIGTERM: film/staged_outputs.h)
// polled by the long phases before the pixel loop: photon tracing, agent casting, the swarm's
// phases, the irradiance cache. They throw Interrupted, which TBB carries out of its parallel
// loops (cancelling the rest); `ala render` then writes nothing and exits with 128 + the signal.

#include <atomic>
#include <stdexcept>
#include <string>

namespace lighting {

class Interrupted : public std::runtime_error {
 public:
  // `phase` says what was interrupted ("tracing photons").
  explicit Interrupted(const std::string& phase) : std::runtime_error(phase) {}
};

// Throws Interrupted(phase) once `stop` (may be null) is set.
inline void throwIfStopped(const std::atomic<bool>* stop, const char* phase) {
  if (stop && stop->load(std::memory_order_relaxed)) throw Interrupted(phase);
}

}  // namespace lighting
