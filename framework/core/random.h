#pragma once
// Counter-based random numbers: a value is a pure function of (seed, stream coordinates,
// dimension), never of a thread or of the order in which work is scheduled. This is what
// makes a run with one thread and a run with many threads produce the same bytes.

#include <cstdint>

namespace framework {

// SplitMix64 finaliser: a bijective 64-bit mixer with good avalanche.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Hash of an ordered list of 64-bit words (order matters: hashKey(a, b) != hashKey(b, a)).
constexpr std::uint64_t hashKey(std::uint64_t a) { return mix64(a); }
template <typename... Rest>
constexpr std::uint64_t hashKey(std::uint64_t a, Rest... rest) {
  return mix64(a ^ (hashKey(static_cast<std::uint64_t>(rest)...) * 0xD6E8FEB86659FD93ull));
}

// Uniform float in [0, 1) from the top 24 bits of a 64-bit hash.
constexpr float toUnitFloat(std::uint64_t h) { return static_cast<float>(h >> 40) * (1.0f / 16777216.0f); }
// Uniform double in [0, 1) from the top 53 bits.
constexpr double toUnitDouble(std::uint64_t h) {
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

// A stream of random numbers keyed by (seed, a, b, c): each call to next*() advances a
// dimension counter, so the i-th number drawn is hash(key, i). Cheap to create, so code
// creates one per pixel sample, per photon, or per agent and step.
class CounterRng {
 public:
  constexpr CounterRng(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0, std::uint64_t c = 0)
      : key_(hashKey(seed, a, b, c)) {}

  constexpr std::uint64_t nextU64() { return mix64(key_ ^ mix64(++dimension_)); }
  constexpr float nextFloat() { return toUnitFloat(nextU64()); }
  constexpr double nextDouble() { return toUnitDouble(nextU64()); }
  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias below 2^-32 for n < 2^32).
  std::uint64_t nextBelow(std::uint64_t n) {
    __extension__ using U128 = unsigned __int128;  // GCC/Clang; __extension__ silences -Wpedantic
    return static_cast<std::uint64_t>((static_cast<U128>(nextU64()) * n) >> 64);
  }
  // Jump to an explicit dimension (the next draw is dimension d + 1).
  constexpr void setDimension(std::uint64_t d) { dimension_ = d; }
  constexpr std::uint64_t dimension() const { return dimension_; }

 private:
  std::uint64_t key_;
  std::uint64_t dimension_ = 0;
};

}  // namespace framework
