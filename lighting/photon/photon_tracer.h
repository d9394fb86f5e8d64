#pragma once
// The photon-tracing pass (Jensen 1996): photons leave the lights in proportion to their flux,
// bounce with Russian roulette and are sorted into the maps by the path they took:
//   direct   L D      first diffuse hit (for the shadow oracle and precomputed irradiance)
//   caustic  L S+ D   diffuse hit after only specular bounces
//   global   L .* D D diffuse hit after at least one diffuse bounce (indirect)
//   shadow   the first hit's ray continued through the surface (Jensen and Christensen 1995)
// Photon i's random numbers come from Sampler(seed, Photon, i) alone, and the records are
// concatenated in photon order, so the maps are the same for any number of threads or ranks.

#include <atomic>
#include <cstdint>
#include <vector>

#include "framework/distributed/comm.h"
#include "lighting/photon/photon.h"
#include "lighting/scene/scene.h"

namespace lighting {

struct TracedPhotons {
  std::vector<Photon> direct, caustic, global;
  std::vector<ShadowPhoton> shadow;
  std::uint64_t emitted = 0;
  std::uint64_t rays = 0;          // photon rays traced (bounces and shadow-photon rays)
  std::uint64_t specularHits = 0;  // photon hits on mirror or glass surfaces
  // Caustic-only tracing (only storeCaustic): photons emitted towards no mirror or glass
  // surface, which are not traced (photon_tracer.cpp, SpecularBounds).
  std::uint64_t culled = 0;
};

struct PhotonTraceOptions {
  std::int64_t photons = 0;  // photons emitted in all
  std::uint64_t seed = 0;
  int maxDepth = 32;  // segments, as in RenderOptions
  bool storeDirect = true, storeCaustic = true, storeGlobal = true, storeShadow = true;
  int shadowPhotonDepth = 4;
  const std::atomic<bool>* stop = nullptr;  // polled per block of photons (core/interrupt.h)
  // Over several ranks, each traces a contiguous range of the photon blocks and the ranks'
  // records are joined in rank order: every rank then holds the maps one process traces.
  const framework::Comm* comm = nullptr;
};

// Runs tbb::parallel_for inside the caller's arena. Throws Interrupted once options.stop is set.
TracedPhotons tracePhotons(const Scene& scene, const PhotonTraceOptions& options);
// The caustic photons alone (no direct, global or shadow record), for the integrators that trace
// no other map: ALA's caustic map and the guided path tracer's caustic guide.
TracedPhotons traceCausticPhotons(const Scene& scene, std::int64_t photons, std::uint64_t seed, int maxDepth,
                                  const std::atomic<bool>* stop, const framework::Comm* comm);

}  // namespace lighting
