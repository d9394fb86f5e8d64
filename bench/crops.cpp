#include "bench/crops.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "lighting/core/sampler.h"

namespace bench {

namespace {
// The stream of the crops' positions within the bench seed (RandomDomain::Bench).
constexpr std::uint64_t kCropStream = 0xC409;

// Cell `i` of `cells` along a side of `extent` pixels: [lo, hi).
void cellBounds(int i, int cells, int extent, int& lo, int& hi) {
  lo = static_cast<int>(static_cast<std::int64_t>(i) * extent / cells);
  hi = static_cast<int>(static_cast<std::int64_t>(i + 1) * extent / cells);
}
}  // namespace

std::vector<lighting::PixelRect> JudgeCrop::pieces() const {
  // Along each axis: [x, min(x + size, cell end)) and, when it wraps, [cell start, the rest).
  auto spans = [&](int at, int lo, int hi) {
    std::vector<std::pair<int, int>> s{{at, std::min(at + size, hi)}};
    if (at + size > hi) s.push_back({lo, lo + (at + size - hi)});
    return s;
  };
  std::vector<lighting::PixelRect> rects;
  for (const auto& [y0, y1] : spans(y, cell.y0, cell.y1))
    for (const auto& [x0, x1] : spans(x, cell.x0, cell.x1)) rects.push_back({x0, y0, x1, y1});
  return rects;
}

std::vector<JudgeCrop> stratifiedCrops(int width, int height, int count, int size, std::uint64_t seed) {
  const std::string what = "--judge-crops " + std::to_string(count) + " --crop-size " + std::to_string(size);
  if (count < 1 || size < 1) throw std::invalid_argument(what + ": expected at least one crop of a pixel");
  // The factor pair columns x rows = count whose cells fit the crops and are the most square.
  int columns = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int c = 1; c <= count; ++c) {
    if (count % c != 0) continue;
    const int r = count / c;
    if (width / c < size || height / r < size) continue;
    const double skew =
        std::abs(std::log((static_cast<double>(width) / c) / (static_cast<double>(height) / r)));
    if (skew < best) {
      best = skew;
      columns = c;
    }
  }
  if (columns == 0)
    throw std::invalid_argument(what + ": no grid of " + std::to_string(count) + " cells over the " +
                                std::to_string(width) + "x" + std::to_string(height) +
                                " film has cells of at least " + std::to_string(size) +
                                " pixels each way (fewer or smaller crops)");
  const int rows = count / columns;
  std::vector<JudgeCrop> crops;
  for (int row = 0; row < rows; ++row)
    for (int k = 0; k < columns; ++k) {
      const int column = row % 2 == 0 ? k : columns - 1 - k;  // serpentine: neighbours in turn
      JudgeCrop c;
      c.size = size;
      cellBounds(column, columns, width, c.cell.x0, c.cell.x1);
      cellBounds(row, rows, height, c.cell.y0, c.cell.y1);
      framework::CounterRng rng(seed, static_cast<std::uint64_t>(lighting::RandomDomain::Bench), kCropStream,
                                crops.size());
      c.x = c.cell.x0 + static_cast<int>(rng.nextBelow(static_cast<std::uint64_t>(c.cell.width())));
      c.y = c.cell.y0 + static_cast<int>(rng.nextBelow(static_cast<std::uint64_t>(c.cell.height())));
      crops.push_back(c);
    }
  return crops;
}

lighting::Image gatherCrops(const lighting::Image& full, const std::vector<JudgeCrop>& crops) {
  if (crops.empty()) throw std::invalid_argument("gatherCrops: no crop");
  const int side = crops.front().size;
  lighting::Image out(side, side * static_cast<int>(crops.size()));
  for (std::size_t k = 0; k < crops.size(); ++k) {
    const JudgeCrop& c = crops[k];
    if (c.size != side || c.cell.x1 > full.width || c.cell.y1 > full.height)
      throw std::invalid_argument("gatherCrops: crop " + std::to_string(k) + " is not a " +
                                  std::to_string(side) + "-pixel crop of the " + std::to_string(full.width) +
                                  "x" + std::to_string(full.height) + " image");
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i)
        out.pixels[(k * side + static_cast<std::size_t>(j)) * side + i] =
            full.pixels[static_cast<std::size_t>(c.row(j)) * full.width + c.column(i)];
  }
  return out;
}

lighting::Image stackedCrop(const lighting::Image& stacked, std::size_t k, int side) {
  lighting::Image out(stacked.width, side);
  const std::size_t n = static_cast<std::size_t>(stacked.width) * side;
  if ((k + 1) * n > stacked.pixels.size())
    throw std::invalid_argument("stackedCrop: no crop " + std::to_string(k));
  std::copy_n(stacked.pixels.begin() + static_cast<std::ptrdiff_t>(k * n), n, out.pixels.begin());
  return out;
}

double stratifiedStderr(const std::vector<double>& m) {
  const std::size_t n = m.size();
  if (n < 2) return 0;
  double variance = 0;
  // Groups of two neighbours; an odd last crop joins the group before it.
  for (std::size_t start = 0; start < n;) {
    const std::size_t size = n - start == 3 ? 3 : 2;
    double mean = 0;
    for (std::size_t i = start; i < start + size; ++i) mean += m[i];
    mean /= static_cast<double>(size);
    double squares = 0;
    for (std::size_t i = start; i < start + size; ++i) squares += (m[i] - mean) * (m[i] - mean);
    variance += static_cast<double>(size) / static_cast<double>(size - 1) * squares;
    start += size;
  }
  return std::sqrt(variance) / static_cast<double>(n);
}

}  // namespace bench
