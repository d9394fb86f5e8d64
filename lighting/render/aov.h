#pragma once
// Arbitrary output variables: per-pixel layers written beside the image (`ala render --aov`),
// into the same multi-layer EXR and as one false-colour PNG each.
//   albedo   R G B    reflectance of the first surface the camera ray meets (0 on a miss)
//   normal   X Y Z    its unit shading normal, world space (0 on a miss)
//   depth    Z        distance from the camera to it (0 on a miss)
//   oracle   shares of the decisions taken in the pixel (each group sums to 1 where the pixel
//            took any such decision, else every channel of the group is 0):
//              shadow_traced, shadow_visible, shadow_occluded     every shadow question of
//                direct lighting (estimateDirect): traced, or answered visible / occluded by
//                the integrator's shadow oracle (direct_light.h)
//              <prefix>_<decision>, ...     the integrator's own decision group
//                (Integrator::decisionGroup), one channel per decision; none when the
//                integrator declares no group
// Albedo, normal and depth come from the camera ray's first hit, found by the driver (one more
// ray per sample, not counted in the statistics); the oracle layers are the decisions the
// estimators record in their RayCounts, which the driver keeps per sample when AOVs are on.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "lighting/film/image.h"
#include "lighting/scene/scene.h"

namespace lighting {

struct RayCounts;

// The generic per-pixel decision counters every RayCounts keeps (RayCounts::decisions).
inline constexpr std::size_t kDecisionCounters = 4;

// A group of decisions an integrator takes at one kind of point, named for the oracle layer: the
// integrator declares it (Integrator::decisionGroup) and records each decision where it takes
// it, by its index in `decisions`, with RayCounts::recordDecision. The render layer knows the
// group only by these names.
struct DecisionGroup {
  std::string prefix;                  // e.g. the question decided; empty with no decisions
  std::vector<std::string> decisions;  // at most kDecisionCounters, in the order of their indices
  // The oracle layer's channel of each decision, "<prefix>_<decision>"; throws std::logic_error
  // when the group has more decisions than there are counters.
  std::vector<std::string> channels() const;
};

struct AovSelection {
  bool albedo = false, normal = false, depth = false, oracle = false;
  bool any() const { return albedo || normal || depth || oracle; }
  // "albedo,normal,depth,oracle" in any order and subset, or "all"; throws std::invalid_argument
  // naming a bad entry.
  static AovSelection parse(const std::string& list);
};

struct AovLayer {
  std::string name;                   // albedo, normal, depth, oracle
  std::vector<std::string> channels;  // e.g. R G B; the EXR names them <name>.<channel>
  std::vector<float> values;          // per pixel, channels.size() values, row-major
  float at(std::size_t pixel, std::size_t channel) const { return values[pixel * channels.size() + channel]; }
};

// The running per-pixel sums of the layers; one pixel is written by one task.
class AovFilm {
 public:
  AovFilm(int width, int height, AovSelection selection);
  // One sample of `pixel`: its camera ray and the decisions its estimate recorded.
  void addSample(std::size_t pixel, const Scene& scene, const Ray& cameraRay, const RayCounts& sample);
  // The layers after `samples` samples per pixel; the oracle layer names its decision channels
  // after `decisions`, the group the integrator recorded.
  std::vector<AovLayer> layers(int samples, const DecisionGroup& decisions) const;

  // Sums per pixel: albedo 3, normal 3, depth 1, shadow 3, the decision counters.
  static constexpr int kSlots = 10 + static_cast<int>(kDecisionCounters);
  // The sums, kSlots per pixel, row-major (the tile driver gathers them over ranks).
  double* sums() { return sums_.data(); }

 private:
  int width_, height_;
  AovSelection selection_;
  std::vector<double> sums_;
};

// Writes the image and its layers into one EXR (channels R, G, B, then <layer>.<channel>) and,
// beside it, one PNG per layer: <stem>.albedo.png (sRGB), <stem>.normal.png ((n + 1) / 2),
// <stem>.depth.png (false colour, 0 to the farthest depth), <stem>.oracle.<channel>.png (false
// colour, share 0 blue to 1 red); the false-colour ones carry their colour bar below
// (film/false_colour.h). Returns the PNGs' paths. `fileFor(path)` names the file each output
// is written to (the EXR's path included): by default the path itself; `ala render` passes its
// staged temporaries (film/staged_outputs.h), so that the layers land with the other outputs.
std::vector<std::string> writeImageWithAovs(
    const std::string& exrPath, const Image& image, const std::vector<AovLayer>& layers,
    const std::function<std::string(const std::string&)>& fileFor = {});
// The PNGs writeImageWithAovs will write for `selection` and the integrator's decision group,
// known before the render (the output check of `ala render`).
std::vector<std::string> aovPngPaths(const std::string& exrPath, const AovSelection& selection,
                                     const DecisionGroup& decisions);

}  // namespace lighting
