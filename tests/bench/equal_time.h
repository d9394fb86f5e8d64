#pragma once
// The path tracer given a wall-time budget, in progressive passes (distinct seeds, averaged by
// sample count): one 1-spp pass measures the time per sample, each further pass takes the
// samples that fit in half the remaining budget, until not one sample fits; the overshoot is
// therefore at most one sample's time. Shared by `ala-bench pm` and `ala-bench ala`.

#include "lighting/render/integrator.h"

namespace bench {

struct PathRun {
  lighting::Image image;
  double seconds = 0;
  int spp = 0, passes = 0;
};

PathRun pathAtEqualTime(const lighting::Scene& scene, lighting::RenderOptions o, double budget);

}  // namespace bench
