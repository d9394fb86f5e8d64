#include "lighting/scene/scene_hash.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "framework/core/strict_json.h"

namespace lighting {

namespace {
std::uint64_t fnv1a(const std::string& bytes, std::uint64_t h) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001B3ull;
  }
  return h;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

std::string sceneFingerprint(const std::string& scenePath) {
  auto doc = framework::json::Document::fromFile(scenePath);
  nlohmann::json root = doc.root().raw();
  // What changes the picture, not how it is rendered: the film size, render defaults and
  // description are left out (a reference records its own size and sample count).
  if (root.is_object())
    for (const char* key : {"film", "render", "description"}) root.erase(key);
  std::uint64_t h = fnv1a(root.dump(), 0xCBF29CE484222325ull);
  std::filesystem::path base = std::filesystem::path(scenePath).parent_path();
  if (root.is_object() && root.contains("shapes") && root["shapes"].is_array())
    for (const auto& shape : root["shapes"])
      if (shape.is_object() && shape.contains("file") && shape["file"].is_string()) {
        std::filesystem::path p = shape["file"].get<std::string>();
        h = fnv1a(readAll((p.is_absolute() ? p : base / p).string()), h);
      }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace lighting
