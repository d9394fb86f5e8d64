#include "lighting/render/crop.h"

#include <charconv>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace lighting {

namespace {
constexpr int kMaxCoordinate = 16384;  // the largest film side
}  // namespace

std::string PixelRect::text() const {
  return std::to_string(x0) + "," + std::to_string(y0) + "," + std::to_string(x1) + "," + std::to_string(y1);
}

PixelRect parseCrop(const std::string& text, const std::string& what) {
  const auto fail = [&] {
    return std::runtime_error(what + " '" + text + "': expected x0,y0,x1,y1, four integers in [0, " +
                              std::to_string(kMaxCoordinate) + "] (pixels x0 <= x < x1, y0 <= y < y1)");
  };
  std::vector<int> values;
  const char* p = text.data();
  const char* end = text.data() + text.size();
  while (true) {
    if (p == end || *p < '0' || *p > '9') throw fail();  // no sign, no space, no empty field
    int v = 0;
    auto [next, ec] = std::from_chars(p, end, v);
    if (ec != std::errc() || v > kMaxCoordinate) throw fail();
    values.push_back(v);
    p = next;
    if (p == end) break;
    if (*p != ',') throw fail();
    ++p;
  }
  if (values.size() != 4) throw fail();
  return {values[0], values[1], values[2], values[3]};
}

void requireCropInFilm(const PixelRect& c, int width, int height, const std::string& what) {
  const std::string head = what + " '" + c.text() + "': ";
  if (c.x1 <= c.x0 || c.y1 <= c.y0)
    throw std::runtime_error(head + "empty or reversed (expected x0 < x1 and y0 < y1)");
  if (c.x0 < 0 || c.y0 < 0 || c.x1 > width || c.y1 > height)
    throw std::runtime_error(head + "outside the " + std::to_string(width) + "x" + std::to_string(height) +
                             " film (expected 0 <= x0 < x1 <= " + std::to_string(width) +
                             " and 0 <= y0 < y1 <= " + std::to_string(height) + ")");
}

}  // namespace lighting
