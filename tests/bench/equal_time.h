#pragma once
// Helpers shared by the benchmarks. pathAtEqualTime: the path tracer given a wall-time budget, in progressive
// passes (distinct seeds, averaged by sample count): one 1-spp pass measures the time per sample, each
// further pass takes the samples that fit in half the remaining budget, until not one sample fits; the
// overshoot is therefore at most one sample's time. Shared by `ala-bench pm` and `ala-bench ala`.

#include "lighting/render/integrator.h"

namespace bench {

struct PathRun {
  lighting::Image image;
  double seconds = 0;
  int spp = 0, passes = 0;
};

// The render options every benchmark starts from: its size, samples and threads, seed 1,
// the scene's depth, `photons` (or the scene's when <= 0) and the default agent count.
lighting::RenderOptions benchOptions(const lighting::Scene& scene, int width, int height, int spp,
                                     int threads, std::int64_t photons = 0);

PathRun pathAtEqualTime(const lighting::Scene& scene, lighting::RenderOptions o, double budget);

}  // namespace bench
