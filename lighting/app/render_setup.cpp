#include "lighting/app/render_setup.h"

#include "lighting/ala/ala_settings.h"

namespace lighting {

RenderOptions renderOptions(const Scene& scene, const RenderOverrides& overrides) {
  RenderOptions o;
  o.width = overrides.width.value_or(scene.width);
  o.height = overrides.height.value_or(scene.height);
  o.spp = overrides.spp.value_or(scene.defaults.spp);
  o.seed = overrides.seed.value_or(scene.defaults.seed);
  o.maxDepth = overrides.maxDepth.value_or(scene.defaults.maxDepth);
  o.threads = overrides.threads;
  o.progress = overrides.progress;
  if (overrides.crop) {
    o.crop = overrides.crop;
    requireCropInFilm(*o.crop, o.width, o.height, "--crop");
  } else if (scene.defaults.crop && overrides.sceneCrop) {
    // Read against the scene's film when it loaded; checked again against --width/--height.
    const std::array<int, 4>& c = *scene.defaults.crop;
    o.crop = PixelRect{c[0], c[1], c[2], c[3]};
    requireCropInFilm(*o.crop, o.width, o.height, scene.sourceFile + ": render.crop");
  }
  return o;
}

AlaSwarmOptions swarmOptions(const Scene& scene, std::optional<std::int64_t> agentsFlag, std::uint64_t seed,
                             int threads) {
  AlaSwarmOptions o;
  o.agents = agentsFlag.value_or(scene.defaults.agents.value_or(kDefaultAlaAgents));
  o.seed = seed;
  o.threads = threads;
  return o;
}

}  // namespace lighting
