#pragma once
// A linear RGB float image, its files (EXR through OpenImageIO, plus a tone-mapped sRGB PNG),
// and the error metrics of docs/results.md.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "lighting/core/math.h"

namespace lighting {

struct Image {
  int width = 0, height = 0;
  std::vector<Rgb> pixels;  // row-major, top row first

  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h, Rgb(0.0f)) {}
  Rgb& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
  const Rgb& at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
  std::size_t bytes() const { return pixels.size() * sizeof(Rgb); }
};

// Writes a linear float EXR (any extension OpenImageIO knows; .exr in practice). The file is
// written to a temporary name beside the target and renamed (StagedOutputs), so a failed or
// interrupted write never leaves a half-written image. Throws std::runtime_error with OIIO's
// message.
void writeImage(const std::string& path, const Image& image);
// Writes an 8-bit sRGB PNG: linear values clamped to [0, 1], then the sRGB transfer curve.
void writePngSrgb(const std::string& path, const Image& image);
// The same three writers straight to `file`, for a temporary that a StagedOutputs stages
// (several outputs committed together).
void writeImageTo(const std::string& file, const Image& image);
void writePngSrgbTo(const std::string& file, const Image& image);
void writeTextFileTo(const std::string& file, const std::string& text);
// Writes a float EXR of any channels, interleaved per pixel (data: width * height * names.size()
// values). Names as OpenEXR layers use them: "R", "G", "B", then "albedo.R", "depth.Z",
// "oracle.shadow_traced", ... (`oiiotool --info -v` lists them). Atomic as writeImage.
void writeExrChannels(const std::string& path, int width, int height, const std::vector<std::string>& names,
                      const std::vector<float>& data);
// Writes an 8-bit PNG of display colours in [0, 1] (no transfer curve: colours are codes).
void writeColourPng(const std::string& path, int width, int height,
                    const std::vector<std::array<float, 3>>& rgb);
// The sRGB transfer curve of a linear value, clamped to [0, 1] first.
float srgbEncode(float linear);
// The largest side readImage reads (twice the largest film): a header may claim any size.
inline constexpr int kMaxImageSide = 32768;
// Reads any image OpenImageIO reads, as linear float RGB (the first three channels). Refuses a
// path that is not a regular file and a header larger than kMaxImageSide per side.
Image readImage(const std::string& path);

// `path` with its extension replaced (out/cornell.exr -> out/cornell.png).
std::string replaceExtension(const std::string& path, const std::string& extension);
// Writes `text` atomically (temporary file, then rename).
void writeTextFile(const std::string& path, const std::string& text);

struct ImageError {
  double rmse = 0;
  double relmse = 0;                 // mean of (x - r)^2 / (r^2 + 1e-2) over pixels and channels
  std::int64_t nonfinitePixels = 0;  // pixels with a NaN or Inf channel in either image
};
// Throws std::invalid_argument if the sizes differ. Non-finite pixels are left out of the
// means and counted.
ImageError compareImages(const Image& test, const Image& reference);

}  // namespace lighting
