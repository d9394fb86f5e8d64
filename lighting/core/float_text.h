#pragma once
// A float as the double with the shortest decimal text that reads back as the same float, so
// that JSON written from float settings says 0.9, not 0.8999999761581421.

#include <charconv>
#include <cstdlib>

namespace lighting {

inline double shortestDouble(float value) {
  char text[32];
  auto result = std::to_chars(text, text + sizeof text - 1, value);
  *result.ptr = '\0';
  return std::strtod(text, nullptr);
}

}  // namespace lighting
