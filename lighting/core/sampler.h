#pragma once
// The renderer's random numbers, the one random-number type of lighting/: counter-based, keyed
// by (seed, domain, index, sample), so a pixel's, a photon's or an agent's numbers never depend
// on which thread computes it.

#include "framework/core/random.h"
#include "lighting/core/sampling.h"

namespace lighting {

// Separates the random streams of different uses of the same index.
enum class RandomDomain : std::uint64_t { Camera = 1, Photon = 2, Irradiance = 3, Agent = 4, Bench = 5 };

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

}  // namespace lighting
