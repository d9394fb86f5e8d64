#pragma once
// ALA casting (paper 4.2). Agents leave the lights as photons do (light chosen by flux, the
// emitted distribution of positions and directions). At every surface a ray meets, an agent
// is stored, and a clone continues straight through the surface, like a shadow photon: so
// agents exist in occluded zones, and each one knows how many surfaces lie between it and the
// light (`crossings`, 0 for the first hit). The agents of one ray form its light path, a chain
// ordered by crossings (the `light_path` chain graph of the model, grouped by `path`).
//
// "When hitting a surface an ALA acts like both a photon and a shadow photon": besides the
// clone that passes through, the agent that a light ray stores at its first surface is also
// reflected as a photon would be (Russian roulette on the albedo's largest component, a
// cosine-distributed direction on the side it arrived from), and the reflected agent is
// stored where it lands, and so on for up to `maxBounces` reflections. So agents reach the
// surfaces that only indirect light reaches (a ceiling above a downward lamp, a room lit
// through a doorway), where the renderer's gather rays will ask them. A reflected agent has
// `bounces` > 0, starts a light path of its own (`path` = index + bounces x casts) and has no
// clones (it knows nothing of what lies between it and the light).
//
// Agents are stored on diffuse surfaces only (the oracle is asked at diffuse points); mirror
// and glass surfaces still count as crossings, as they block shadow rays. A ray stops at an
// emitter, when it leaves the scene, or after `maxCrossings` surfaces.
// Cast i takes every random number from Sampler(seed, Agent, i), and casts are joined in
// index order, so the agents do not depend on the thread count.

#include <atomic>
#include <cstdint>
#include <vector>

#include "lighting/core/sampling.h"
#include "lighting/scene/scene.h"

namespace lighting {

struct CastAgent {
  Vec3 position;
  Vec3 normal;  // unit, on the side the ray arrived from (facing the light)
  std::int32_t light = -1;
  std::int64_t path = -1;      // cast index: the agents of one ray share it
  std::int32_t crossings = 0;  // surfaces crossed between the light and this agent
  float lightDistance = 0;     // length of the ray from the light to here
  std::int32_t bounces = 0;    // reflections between the light and this agent (0: cast directly)
  // The light the agent carries, as a photon would: the unit direction back along the ray that
  // brought it (towards the light or the surface it was reflected from), and its flux (W,
  // already divided by the casts). A clone carries none (0): it is not light, only a crossing.
  Vec3 wi{0.0f};
  Rgb power{0.0f};
};

// Surfaces one agent ray is followed through (casting) and one penumbra ray counts (sensors):
// the one default of both, named here.
constexpr int kMaxCrossings = 8;
// Reflections an agent is followed through (Russian roulette usually ends it sooner).
constexpr int kMaxAgentBounces = 3;

// An emission guided in primary sample space: per light, the cumulative probabilities of the
// cells x cells cells of the two random numbers that draw an emission's direction (an empty list:
// that light's emission is not guided). A cast drawn in cell c carries its flux divided by the
// cell's density, cells^2 x P_c, so that the agents' flux density stays an unbiased estimate
// whatever the probabilities (all of them above 0).
struct EmissionGuide {
  int cells = 8;
  std::vector<std::vector<float>> cdf;  // per light: cells x cells, the cell (i, j) at i x cells + j
  // Maps the random numbers u of an emission's direction to the guided ones; `density` is their
  // density over the unit square (1 for a light not guided).
  Vec2 map(int light, Vec2 u, float& density) const;
};

// The random numbers cast `index` of a cast with this seed draws its direction from (castAgents
// draws them so, before any guide maps them).
Vec2 castDirectionNumbers(std::uint64_t seed, std::int64_t index);

struct CastOptions {
  std::int64_t agents = 50000;  // rays cast in all (the paper's 50,000)
  std::uint64_t seed = 0;
  const EmissionGuide* guide = nullptr;     // or null: every light's emission as the light's own
  int maxCrossings = kMaxCrossings;         // surfaces one ray is followed through
  int maxBounces = kMaxAgentBounces;        // reflections of the first-hit agent (0: none)
  const std::atomic<bool>* stop = nullptr;  // polled per block of casts (core/interrupt.h)
  // The casts [first, end) of the `agents` (end < 0: to the last), for a split over ranks:
  // the results of consecutive ranges joined in order (appendCasts) are the whole cast's.
  std::int64_t first = 0, end = -1;
};

struct CastResult {
  std::vector<CastAgent> agents;  // in (path, crossings) order
  std::uint64_t cast = 0;         // rays cast
  std::uint64_t rays = 0;         // ray segments traced
  std::vector<std::uint64_t> castPerLight;
};

// Runs tbb::parallel_for in the caller's arena. Throws Interrupted once options.stop is set.
CastResult castAgents(const Scene& scene, const CastOptions& options);
// Appends the casts of the range after `all`'s (castPerLight sized as the scene's lights).
void appendCasts(CastResult& all, CastResult&& part);

}  // namespace lighting
