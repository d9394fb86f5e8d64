#pragma once
// The one place where a scene and the overrides of a command line (or of a benchmark) become
// the RenderOptions of a render: every override that is not given takes the scene's value
// (its film size and its render.spp, render.seed, render.max_depth, render.crop). `ala render`, the
// background of `ala show`, the members of `ala sweep` and every run of `ala-bench` go
// through it, so a new render setting is read from the scene here and nowhere else.

#include <cstdint>
#include <optional>

#include "lighting/ala/swarm.h"
#include "lighting/render/integrator.h"
#include "lighting/scene/scene.h"

namespace lighting {

struct RenderOverrides {
  std::optional<int> width, height, spp, maxDepth;
  std::optional<std::uint64_t> seed;
  int threads = 0;        // 0: all cores
  bool progress = false;  // progress bar on stderr
  // --crop; not given: the scene's render.crop, unless sceneCrop is false (the benchmarks
  // choose their own crops and render whole films otherwise).
  std::optional<PixelRect> crop;
  bool sceneCrop = true;
};

// Throws std::runtime_error naming --crop (or the scene file's render.crop) and its value when
// the crop leaves the film of the final width and height.
RenderOptions renderOptions(const Scene& scene, const RenderOverrides& overrides);

// The swarm that `ala show`, `ala ludd` and `ala simulate` cast: --agents, else the scene's
// render.agents, else the ALA integrator's default (kDefaultAlaAgents, lighting/ala/ala_settings.h),
// so the three commands and `ala render --integrator ala` cast the same number of agents by
// default; with the command's seed and threads.
AlaSwarmOptions swarmOptions(const Scene& scene, std::optional<std::int64_t> agentsFlag, std::uint64_t seed,
                             int threads);

}  // namespace lighting
