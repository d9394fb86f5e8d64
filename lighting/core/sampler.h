#pragma once
// The renderer's random numbers: counter-based, keyed by (seed, domain, index, sample), so
// a pixel's or a photon's numbers never depend on which thread computes it.

#include "framework/core/random.h"
#include "lighting/core/sampling.h"

namespace lighting {

// Separates the random streams of different uses of the same index.
enum class RandomDomain : std::uint64_t { Camera = 1, Photon = 2, Irradiance = 3, Agent = 4, Bench = 5 };

class Sampler {
 public:
  Sampler(std::uint64_t seed, RandomDomain domain, std::uint64_t index, std::uint64_t sample = 0)
      : rng_(seed, static_cast<std::uint64_t>(domain), index, sample) {}
  float next1D() { return rng_.nextFloat(); }
  Vec2 next2D() {
    float a = rng_.nextFloat();
    return {a, rng_.nextFloat()};
  }

 private:
  framework::CounterRng rng_;
};

}  // namespace lighting
