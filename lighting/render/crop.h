#pragma once
// Crop windows: a rectangle of pixels of the full film (pbrt's cropwindow, in pixels), rendered
// alone with the random streams of the full image, so that the path tracer's crop is the same
// pixels as its full render, byte for byte (lighting/render/tile_driver.h).

#include <string>

namespace lighting {

// The pixels x0 <= x < x1, y0 <= y < y1 of a film.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  bool operator==(const PixelRect&) const = default;
  // "x0,y0,x1,y1", the form --crop takes.
  std::string text() const;
};

// "x0,y0,x1,y1": four decimal integers in [0, 16384] separated by commas, nothing else. Throws
// std::runtime_error "<what> '<text>': expected ..." otherwise.
PixelRect parseCrop(const std::string& text, const std::string& what);

// Throws std::runtime_error "<what> 'x0,y0,x1,y1': ..." when the rectangle is empty or reversed
// (x1 <= x0 or y1 <= y0) or leaves a width x height film.
void requireCropInFilm(const PixelRect& crop, int width, int height, const std::string& what);

}  // namespace lighting
