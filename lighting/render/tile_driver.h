#pragma once
// The pixel loop every integrator shares: the image cut into 16x16 tiles, the tiles run in
// parallel in a TBB arena of the requested thread count, each pixel's samples drawn in order
// from counter-based random numbers keyed by (seed, pixel, sample), summed in double and
// written once. So an image does not depend on the thread count, and a progressive
// integrator can add samples pass by pass (sample ranges) to the same sums.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "framework/distributed/comm.h"
#include "lighting/core/sampler.h"
#include "lighting/film/image.h"
#include "lighting/render/aov.h"
#include "lighting/render/crop.h"
#include "lighting/scene/scene.h"

namespace lighting {

// What every integrator shares; each integrator's own parameters (photon and agent counts
// among them) are its settings (Integrator::settings()).
struct RenderOptions {
  int width = 256, height = 256;
  int spp = 16;
  std::uint64_t seed = 0;
  int threads = 0;  // 0: all cores
  int maxDepth = 32;
  bool progress = false;  // progress bar on stderr
  // When set (a SIGINT, see lighting/film/staged_outputs.h), the workers stop at the next tile
  // boundary: the tiles done keep all their samples, the others stay black.
  const std::atomic<bool>* stop = nullptr;
  AovSelection aovs;  // extra per-pixel layers (aov.h); none by default
  // The ranks the render is split over (docs/distributed.md); none: this process alone. Each
  // rank computes the tiles it owns (round robin by tile index) and rank 0 gathers the film.
  const framework::Comm* comm = nullptr;
  // The pixels rendered (a crop window, crop.h), in the coordinates of the width x height film;
  // none: the whole film. The camera, each pixel's random streams and the integrators'
  // preparation stay those of the full film; the image (and its AOV layers) is the crop's size.
  std::optional<PixelRect> crop;
  // The crop, or the whole film.
  PixelRect pixels() const { return crop.value_or(PixelRect{0, 0, width, height}); }
};

// Per-thread counters, summed after the pixel loop. With AOVs on, the driver also keeps one per
// sample, so the decisions recorded here become per-pixel layers (aov.h): the estimators'
// own record, taken where they decide, not a re-implementation.
struct RayCounts {
  std::uint64_t camera = 0, shadow = 0, indirect = 0;
  std::uint64_t shadowSkipped = 0;  // shadow rays an oracle answered without tracing
  std::uint64_t nonfiniteSamples = 0;
  // The oracle's answers among shadowSkipped (estimateDirect records them).
  std::uint64_t shadowVisible = 0, shadowOccluded = 0;
  // The integrator's own decisions, counted by their index in its decision group
  // (Integrator::decisionGroup, aov.h), recorded by the integrator where it decides.
  std::array<std::uint64_t, kDecisionCounters> decisions{};
  void recordDecision(std::size_t index) { ++decisions[index]; }
  void add(const RayCounts& o) {
    camera += o.camera;
    shadow += o.shadow;
    indirect += o.indirect;
    shadowSkipped += o.shadowSkipped;
    nonfiniteSamples += o.nonfiniteSamples;
    shadowVisible += o.shadowVisible;
    shadowOccluded += o.shadowOccluded;
    for (std::size_t k = 0; k < kDecisionCounters; ++k) decisions[k] += o.decisions[k];
  }
  std::uint64_t total() const { return camera + shadow + indirect; }
};

// Radiance arriving at the camera along a ray: what an integrator supplies to the driver.
class SampleEstimator {
 public:
  virtual ~SampleEstimator() = default;
  virtual Rgb Li(const Scene& scene, const Ray& ray, Sampler& sampler, RayCounts& counts) const = 0;
};

class TileDriver {
 public:
  static constexpr int kTileSize = 16;

  // Refuses a film that cannot fit in memory (before anything is allocated). The tiles cover
  // options.pixels() (the crop, else the whole film) from its corner.
  explicit TileDriver(const RenderOptions& options);
  // Throws std::runtime_error naming --width/--height (or --aov, or --crop) when the film cannot
  // fit, or naming --crop when the crop is empty or leaves the film.
  static void requireFilmFits(const RenderOptions& options);
  ~TileDriver();
  TileDriver(const TileDriver&) = delete;
  TileDriver& operator=(const TileDriver&) = delete;

  int threads() const { return threads_; }
  // Runs `f` inside the driver's arena (preparation passes use the same threads).
  template <typename F>
  void execute(F&& f) {
    executeImpl(std::function<void()>(std::forward<F>(f)));
  }

  // Adds samples [firstSample, firstSample + count) of every pixel to the running sums (RGB per
  // pixel, double) and returns the rays they traced. Samples that come out NaN or infinite are
  // counted in nonfiniteSamples and left out of the sums. Over several ranks (options.comm),
  // each rank adds the samples of its own tiles, then rank 0 receives the other ranks' tiles
  // (their whole sums so far, and their AOV layers' sums) and every rank's counts: on rank 0 the sums and the
  // counts returned are those of the whole image, on the others those of their own tiles.
  RayCounts addSamples(const Scene& scene, const SampleEstimator& estimator, int firstSample, int count);
  // The sums divided by `samples` (the image after that many samples per pixel), of the size of
  // options.pixels().
  Image image(int samples) const;
  // Tiles of the image, and tiles that addSamples skipped because options.stop was set.
  int tileCount() const;
  int tilesSkipped() const { return tilesSkipped_; }
  // Whether this rank computes `tile` (every tile without a Comm).
  bool ownsTile(int tile) const;
  // The AOV layers asked for in the options, after `samples` samples per pixel (empty if none);
  // the oracle layer's decision channels are named after `decisions` (the integrator's group).
  std::vector<AovLayer> aovLayers(int samples, const DecisionGroup& decisions) const;

 private:
  void executeImpl(const std::function<void()>& f);
  // Rank 0 receives the other ranks' tiles and adds their counts (of this call) to `counts` and
  // their skipped tiles to tilesSkipped_ (options.comm).
  void gatherTiles(RayCounts& counts, int skipped);
  // The pixel rectangle [x0, x1) x [y0, y1) of a tile, in full-film coordinates.
  void tileBounds(int tile, int& x0, int& y0, int& x1, int& y1) const;

  // Index of full-film pixel (x, y) in the sums (and the AOV film): row-major over region_.
  std::size_t slot(int x, int y) const {
    return static_cast<std::size_t>(y - region_.y0) * static_cast<std::size_t>(region_.width()) +
           static_cast<std::size_t>(x - region_.x0);
  }

  RenderOptions options_;
  PixelRect region_;  // options_.pixels()
  int threads_ = 1;
  struct Arena;
  std::unique_ptr<Arena> arena_;
  std::vector<double> sums_;  // 3 per pixel of region_, row-major
  int tilesSkipped_ = 0;
  std::unique_ptr<AovFilm> aovs_;
};

}  // namespace lighting
