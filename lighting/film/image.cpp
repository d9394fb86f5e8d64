#include "lighting/film/image.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "lighting/core/memory_budget.h"
#include "lighting/film/staged_outputs.h"

namespace lighting {

namespace {
// Straight to `path`: the callers stage it (StagedOutputs) or write one of their temporaries.
void writeWithOiio(const std::string& path, int width, int height, OIIO::TypeDesc type, const void* data,
                   const std::vector<std::string>& channelNames = {}) {
  auto out = OIIO::ImageOutput::create(path);  // format chosen by the extension
  if (!out) throw std::runtime_error("cannot write '" + path + "': " + OIIO::geterror());
  const int channels = channelNames.empty() ? 3 : static_cast<int>(channelNames.size());
  OIIO::ImageSpec spec(width, height, channels, type);
  if (!channelNames.empty()) spec.channelnames = channelNames;
  // OpenEXR's writer stamps the current time unless told a DateTime; a fixed one keeps the
  // file a pure function of the pixels (same seed, same bytes, whenever it is written).
  spec.attribute("DateTime", "1970:01:01 00:00:00");
  bool ok = out->open(path, spec) && out->write_image(type, data) && out->close();
  if (!ok) throw std::runtime_error("cannot write '" + path + "': " + out->geterror());
}

}  // namespace

float srgbEncode(float linear) {
  linear = std::clamp(linear, 0.0f, 1.0f);
  return linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

std::string replaceExtension(const std::string& path, const std::string& extension) {
  return std::filesystem::path(path).replace_extension(extension).string();
}

void writeImageTo(const std::string& file, const Image& image) {
  writeWithOiio(file, image.width, image.height, OIIO::TypeDesc::FLOAT, image.pixels.data());
}

void writePngSrgbTo(const std::string& file, const Image& image) {
  std::vector<std::uint8_t> bytes(image.pixels.size() * 3);
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      float v = image.pixels[i][c];
      bytes[3 * i + c] =
          static_cast<std::uint8_t>(std::lround(255.0f * srgbEncode(std::isfinite(v) ? v : 0.0f)));
    }
  writeWithOiio(file, image.width, image.height, OIIO::TypeDesc::UINT8, bytes.data());
}

void writeTextFileTo(const std::string& file, const std::string& text) {
  std::FILE* f = std::fopen(file.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write '" + file + "': " + std::strerror(errno));
  bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  int err = errno;
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) throw std::runtime_error("cannot write '" + file + "': " + std::strerror(err ? err : errno));
}

void writeImage(const std::string& path, const Image& image) {
  StagedOutputs out({path});
  writeImageTo(out.temporary(0), image);
  out.commit();
}

void writePngSrgb(const std::string& path, const Image& image) {
  StagedOutputs out({path});
  writePngSrgbTo(out.temporary(0), image);
  out.commit();
}

void writeExrChannels(const std::string& path, int width, int height, const std::vector<std::string>& names,
                      const std::vector<float>& data) {
  if (names.empty() || data.size() != static_cast<std::size_t>(width) * height * names.size())
    throw std::invalid_argument("writeExrChannels '" + path + "': " + std::to_string(data.size()) +
                                " values for " + std::to_string(names.size()) + " channels of " +
                                std::to_string(width) + "x" + std::to_string(height));
  StagedOutputs out({path});
  writeWithOiio(out.temporary(0), width, height, OIIO::TypeDesc::FLOAT, data.data(), names);
  out.commit();
}

void writeColourPng(const std::string& path, int width, int height,
                    const std::vector<std::array<float, 3>>& rgb) {
  if (rgb.size() != static_cast<std::size_t>(width) * height)
    throw std::invalid_argument("writeColourPng '" + path + "': wrong pixel count");
  std::vector<std::uint8_t> bytes(rgb.size() * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i)
    for (int c = 0; c < 3; ++c)
      bytes[3 * i + c] = static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(rgb[i][c], 0.0f, 1.0f)));
  StagedOutputs out({path});
  writeWithOiio(out.temporary(0), width, height, OIIO::TypeDesc::UINT8, bytes.data());
  out.commit();
}

Image readImage(const std::string& path) {
  // A directory, a FIFO or /dev/zero is refused before a reader blocks on it or reads forever.
  std::error_code ec;
  auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    throw std::runtime_error("cannot read image '" + path + "': no such file");
  if (!std::filesystem::is_regular_file(status))
    throw std::runtime_error("cannot read image '" + path + "': not a regular file");
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw std::runtime_error("cannot read image '" + path + "': " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.nchannels < 1) throw std::runtime_error("image '" + path + "' has no channels");
  // The header's size is checked before the pixels are allocated: a header may claim anything.
  if (spec.width < 1 || spec.height < 1 || spec.width > kMaxImageSide || spec.height > kMaxImageSide ||
      spec.nchannels > 64)
    throw std::runtime_error("image '" + path + "': its header claims " + std::to_string(spec.width) + "x" +
                             std::to_string(spec.height) + " pixels of " + std::to_string(spec.nchannels) +
                             " channels; at most " + std::to_string(kMaxImageSide) + " per side are read");
  requireMemory(static_cast<double>(spec.width) * spec.height * (spec.nchannels + 3) * sizeof(float),
                "image '" + path + "'");
  std::vector<float> data(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, data.data()))
    throw std::runtime_error("cannot read image '" + path + "': " + in->geterror());
  Image img(spec.width, spec.height);
  for (std::size_t i = 0; i < img.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) img.pixels[i][c] = data[i * spec.nchannels + std::min(c, spec.nchannels - 1)];
  in->close();
  return img;
}

void writeTextFile(const std::string& path, const std::string& text) {
  StagedOutputs out({path});
  writeTextFileTo(out.temporary(0), text);
  out.commit();
}

ImageError compareImages(const Image& test, const Image& reference) {
  if (test.width != reference.width || test.height != reference.height)
    throw std::invalid_argument("images differ in size: " + std::to_string(test.width) + "x" +
                                std::to_string(test.height) + " against " + std::to_string(reference.width) +
                                "x" + std::to_string(reference.height));
  ImageError e;
  double se = 0, rel = 0;
  std::int64_t counted = 0;
  for (std::size_t i = 0; i < test.pixels.size(); ++i) {
    const Rgb& a = test.pixels[i];
    const Rgb& r = reference.pixels[i];
    if (!isFinite(a) || !isFinite(r)) {
      ++e.nonfinitePixels;
      continue;
    }
    for (int c = 0; c < 3; ++c) {
      double d = static_cast<double>(a[c]) - r[c];
      se += d * d;
      rel += d * d / (static_cast<double>(r[c]) * r[c] + 1e-2);
    }
    ++counted;
  }
  if (counted > 0) {
    e.rmse = std::sqrt(se / (3.0 * counted));
    e.relmse = rel / (3.0 * counted);
  }
  return e;
}

}  // namespace lighting
