// Fuzz target: the OBJ path of the scene loader (the line check, tinyobjloader, the face and
// vertex checks, the transform and the ranges after it, Embree). The input is the OBJ file of a
// fixed scene that names it as a mesh with a transform; any input must end in a Scene or an
// InputError: no crash, no Embree abort, no sanitizer report.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "framework/core/strict_json.h"
#include "lighting/app/registry.h"

namespace {
struct ScratchDir {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ala-fuzz-obj-" + std::to_string(::getpid()));
  ScratchDir() {
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "scene.json") << R"({
  "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov": 40},
  "film": {"width": 8, "height": 8},
  "materials": [{"name": "white", "type": "diffuse", "albedo": [0.5, 0.5, 0.5]}],
  "lights": [{"name": "bulb", "type": "point", "position": [0, 2, 2], "intensity": [1, 1, 1]}],
  "shapes": [{"name": "m", "type": "mesh", "file": "input.obj", "material": "white", "smooth_normals": true,
              "transform": {"scale": 2, "rotate": [10, 20, 30], "translate": [0, 0, -1]}}]
})";
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ScratchDir scratch;
  static const std::string scene = (scratch.dir / "scene.json").string();
  {
    std::ofstream(scratch.dir / "input.obj", std::ios::binary)
        .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    auto s = lighting::loadScene(scene);
    (void)s->bounds();
  } catch (const framework::json::InputError&) {
  }
  return 0;
}
