#pragma once
// Helpers shared by the benchmarks. pathAtEqualTime: the path tracer given a wall-time budget, in progressive
// passes (distinct seeds, averaged by sample count): one 1-spp pass measures the time per sample, each
// further pass takes the samples that fit in half the remaining budget, until not one sample fits; the
// overshoot is therefore at most one sample's time. Shared by `ala-bench pm` and `ala-bench ala`.

#include <nlohmann/json.hpp>

#include <string>

#include "lighting/render/integrator.h"

namespace bench {

struct PathRun {
  lighting::Image image;
  double seconds = 0;
  int spp = 0, passes = 0;
};

// The render options every benchmark starts from: its size, samples and threads, seed 1,
// the scene's depth. Photon and agent counts are integrator settings (countOverrides).
lighting::RenderOptions benchOptions(const lighting::Scene& scene, int width, int height, int spp,
                                     int threads);
// {"photons": n} and/or {"agents": n} for the integrators that take them; 0 leaves the scene's.
nlohmann::json countOverrides(const std::string& integrator, std::int64_t photons, std::int64_t agents = 0);

PathRun pathAtEqualTime(const lighting::Scene& scene, lighting::RenderOptions o, double budget);

}  // namespace bench
