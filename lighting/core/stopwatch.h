#pragma once
// Wall-clock seconds since a time point: the one timer every stage's statistics use.

#include <chrono>

namespace lighting {

inline double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace lighting
