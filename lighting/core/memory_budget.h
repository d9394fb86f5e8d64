#pragma once
// Refuse work whose memory cannot fit before allocating it: an absurd count must end in a
// message that names it, not in std::bad_alloc or the kernel's OOM killer.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace lighting {

inline std::uint64_t physicalMemoryBytes() {
  long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && pageSize > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(pageSize)
                                   : 0;
}

// Throws std::runtime_error "<what>: needs at least X GiB, this machine has Y GiB" when
// `bytesLowerBound` exceeds 90% of the physical memory.
inline void requireMemory(double bytesLowerBound, const std::string& what) {
  const double physical = static_cast<double>(physicalMemoryBytes());
  if (physical > 0 && bytesLowerBound > 0.9 * physical) {
    char buf[160];
    std::snprintf(buf, sizeof buf, ": needs at least %.1f GiB, this machine has %.1f GiB",
                  bytesLowerBound / 1073741824.0, physical / 1073741824.0);
    throw std::runtime_error(what + buf);
  }
}

}  // namespace lighting
