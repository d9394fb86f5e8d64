#pragma once
// What `--integrator ala-path` builds its guide field from besides the lights' agents
// (ala_path_integrator.h): the camera's points, and the agents' cast itself, optionally in two
// parts, the second guided towards where the camera sees.

#include <cstdint>
#include <vector>

#include "lighting/ala/casting.h"
#include "lighting/ala/guide_field.h"
#include "lighting/render/integrator.h"

namespace lighting {

// Where the camera's paths meet diffuse surfaces: one path per `stride` x `stride` pixels of the
// full film (its centre jittered), followed through mirrors and glass and by cosine sampling
// over `vertices` diffuse vertices, each of which is a point. The sites they make let the guide
// and the roulette reach surfaces no agent landed on.
std::vector<GuideField::SurfacePoint> cameraPoints(const Scene& scene, const RenderOptions& o, int stride,
                                                   int vertices);

// The agents of `co` (over options.comm's ranks if it has one). With 0 < guided < co.agents, the
// paper's "force photon casting in importance direction": co.agents - guided of them cast first,
// then `guided` whose emission favours the directions of the first cast's agents that landed in
// a voxel (edge `cellWorld`) holding one of the camera's `points` (emissionGuide); each cast's
// agents weighted by its share of the casts (two unbiased estimates of the flux density,
// averaged).
CastResult castForGuide(const Scene& scene, const RenderOptions& options, CastOptions co, std::int64_t guided,
                        const std::vector<GuideField::SurfacePoint>& points, float cellWorld);

}  // namespace lighting
