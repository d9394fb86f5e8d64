#pragma once
// Converged path-traced reference images for the benchmarks, cached as EXR files so that each
// is rendered once per scene content, size and sample count. The cache key is the scene's
// content fingerprint (its JSON without film/render, plus every mesh it names: see
// lighting/scene/scene_hash.h), so editing the scene or a mesh regenerates the reference.
//
// Cache folder: $ALA_REFERENCE_CACHE if set, else reference-cache/ beside the ala-bench binary.

#include <string>

#include "lighting/film/image.h"

namespace bench {

struct ReferenceInfo {
  std::string path;     // the cached EXR
  bool cached = false;  // true if it was read from the cache, false if rendered now
  double renderSeconds = 0;
};

// Seed of every reference render: distinct from the seeds the benchmarks render with.
constexpr unsigned kReferenceSeed = 7919;

lighting::Image referenceImage(const std::string& scenePath, int width, int height, int spp, int threads,
                               ReferenceInfo* info = nullptr);

std::string referenceCacheDir();

}  // namespace bench
