#pragma once
// Reserving a large vector so that the kernel may back it with transparent huge pages. On a
// machine where the kernel gives them only when asked (transparent_hugepage "madvise", Debian's
// default), every 4 KB page of a fresh buffer of hundreds of megabytes is faulted in one by one
// when it is first written; a kNN network over a million agents spent about a fifth of its time
// there (docs/framework.md, "Performance"). Asking for huge pages before the first write cuts
// those faults about 500 times. A hint only: nothing changes in what the vector holds, and where
// the kernel refuses (or off Linux) the vector is an ordinary one.

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace framework {

// Reserves room for n elements in an empty vector and, for a buffer of 4 MB or more, asks for
// huge pages over the whole 2 MB pages inside it.
template <typename T>
void reserveHugePages(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const std::size_t bytes = v.capacity() * sizeof(T);
  if (v.empty() && bytes >= 2 * kHuge) {
    const auto begin = reinterpret_cast<std::uintptr_t>(v.data());
    const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1), last = (begin + bytes) & ~(kHuge - 1);
    if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
  }
#endif
}

// A vector of n value-initialised elements, reserved as above before they are written.
template <typename T>
std::vector<T> hugePageVector(std::size_t n, const T& value = T()) {
  std::vector<T> v;
  reserveHugePages(v, n);
  v.assign(n, value);
  return v;
}

}  // namespace framework
