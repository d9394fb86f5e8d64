#pragma once
// A progress bar on stderr, drawn only when stderr is a terminal: `total` steps, redrawn at each
// whole percent, safe to tick from any thread. The TileDriver ticks it per tile; the
// bidirectional integrators per iteration.

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <mutex>

namespace lighting {

class ProgressBar {
 public:
  ProgressBar(bool enabled, int total) : enabled_(enabled && total > 0 && ::isatty(2)), total_(total) {}
  void tick() {
    if (!enabled_) return;
    const int done = ++done_;
    const int percent = static_cast<int>(100LL * done / total_);
    std::lock_guard<std::mutex> lock(mutex_);
    if (percent == shown_) return;
    shown_ = percent;
    const int bars = percent / 2;
    std::fprintf(stderr, "\rrendering [%.*s%*s] %3d%%", bars,
                 "##################################################", 50 - bars, "", percent);
    if (done == total_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  bool enabled_;
  int total_;
  std::atomic<int> done_{0};
  std::mutex mutex_;
  int shown_ = -1;
};

}  // namespace lighting
