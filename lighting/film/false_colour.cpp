#include "lighting/film/false_colour.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lighting {

std::array<float, 3> falseColour(double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  auto ramp = [](double x) { return static_cast<float>(std::clamp(x, 0.0, 1.0)); };
  return {ramp(std::min(4 * t - 1.5, -4 * t + 4.5)), ramp(std::min(4 * t - 0.5, -4 * t + 3.5)),
          ramp(std::min(4 * t + 0.5, -4 * t + 2.5))};
}

std::array<float, 3> divergingColour(double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, -1.0, 1.0);
  const float a = static_cast<float>(std::fabs(t));
  return t >= 0 ? std::array<float, 3>{1.0f, 1.0f - a, 1.0f - a}
                : std::array<float, 3>{1.0f - a, 1.0f - a, 1.0f};
}

int colourBarRows(int height) { return std::max(4, height / 16); }

namespace {
// The picture, then the bar: colour(u) for u in [0, 1] from left to right.
template <typename Colour>
void writeWithBar(const std::string& path, int width, int height, const std::vector<double>& values,
                  Colour colour) {
  const int rows = colourBarRows(height);
  std::vector<std::array<float, 3>> rgb(static_cast<std::size_t>(width) * (height + rows));
  for (std::size_t p = 0; p < static_cast<std::size_t>(width) * height; ++p)
    rgb[p] = colour(values[p], false);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < width; ++x)
      rgb[static_cast<std::size_t>(height + y) * width + x] =
          colour(width > 1 ? static_cast<double>(x) / (width - 1) : 0.5, true);
  writeColourPng(path, width, height + rows, rgb);
}
}  // namespace

void writeFalseColourPng(const std::string& path, int width, int height, const std::vector<double>& values,
                         double lo, double hi) {
  if (values.size() != static_cast<std::size_t>(width) * height)
    throw std::invalid_argument("writeFalseColourPng '" + path + "': wrong value count");
  const double span = hi > lo ? hi - lo : 1.0;
  writeWithBar(path, width, height, values,
               [&](double v, bool bar) { return falseColour(bar ? v : (v - lo) / span); });
}

DifferenceImage signedDifference(const Image& test, const Image& reference, std::optional<double> scale) {
  if (test.width != reference.width || test.height != reference.height)
    throw std::invalid_argument("difference: the images differ in size (" + std::to_string(test.width) + "x" +
                                std::to_string(test.height) + " and " + std::to_string(reference.width) +
                                "x" + std::to_string(reference.height) + ")");
  if (scale && !(*scale > 0)) throw std::invalid_argument("--scale: expected a number > 0");
  DifferenceImage d;
  d.width = test.width;
  d.height = test.height;
  d.values.resize(test.pixels.size());
  double sumAbs = 0;
  std::size_t finite = 0;
  for (std::size_t p = 0; p < test.pixels.size(); ++p) {
    d.values[p] = static_cast<double>(luminance(test.pixels[p])) - luminance(reference.pixels[p]);
    if (!std::isfinite(d.values[p])) continue;
    sumAbs += std::fabs(d.values[p]);
    d.maxAbs = std::max(d.maxAbs, std::fabs(d.values[p]));
    ++finite;
  }
  d.meanAbs = finite > 0 ? sumAbs / static_cast<double>(finite) : 0.0;
  d.scale = scale ? *scale : (d.maxAbs > 0 ? d.maxAbs : 1.0);
  return d;
}

void writeDifferencePng(const std::string& path, const DifferenceImage& d) {
  writeWithBar(path, d.width, d.height, d.values,
               [&](double v, bool bar) { return divergingColour(bar ? 2 * v - 1 : v / d.scale); });
}

}  // namespace lighting
