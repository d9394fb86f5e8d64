#pragma once
// False-colour pictures of scalar fields (AOV shares, depth, LUDD, differences), each with its
// scale: a colour bar appended below the picture, from the scale's low end (left) to its high
// end (right), and the scale itself returned to the caller, who prints it.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "lighting/film/image.h"

namespace lighting {

// t in [0, 1]: blue, cyan, green, yellow, red (clamped; NaN is blue).
std::array<float, 3> falseColour(double t);
// t in [-1, 1]: blue (-1), white (0), red (+1) (clamped; NaN is white).
std::array<float, 3> divergingColour(double t);

// Rows of the colour bar appended below a width x height picture: max(4, height / 16).
int colourBarRows(int height);

// Writes `values` (width x height, row-major) in false colour from `lo` (blue) to `hi` (red),
// with the colour bar below: the PNG is width x (height + colourBarRows(height)).
void writeFalseColourPng(const std::string& path, int width, int height, const std::vector<double>& values,
                         double lo, double hi);

struct DifferenceImage {
  int width = 0, height = 0;
  std::vector<double> values;  // luminance(test) - luminance(reference), per pixel
  double scale = 0;            // the colour bar spans [-scale, +scale]
  double meanAbs = 0, maxAbs = 0;
};
// The signed luminance difference test - reference; `scale` defaults to the largest |difference|
// (1 if the images are equal). Throws std::invalid_argument if the sizes differ or scale <= 0.
DifferenceImage signedDifference(const Image& test, const Image& reference, std::optional<double> scale = {});
// Blue where test < reference, white where equal, red where test > reference, saturated at
// +-scale; the colour bar below runs from -scale (left) to +scale (right).
void writeDifferencePng(const std::string& path, const DifferenceImage& diff);

}  // namespace lighting
