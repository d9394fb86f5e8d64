// Fuzz target: the scene loader (lighting::loadScene: strict JSON, ranges, meshes, Embree).
// Any input must end in a Scene or an InputError (std::invalid_argument for a settings error
// of an integrator): no crash, no Embree abort, no sanitizer report.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "framework/core/strict_json.h"
#include "lighting/app/registry.h"

namespace {
// A private directory for the input and the meshes it may name, removed at exit.
struct ScratchDir {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ala-fuzz-scene-" + std::to_string(::getpid()));
  ScratchDir() {
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "tri.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ScratchDir scratch;
  static const std::string path = (scratch.dir / "scene.json").string();
  {
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    auto scene = lighting::loadScene(path);
    (void)scene->bounds();
  } catch (const framework::json::InputError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
