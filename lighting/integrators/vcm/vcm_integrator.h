#pragma once
// The bidirectional integrators (docs/bidirectional.md), one core in the manner of SmallVCM:
//   bdpt  bidirectional path tracing: every (s, t) technique (camera paths that hit a light,
//         next-event estimation, connections of a camera vertex to a light sub-path's vertices,
//         light tracing to the camera), weighted by the power heuristic through the recursive
//         quantities of Georgiev's "Implementing Vertex Connection and Merging";
//   vcm   the same plus vertex merging with every light vertex within a radius that shrinks
//         iteration by iteration (Georgiev et al. 2012, alpha 0.75).
// Each iteration (one per spp) traces one light sub-path per pixel (or render.<name>.light_paths
// of them: bidir_settings.h; light_paths.h), indexes
// their vertices (vcm, vertex_grid.h), then runs the camera side through the TileDriver
// (camera_paths.h). The film is the TileDriver's sums plus the light tracer's, both summed in a
// fixed order: the same seed gives the same bytes whatever the thread count and rank count (the
// ranks share each iteration's light blocks and split its tiles, docs/distributed.md).

#include <cstdint>
#include <vector>

#include "lighting/integrators/vcm/bidir_settings.h"
#include "lighting/integrators/vcm/bidir_vertex.h"
#include "lighting/render/integrator.h"

namespace lighting {

class BidirIntegrator : public Integrator {
 public:
  BidirIntegrator(BidirSettings settings, bool merging);
  std::string name() const override { return merging_ ? "vcm" : "bdpt"; }
  nlohmann::json settings() const override { return settings_.toJson(merging_); }
  // The film and the light vertices must fit.
  void preflight(const Scene& scene, const RenderOptions& options,
                 const SettingOrigin& origin) const override;
  RenderResult render(const Scene& scene, const RenderOptions& options) override;
  // Several crop windows of the width x height film rendered at once: each iteration's light
  // sub-paths are traced once and every window's camera side connects to and merges with them,
  // so N windows cost one light side, not N. Window k's result is the image of windows[k]
  // (each a PixelRect of the film, checked as --crop is), byte-identical to a render of that
  // crop alone with the same settings; options.crop is not read. Every result carries the
  // render's statistics (with "windows", their bounds, when there are several); AOV layers only
  // for a single window.
  std::vector<RenderResult> renderWindows(const Scene& scene, const RenderOptions& options,
                                          const std::vector<PixelRect>& windows);

  bool merging() const { return merging_; }

 private:
  // Light sub-paths per iteration: the setting, or one per pixel of the film.
  std::uint32_t lightPaths(const RenderOptions& options) const;

  BidirSettings settings_;
  Strategy strategy_;
  bool merging_;
};

// Vertex connection and merging.
class VcmIntegrator : public BidirIntegrator {
 public:
  explicit VcmIntegrator(BidirSettings settings = {}) : BidirIntegrator(std::move(settings), true) {}
};

}  // namespace lighting
