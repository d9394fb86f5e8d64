#pragma once
// The summary of a loaded scene that `ala info` prints and Python's Scene.info() returns: its
// film, counts, lights, bounds, BVH bytes and, for a scene read from a file, the fingerprint of
// its content (lighting/scene/scene_hash.h).

#include <nlohmann/json.hpp>

#include <string>

#include "lighting/scene/scene.h"

namespace lighting {

// `path` empty: a scene that was not read from a file (its "scene" and "fingerprint" are null).
nlohmann::json sceneInfo(const Scene& scene, const std::string& path);

}  // namespace lighting
