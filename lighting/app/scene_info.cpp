#include "lighting/app/scene_info.h"

#include "lighting/scene/scene_hash.h"

namespace lighting {

nlohmann::json sceneInfo(const Scene& scene, const std::string& path) {
  nlohmann::json lights = nlohmann::json::array();
  for (const auto& l : scene.lights) lights.push_back(l.name());
  const Bounds3& b = scene.bounds();
  return {{"scene", path.empty() ? nlohmann::json() : nlohmann::json(path)},
          {"fingerprint", path.empty() ? nlohmann::json() : nlohmann::json(sceneFingerprint(path))},
          {"width", scene.width},
          {"height", scene.height},
          {"materials", scene.materials.size()},
          {"shapes", scene.shapes.size()},
          {"triangles", scene.triangleCount()},
          {"lights", lights},
          {"has_specular", scene.hasSpecular()},
          {"bounds", {{b.lo.x, b.lo.y, b.lo.z}, {b.hi.x, b.hi.y, b.hi.z}}},
          {"bvh_bytes", scene.bvhBytes()}};
}

}  // namespace lighting
