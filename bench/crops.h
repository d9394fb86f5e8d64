#pragma once
// Judging an image on crops (`--judge-crops N --crop-size S`): a reference that can judge the
// top rungs of a ladder at 512x512 costs hours, so the reference is rendered only for N crops
// of SxS pixels (crop windows, lighting/render/crop.h) and each test image, rendered whole, is
// scored on the same pixels.
//
// The crops are a stratified sample of the image: a grid of N cells (columns x rows = N, the
// cells as square as the film allows), one crop per cell with its corner drawn uniformly over
// the cell from (bench seed, crop index). A crop that runs past its cell's right or bottom
// edge wraps around to the cell's left or top (it is then two or four rectangles of the film):
// so every pixel of a cell is in its crop with the same probability (S / cell width) x
// (S / cell height), and a crop's mean error is an unbiased estimate of its cell's. A crop kept
// inside its cell would see the cell's middle more often than its borders.
//
// The relMSE over the union of the crops' pixels estimates the image's relMSE; its standard
// error comes from the per-crop errors. With one crop per stratum the spread within a stratum
// cannot be seen from that stratum alone, so neighbouring cells are collapsed into groups of two
// (three for the last one when N is odd), as survey statisticians do:
//   var = 1 / N^2 * sum over groups g of k_g / (k_g - 1) * sum over i in g of (m_i - mean_g)^2,
// with m_i the crop's relMSE. It is conservative where the image's error changes from one cell
// to its neighbour (that change is counted as sampling noise). It measures the spread of the
// crops' errors, so it cannot show what no crop saw: an error made of rare bright outliers
// (fireflies) is underestimated by crops that miss them, and so is its standard error.

#include <cstdint>
#include <vector>

#include "lighting/film/image.h"
#include "lighting/render/crop.h"

namespace bench {

constexpr int kDefaultCropSize = 32;

struct JudgeCrop {
  lighting::PixelRect cell;  // the stratum
  int x = 0, y = 0;          // the crop's corner, inside the cell
  int size = 0;              // its side, at most the cell's
  // Film column of the crop's column i (0 <= i < size), and film row of its row j.
  int column(int i) const { return cell.x0 + (x - cell.x0 + i) % cell.width(); }
  int row(int j) const { return cell.y0 + (y - cell.y0 + j) % cell.height(); }
  // The crop's pixels as rectangles of the film: one, or two or four where it wraps.
  std::vector<lighting::PixelRect> pieces() const;
};

// `count` crops of `size` x `size` pixels on a jittered grid over a width x height film, in
// serpentine order (row 0 left to right, row 1 right to left, ...), so that crops 2k and 2k + 1
// lie in neighbouring cells. Throws std::invalid_argument naming --judge-crops and --crop-size
// when no grid of `count` cells has cells of at least `size` pixels each way.
std::vector<JudgeCrop> stratifiedCrops(int width, int height, int count, int size, std::uint64_t seed);

// The crops' pixels of `full`, each crop size x size in its own order (column(i), row(j)),
// stacked top to bottom into one image.
lighting::Image gatherCrops(const lighting::Image& full, const std::vector<JudgeCrop>& crops);
// Crop `k` of a stacked image of crops `side` x `side` (gatherCrops' layout).
lighting::Image stackedCrop(const lighting::Image& stacked, std::size_t k, int side);

// The standard error of the mean of `perCrop` (one value per crop, in stratifiedCrops' order)
// as an estimate of the image's mean: the collapsed strata of this file's comment. 0 for fewer
// than two crops (no estimate).
double stratifiedStderr(const std::vector<double>& perCrop);

}  // namespace bench
