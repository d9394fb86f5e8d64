#pragma once
// What both sub-paths of the bidirectional estimators carry from vertex to vertex: the
// scattering at a vertex with the densities MIS needs, the recursive MIS quantities of
// Georgiev's "Implementing Vertex Connection and Merging" (2012, tech. rep.: dVCM, dVC, dVM),
// the densities of the scene's lights in the area and solid-angle measures, and the which
// techniques a run uses (all of them, MIS-weighted, or one family alone, unweighted).
// docs/bidirectional.md writes the recursion out.

#include <string>

#include "lighting/core/math.h"
#include "lighting/core/sampler.h"
#include "lighting/render/bsdf.h"
#include "lighting/scene/camera.h"
#include "lighting/scene/scene.h"

namespace lighting {

// The power heuristic (exponent 2) applied to a density or a ratio of densities.
inline float mis(float x) { return x * x; }

// The scattering at one sub-path vertex: its surface, its material and the direction back to
// the sub-path's previous vertex.
struct VertexBsdf {
  const Material* material = nullptr;
  SurfaceHit hit;
  Vec3 wo;                 // unit, towards the sub-path's previous vertex
  float continuation = 0;  // Russian roulette: the probability of scattering on from here

  bool delta() const { return material->isSpecular(); }
  float cosWo() const { return std::fabs(dot(hit.ns, wo)); }
};

// Russian roulette's continuation probability at a material: its largest reflectance, at most
// 1. It depends on the vertex alone (not on the throughput), so that the reverse densities MIS
// needs include it exactly.
float continuationProbability(const Material& m);

// f * |cos| towards wi, with the solid-angle densities of sampling wi from wo (dirPdf) and wo
// from wi (revPdf), both times the vertex's continuation probability.
struct BsdfEval {
  Rgb fCos;
  float cos = 0;  // |cos(n_s, wi)|
  float dirPdf = 0, revPdf = 0;
  bool black() const { return isBlack(fCos) || !(cos > 0); }
};
BsdfEval evaluate(const VertexBsdf& v, const Vec3& wi);

// A sub-path's state after its current vertex (tech. rep. section 5.1).
struct SubPathState {
  Rgb throughput{1.0f};
  int length = 1;  // segments from the sub-path's origin (light or camera) to its current vertex
  float dVCM = 0, dVC = 0, dVM = 0;
};

// The per-iteration constants of the MIS weights (tech. rep. (20)-(22)): eta = pi r^2 N with N
// light sub-paths per iteration; the factors are 0 for the technique kind a run does not use.
struct MisFactors {
  float lightPaths = 1;       // N
  float vmWeight = 0;         // mis(eta) when merging
  float vcWeight = 0;         // mis(1 / eta) when connecting
  float vmNormalization = 0;  // 1 / eta: merging's density-estimation kernel
  float radius = 0;           // merging radius of this iteration
  static MisFactors of(float lightPaths, float radius, bool connect, bool merge);
};

// Completes the MIS quantities at a vertex reached through a segment of `distance` arriving
// with |cos| `cosIn` (tech. rep. (31)-(36), their second half).
void arrive(SubPathState& state, float distance, float cosIn);

// Samples the next direction at a non-emitting vertex, applies Russian roulette and updates the
// throughput and the MIS quantities (tech. rep. (31)-(36), their first half; a delta lobe:
// (53)-(55)). False when the sub-path ends.
bool scatter(const VertexBsdf& v, Sampler& sampler, TransportMode mode, const MisFactors& factors,
             SubPathState& state, Vec3& wi);

// The scene's lights as the bidirectional weights see them. Densities exclude the light's
// selection probability (Scene::lightPmf), which the caller multiplies in.
// Area density with which next-event estimation from `receiver` picks `onLight` (normal `n`);
// 1 for a point light (a delta in position).
float lightDirectAreaPdf(const Light& light, const Vec3& receiver, const Vec3& onLight, const Vec3& n);
// Density of emitting a ray from a point of the light with |cos| `cosAtLight` to its normal:
// position (area) times direction (solid angle), as Light::sampleEmission draws it.
float lightEmissionPdf(const Light& light, float cosAtLight);

// The pinhole camera as the light tracer sees it: the image plane at the distance where a pixel
// has area 1, so that the density of a pixel position is 1.
struct ImagePlane {
  const Camera* camera = nullptr;
  int width = 0, height = 0;
  float distance = 1;
  ImagePlane(const Camera& c, int w, int h);
  // Solid-angle density of a camera ray at |cos| `cosAtCamera` to the optical axis.
  float solidAnglePdf(float cosAtCamera) const {
    return distance * distance / (cosAtCamera * cosAtCamera * cosAtCamera);
  }
};

// Which techniques contribute. "mis": every one, MIS-weighted (the estimator). For tests, one
// family alone with weight 1, each converging on its own to the paths it can sample:
//   "s=K"  every technique with K light vertices (K = 0: camera paths that hit a light; 1:
//          next-event estimation; K >= 2: a light sub-path's vertex K - 1 connected to the
//          camera or to a camera vertex),
//   "t=K"  every technique with K camera vertices (K = 1: light tracing),
//   "merge" merging at the first camera vertex alone (vcm).
// (s, t) counts vertices as Veach does: the light and the camera positions included.
struct Strategy {
  enum class Kind { Mis, FixedS, FixedT, Merge } kind = Kind::Mis;
  int k = 0;
  // Parses the setting; throws std::invalid_argument with the expected form.
  static Strategy parse(const std::string& text, bool merging);
  std::string text() const;
  bool weighted() const { return kind == Kind::Mis; }
  // Whether a fixed family holds the connection technique (s, t).
  bool selects(int s, int t) const { return kind == Kind::FixedS ? s == k : kind == Kind::FixedT && t == k; }
};

}  // namespace lighting
