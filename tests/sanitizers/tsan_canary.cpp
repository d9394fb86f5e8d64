// The ThreadSanitizer step's own check (.ci/tsan.sh, docs/reliability.md): that the tool is
// on, and that it sees TBB's task handoffs. `race` makes a real data race on purpose (two TBB
// workers increment one int), which must be reported; `handoff` fills a vector in a
// parallel_for and reads it on the main thread, which is correct and must not be. Against
// Debian's uninstrumented libtbb12 the second one is reported as a race: it passing is what
// shows the TBB this build loads is the instrumented one.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 2 || (std::strcmp(argv[1], "race") != 0 && std::strcmp(argv[1], "handoff") != 0)) {
    std::fprintf(stderr, "usage: tsan_canary race|handoff\n");
    return 2;
  }
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  // Each iteration sleeps, so that both threads take part however the machine is loaded.
  const auto nap = [] { std::this_thread::sleep_for(std::chrono::microseconds(200)); };
  if (std::strcmp(argv[1], "race") == 0) {
    int counter = 0;
    tbb::parallel_for(0, 2000, [&](int) {
      ++counter;
      nap();
    });
    std::printf("race: counter %d\n", counter);
    return 0;
  }
  std::vector<int> values(2000, 0);
  tbb::parallel_for(0, 2000, [&](int i) {
    values[static_cast<std::size_t>(i)] = i;
    nap();
  });
  long sum = 0;
  for (int v : values) sum += v;
  std::printf("handoff: sum %ld\n", sum);
  return sum == 1999L * 2000 / 2 ? 0 : 1;
}
