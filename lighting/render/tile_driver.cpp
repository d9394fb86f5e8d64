#include "lighting/render/tile_driver.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <stdexcept>
#include <string>

#include "lighting/core/memory_budget.h"
#include "lighting/render/progress_bar.h"

namespace lighting {

struct TileDriver::Arena {
  explicit Arena(int threads) : arena(threads) {}
  tbb::task_arena arena;
};

void TileDriver::requireFilmFits(const RenderOptions& options) {
  if (options.crop) requireCropInFilm(*options.crop, options.width, options.height, "--crop");
  // The sums (3 doubles per pixel) and the image (3 floats) both live at the end: of the crop's
  // pixels when there is one.
  const PixelRect pixels = options.pixels();
  const double count = static_cast<double>(pixels.width()) * pixels.height();
  const std::string size = std::to_string(pixels.width()) + "x" + std::to_string(pixels.height());
  requireMemory(count * (3 * sizeof(double) + sizeof(Rgb)),
                options.crop ? "--crop " + options.crop->text() + ": the film of " + size + " pixels"
                             : "--width " + std::to_string(options.width) + " --height " +
                                   std::to_string(options.height) + ": the film");
  if (options.aovs.any())
    requireMemory(count * (AovFilm::kSlots * sizeof(double) + (AovFilm::kSlots + 3) * sizeof(float)),
                  "--aov: the AOV layers of " + size + " pixels");
}

TileDriver::TileDriver(const RenderOptions& options) : options_(options), region_(options.pixels()) {
  requireFilmFits(options);
  // Only rank 0 draws the progress of its own tiles (the others would write over it).
  if (options.comm && !options.comm->isRoot()) options_.progress = false;
  threads_ = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  arena_ = std::make_unique<Arena>(threads_);
  sums_.assign(static_cast<std::size_t>(region_.width()) * region_.height() * 3, 0.0);
  if (options.aovs.any()) aovs_ = std::make_unique<AovFilm>(region_.width(), region_.height(), options.aovs);
}

TileDriver::~TileDriver() = default;

void TileDriver::executeImpl(const std::function<void()>& f) { arena_->arena.execute(f); }

RayCounts TileDriver::addSamples(const Scene& scene, const SampleEstimator& estimator, int firstSample,
                                 int count) {
  const int width = options_.width, height = options_.height;
  std::vector<int> tiles;  // this rank's
  for (int tile = 0; tile < tileCount(); ++tile)
    if (ownsTile(tile)) tiles.push_back(tile);
  const int tileCount = static_cast<int>(tiles.size());
  tbb::enumerable_thread_specific<RayCounts> counts;
  std::atomic<int> skipped{0};
  ProgressBar progress(options_.progress, tileCount);
  arena_->arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<int>(0, tileCount, 1),
        [&](const tbb::blocked_range<int>& range) {
          RayCounts& local = counts.local();
          for (int t = range.begin(); t != range.end(); ++t) {
            if (options_.stop && options_.stop->load(std::memory_order_relaxed)) {
              ++skipped;
              continue;
            }
            int x0, y0, x1, y1;
            tileBounds(tiles[static_cast<std::size_t>(t)], x0, y0, x1, y1);
            for (int y = y0; y < y1; ++y)
              for (int x = x0; x < x1; ++x) {
                // Keyed by the full film's pixel index, so that a crop draws the same numbers.
                std::uint64_t pixel = static_cast<std::uint64_t>(y) * width + x;
                const std::size_t at = slot(x, y);
                double* sum = &sums_[3 * at];
                // The pixel's positions: a scrambled (0,2)-sequence, stratified over its samples
                // (and over every power-of-two prefix of them), its scramble keyed by the pixel.
                const std::uint64_t scramble =
                    framework::CounterRng(options_.seed, static_cast<std::uint64_t>(RandomDomain::Camera),
                                          pixel, ~std::uint64_t{0})
                        .nextU64();
                for (int s = firstSample; s < firstSample + count; ++s) {
                  Sampler sampler(options_.seed, RandomDomain::Camera, pixel, static_cast<std::uint64_t>(s));
                  const Vec2 jitter = sobol2D(static_cast<std::uint32_t>(s), scramble);
                  Ray ray = scene.camera.generateRay(x + jitter.x, y + jitter.y, width, height);
                  ++local.camera;
                  Rgb L;
                  if (aovs_) {  // this sample's own counts: its decisions, for the layers
                    RayCounts one;
                    L = estimator.Li(scene, ray, sampler, one);
                    aovs_->addSample(at, scene, ray, one);
                    local.add(one);
                  } else {
                    L = estimator.Li(scene, ray, sampler, local);
                  }
                  if (!isFinite(L)) {  // counted and reported, never averaged into the image
                    ++local.nonfiniteSamples;
                    continue;
                  }
                  for (int c = 0; c < 3; ++c) sum[c] += L[c];
                }
              }
            progress.tick();
          }
        },
        tbb::simple_partitioner());
  });
  tilesSkipped_ += skipped.load();
  RayCounts total;
  counts.combine_each([&](const RayCounts& c) { total.add(c); });
  if (options_.comm && options_.comm->distributed()) gatherTiles(total, skipped.load());
  return total;
}

