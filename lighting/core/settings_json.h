#pragma once
// Reading and writing a settings struct through one table of its fields. A settings type lists
// every field once, by JSON name and range, in a visitFields(settings, visitor) function; fromJson
// visits it with a SettingsReader (strict: each key optional, its value checked, InputError at
// its path) and toJson with a SettingsWriter (every field, floats as their shortest text), so the
// two directions can never disagree. Used by PmSettings and AlaSettings.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

#include "framework/core/strict_json.h"
#include "lighting/core/float_text.h"

namespace lighting {

struct SettingsReader {
  const framework::json::Node& object;
  void flag(const char* key, bool& field) {
    if (auto n = object.find(key)) field = n->boolean();
  }
  void integer(const char* key, int& field, int lo, int hi) {
    if (auto n = object.find(key)) field = static_cast<int>(n->integerInRange(lo, hi));
  }
  void count(const char* key, std::int64_t& field, std::int64_t lo, std::int64_t hi) {
    if (auto n = object.find(key)) field = n->integerInRange(lo, hi);
  }
  void number(const char* key, float& field, double lo, double hi) {
    if (auto n = object.find(key)) field = static_cast<float>(n->numberInRange(lo, hi, "a number"));
  }
  void text(const char* key, std::string& field) {
    if (auto n = object.find(key)) field = n->string();
  }
};

struct SettingsWriter {
  nlohmann::json& out;
  void flag(const char* key, const bool& field) { out[key] = field; }
  void integer(const char* key, const int& field, int, int) { out[key] = field; }
  void count(const char* key, const std::int64_t& field, std::int64_t, std::int64_t) { out[key] = field; }
  void number(const char* key, const float& field, double, double) { out[key] = shortestDouble(field); }
  void text(const char* key, const std::string& field) { out[key] = field; }
};

}  // namespace lighting
