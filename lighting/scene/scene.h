#pragma once
// A loaded scene: camera, film size, materials, shapes, lights and render defaults, plus the
// Embree acceleration structure over all visible geometry (area lights included).

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lighting/core/math.h"
#include "lighting/scene/camera.h"
#include "lighting/scene/light.h"
#include "lighting/scene/material.h"

namespace framework::json {
class Node;
}

namespace lighting {

enum class ShapeKind { Mesh, Sphere, Quad };

struct Shape {
  std::string name;
  ShapeKind kind = ShapeKind::Mesh;
  int material = -1;
  int light = -1;  // index into Scene::lights when the shape is an area light's surface
  // Mesh and quad (a quad is 4 positions and one face).
  std::vector<Vec3> positions;
  std::vector<std::uint32_t> indices;  // 3 per triangle (mesh) or 4 (quad)
  std::vector<Vec3> normals;           // per vertex, optional (smooth shading)
  // Sphere.
  Vec3 center;
  float radius = 0;

  std::size_t triangleCount() const { return kind == ShapeKind::Mesh ? indices.size() / 3 : 0; }
  std::size_t bytes() const {
    return positions.size() * sizeof(Vec3) + indices.size() * sizeof(std::uint32_t) +
           normals.size() * sizeof(Vec3);
  }
};

struct SurfaceHit {
  float t = kInfinity;
  Vec3 p;   // hit position (reprojected onto spheres)
  Vec3 ng;  // unit geometric normal (outward for spheres, right-handed for faces)
  Vec3 ns;  // unit shading normal, on the same side as ng
  int shape = -1;
  int material = -1;
  int light = -1;
  std::uint32_t primitive = 0;
};

// Defaults for `ala render`; the command line overrides each of them.
struct RenderDefaults {
  std::string integrator = "path";
  int spp = 16;
  std::uint64_t seed = 0;
  int maxDepth = 32;
  // Scene-wide defaults of the integrators' count settings (pm and ala photons, ala agents);
  // absent: each integrator's own default.
  std::optional<std::int64_t> photons, agents;
  // "render.crop": [x0, y0, x1, y1], the pixels of the film to render (a crop window,
  // lighting/render/crop.h); absent: the whole film.
  std::optional<std::array<int, 4>> crop;
  // Per-integrator settings objects ("render.pm": {...}), validated when the scene loads (by
  // the schema given to Scene::load) and read again when the integrator is created.
  std::map<std::string, nlohmann::json> integratorSettings;
};

class Accel;

// What a scene's "render" object may name: the integrators and a check of each one's settings
// object ("render.pm": {...}). The scene layer knows no integrator; the program passes the
// registry's schema (lighting/app/registry.h: loadScene), so settings are validated when the
// scene loads.
struct RenderSettingsSchema {
  std::vector<std::string> integrators;
  // Reads `settings` strictly (InputError at its path); called for each settings object present.
  std::function<void(const std::string& integrator, const framework::json::Node& settings)> validate;
};

class Scene {
 public:
  Scene();
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  // Loads and validates a JSON scene file (see docs/scene-format.md) and builds the BVH.
  // Throws framework::json::InputError naming the file and JSON path of any problem.
  static std::unique_ptr<Scene> load(const std::string& path, const RenderSettingsSchema& schema);
  // The same from the text of a scene file: errors name `name` as the file, and mesh files are
  // found relative to `baseDir` (a scene built in memory, e.g. from a Python dict).
  static std::unique_ptr<Scene> fromText(const std::string& text, const std::string& name,
                                         const std::string& baseDir, const RenderSettingsSchema& schema);

  // Builds the Embree scene; called by load(), or by code that assembles a scene by hand.
  void commit();

  bool intersect(const Ray& ray, SurfaceHit& hit) const;
  bool occluded(const Ray& ray) const;

  // Rays leaving a surface: the origin is pushed off the surface along the geometric normal,
  // by an amount proportional to the coordinates' magnitude, so it holds at any scene scale.
  Ray spawnRay(const SurfaceHit& hit, const Vec3& direction) const;
  // A shadow ray from a surface point to a point on a light (stopping just short of it).
  Ray spawnRayTo(const SurfaceHit& hit, const Vec3& target) const;
  float offsetFor(const Vec3& p) const;

  // Light selection proportional to emitted flux.
  int sampleLight(float u, float& pmf) const;
  float lightPmf(int light) const { return lightPmf_[static_cast<std::size_t>(light)]; }

  const Bounds3& bounds() const { return bounds_; }
  float radius() const { return radius_; }  // bounding-sphere radius of all geometry
  bool hasSpecular() const;                 // any mirror or glass surface
  std::size_t bvhBytes() const;             // bytes Embree allocated for this scene
  std::size_t geometryBytes() const;        // our own copies of vertices and indices
  std::size_t triangleCount() const;
  const Accel& accel() const { return *accel_; }  // the Embree scene, for benchmarks

  std::string sourceFile;
  // The OBJ files the scene read, with the JSON path that names each (for the output check
  // of `ala render`: no output may overwrite an input).
  struct InputFile {
    std::string jsonPath, file;
  };
  std::vector<InputFile> meshFiles;
  std::string description;  // free text from the file's optional "description"
  Camera camera;
  int width = 256, height = 256;
  RenderDefaults defaults;
  std::vector<Material> materials;
  std::vector<Shape> shapes;
  std::vector<Light> lights;

 private:
  std::unique_ptr<Accel> accel_;
  Bounds3 bounds_;
  float radius_ = 1.0f;
  std::vector<float> lightCdf_, lightPmf_;
};

}  // namespace lighting