bool TileDriver::ownsTile(int tile) const {
  return !options_.comm || tile % options_.comm->size() == options_.comm->rank();
}

void TileDriver::tileBounds(int tile, int& x0, int& y0, int& x1, int& y1) const {
  const int tilesX = (region_.width() + kTileSize - 1) / kTileSize;
  x0 = region_.x0 + (tile % tilesX) * kTileSize;
  y0 = region_.y0 + (tile / tilesX) * kTileSize;
  x1 = std::min(x0 + kTileSize, region_.x1);
  y1 = std::min(y0 + kTileSize, region_.y1);
}

// Each pixel belongs to one rank, which computed its whole sum: rank 0 copies the sums (the
// film's and the AOV layers'), so the film and the layers are the ones a single process
// computes, bit for bit.
void TileDriver::gatherTiles(RayCounts& counts, int skipped) {
  const framework::Comm& comm = *options_.comm;
  struct Plane {
    double* data;
    std::size_t perPixel;
  };
  std::vector<Plane> planes{{sums_.data(), 3}};
  if (aovs_) planes.push_back({aovs_->sums(), AovFilm::kSlots});
  // Every row of every tile of `rank`, plane by plane, in tile order: the blob's layout.
  auto forEachRow = [&](int rank, auto&& row) {
    for (int tile = rank; tile < tileCount(); tile += comm.size()) {
      int x0, y0, x1, y1;
      tileBounds(tile, x0, y0, x1, y1);
      for (const Plane& plane : planes)
        for (int y = y0; y < y1; ++y)
          row(plane.data + plane.perPixel * slot(x0, y), plane.perPixel * static_cast<std::size_t>(x1 - x0));
    }
  };
  std::vector<double> mine;
  forEachRow(comm.rank(), [&](const double* row, std::size_t n) { mine.insert(mine.end(), row, row + n); });
  framework::ByteWriter out;
  out.put(counts).put<std::int32_t>(skipped).putVector(mine);
  std::vector<framework::Bytes> all = comm.gather(out.bytes());
  for (int rank = 1; rank < static_cast<int>(all.size()); ++rank) {
    framework::ByteReader in(all[static_cast<std::size_t>(rank)]);
    counts.add(in.get<RayCounts>());
    tilesSkipped_ += in.get<std::int32_t>();
    std::vector<double> theirs;
    in.appendVector(theirs);
    std::size_t at = 0;
    forEachRow(rank, [&](double* row, std::size_t n) {
      if (at + n > theirs.size())
        throw std::runtime_error("rank " + std::to_string(rank) + " sent too few pixels");
      std::copy_n(theirs.data() + at, n, row);
      at += n;
    });
  }
}

int TileDriver::tileCount() const {
  return ((region_.width() + kTileSize - 1) / kTileSize) * ((region_.height() + kTileSize - 1) / kTileSize);
}

std::vector<AovLayer> TileDriver::aovLayers(int samples, const DecisionGroup& decisions) const {
  return aovs_ ? aovs_->layers(samples, decisions) : std::vector<AovLayer>{};
}

Image TileDriver::image(int samples) const {
  Image img(region_.width(), region_.height());
  for (std::size_t i = 0; i < img.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) img.pixels[i][c] = static_cast<float>(sums_[3 * i + c] / samples);
  return img;
}

}  // namespace lighting
