#include "lighting/app/registry.h"
#include "tests/bench/reference.h"

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "lighting/render/integrator.h"
#include "lighting/scene/scene.h"
#include "lighting/scene/scene_hash.h"

namespace bench {

std::string referenceCacheDir() {
  if (const char* env = std::getenv("ALA_REFERENCE_CACHE"); env && *env) return env;
  std::error_code ec;
  std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  std::filesystem::path dir = ec ? std::filesystem::current_path() : exe.parent_path();
  return (dir / "reference-cache").string();
}

lighting::Image referenceImage(const std::string& scenePath, int width, int height, int spp, int threads,
                               ReferenceInfo* info) {
  namespace fs = std::filesystem;
  const std::string stem = fs::path(scenePath).stem().string();
  const fs::path dir = referenceCacheDir();
  // The fingerprint leaves out the "render" object, but its max_depth changes the image.
  auto scene = lighting::loadScene(scenePath);
  const fs::path file =
      dir / (stem + "-" + lighting::sceneFingerprint(scenePath) + "-" + std::to_string(width) + "x" +
             std::to_string(height) + "-" + std::to_string(spp) + "spp-depth" +
             std::to_string(scene->defaults.maxDepth) + "-seed" + std::to_string(kReferenceSeed) + ".exr");
  ReferenceInfo local;
  ReferenceInfo& out = info ? *info : local;
  out.path = file.string();
  if (fs::exists(file)) {
    out.cached = true;
    return lighting::readImage(file.string());
  }
  std::cerr << "ala-bench: rendering the path-traced reference " << file << " (" << spp << " spp)\n";
  lighting::RenderOptions o;
  o.width = width;
  o.height = height;
  o.spp = spp;
  o.seed = kReferenceSeed;
  o.threads = threads;
  o.maxDepth = scene->defaults.maxDepth;
  o.progress = ::isatty(2);
  auto t0 = std::chrono::steady_clock::now();
  lighting::RenderResult r = lighting::makeIntegrator("path")->render(*scene, o);
  out.renderSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fs::create_directories(dir);
  lighting::writeImage(file.string(), r.image);  // atomic: temporary file, then rename
  return r.image;
}

}  // namespace bench
