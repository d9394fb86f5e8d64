#pragma once
// A setting with a few named choices: an enum whose values, in order, are spelled by `names` in
// JSON. The settings are read into the enum once (AlaSettings::fromJson), and the code compares
// enum values; the names appear only where the settings are read and written.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "framework/core/strict_json.h"

namespace lighting {

template <typename Enum, std::size_t N>
struct Choices {
  std::array<std::string_view, N> names;

  std::string_view name(Enum e) const { return names[static_cast<std::size_t>(e)]; }
  std::optional<Enum> parse(std::string_view text) const {
    for (std::size_t i = 0; i < N; ++i)
      if (names[i] == text) return static_cast<Enum>(i);
    return std::nullopt;
  }
  // The error message for a name that is none of them: expected "a" or "b", got "c".
  std::string mismatch(std::string_view text) const {
    std::string out = "expected ";
    for (std::size_t i = 0; i < N; ++i) {
      if (i > 0) out += i + 1 == N ? " or " : ", ";
      out += "\"" + std::string(names[i]) + "\"";
    }
    return out + ", got \"" + std::string(text) + "\"";
  }
};

// The choice `text` names, read from the key `key` of a settings object; an InputError at that key
// naming the choices when it is none of them.
template <typename Enum, std::size_t N>
void choose(const framework::json::Node& object, const char* key, const std::string& text,
            const Choices<Enum, N>& choices, Enum& field) {
  const std::optional<Enum> e = choices.parse(text);
  if (!e) object.at(key).fail(choices.mismatch(text));
  field = *e;
}

}  // namespace lighting
