#pragma once
// A fingerprint of a scene's content: its JSON (without "film", "render" and "description",
// which do not change what the scene looks like) and the bytes of every mesh it names.
// Cached reference images carry it, so a changed scene never meets a stale reference.

#include <string>

namespace lighting {

// 16 hex digits (FNV-1a 64 over the canonical JSON, then each mesh file in order). Throws
// framework::json::InputError if the scene file cannot be read or parsed.
std::string sceneFingerprint(const std::string& scenePath);

}  // namespace lighting
