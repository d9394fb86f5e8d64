#pragma once
// The renderer's random numbers, the one random-number type of lighting/: counter-based, keyed
// by (seed, domain, index, sample), so a pixel's, a photon's or an agent's numbers never depend
// on which thread computes it.

#include "framework/core/random.h"
#include "lighting/core/sampling.h"

namespace lighting {

// Separates the random streams of different uses of the same index.
enum class RandomDomain : std::uint64_t {
  Camera = 1,
  Photon = 2,
  Irradiance = 3,
  Agent = 4,
  Bench = 5,
  LightPath = 6,  // the bidirectional integrators' light sub-paths, keyed by (path, iteration)
  Guide = 7,      // the guided path tracer's guide rays, keyed by site (ala/guide_field.h)
};

class Sampler {
 public:
  Sampler(std::uint64_t seed, RandomDomain domain, std::uint64_t index, std::uint64_t sample = 0)
      : rng_(seed, static_cast<std::uint64_t>(domain), index, sample) {}
  // A stream keyed elsewhere (an agent's stream from the framework, a derived key).
  explicit Sampler(framework::CounterRng rng) : rng_(rng) {}
  float next1D() { return rng_.nextFloat(); }
  Vec2 next2D() {
    float a = rng_.nextFloat();
    return {a, rng_.nextFloat()};
  }

 private:
  framework::CounterRng rng_;
};

// Point `index` of the two-dimensional Sobol' sequence (its first two dimensions, a
// (0,2)-sequence) with its digits scrambled by the bits of `scramble` (random digit scrambling,
// one xor mask per dimension): every power-of-two prefix of the sequence keeps exactly one
// point in each elementary interval of its size, so a pixel's first 16 samples fall one in each
// cell of a 4 x 4 grid (and of 2 x 8, 8 x 2, 1 x 16, 16 x 1), whatever the scramble. In [0, 1)^2.
inline Vec2 sobol2D(std::uint32_t index, std::uint64_t scramble) {
  std::uint32_t x = static_cast<std::uint32_t>(scramble), y = static_cast<std::uint32_t>(scramble >> 32);
  for (std::uint32_t d0 = 1u << 31, d1 = 1u << 31; index != 0; index >>= 1, d0 >>= 1, d1 ^= d1 >> 1)
    if (index & 1u) {
      x ^= d0;
      y ^= d1;
    }
  constexpr float kUnit = 1.0f / 16777216.0f;  // the top 24 bits: exactly representable, below 1
  return {static_cast<float>(x >> 8) * kUnit, static_cast<float>(y >> 8) * kUnit};
}

}  // namespace lighting
