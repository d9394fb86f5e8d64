#pragma once
// Converged references that know their own error (DESIGN.md, Measuring), rendered by the path
// tracer or, where it cannot converge (a small light seen through glass or a mirror), by
// bidirectional path tracing or VCM. Each is rendered as two halves A and B with independent
// seeds, each half cached as an EXR file so that it is rendered once per scene content, size,
// samples, depth and integrator; the reference is (A + B) / 2 and its floor relMSE-weighted
// |A - B|^2 / 4 (reference_floor.h). The cache key is the scene's content fingerprint (its JSON
// without film/render, plus every mesh it names: lighting/scene/scene_hash.h), so editing the
// scene or a mesh regenerates the reference; a reference of crops adds the crops to it, and a
// bidirectional one its integrator and that integrator's settings (render.bdpt, render.vcm).
//
// Cache folder: $ALA_REFERENCE_CACHE if set, else reference-cache/ beside the ala-bench binary.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "bench/crops.h"
#include "bench/reference_floor.h"
#include "lighting/film/image.h"

namespace bench {

// Seeds of the two halves: distinct from each other and from every seed a benchmark renders
// with (1, and the equal-time passes' multiples of 1000003), so that no test image shares
// samples with its reference (the k-th sample of a pixel depends only on the seed and k).
constexpr unsigned kReferenceSeedA = 7919;
constexpr unsigned kReferenceSeedB = 104729;

// Light sub-paths per judged pixel of a bidirectional reference rendered on crops (its camera
// side renders only the crops, its light side is shared by them: BidirIntegrator::renderWindows),
// at most one per pixel of the film. The full film's one per pixel would make the light side
// cost what a full-film reference's does; fewer only change the noise of the merged and
// light-traced light, which the reference's floor measures. One per judged pixel: on the
// caustics scene at 512x512 (a 128x128 window, 128 iterations, two seeds) 4 per judged pixel
// gave the same difference between seeds (relMSE 0.145 against 0.137) for 2 times the time.
constexpr std::int64_t kCropLightPathsPerPixel = 1;
std::int64_t cropLightPaths(const std::vector<JudgeCrop>& crops, int width, int height);

// The integrators a reference may be rendered by: path, bdpt, vcm.
const std::vector<std::string>& referenceIntegrators();

struct Reference {
  std::string integrator = "path";  // one of referenceIntegrators()
  nlohmann::json settings;          // that integrator's settings as it rendered the halves
  lighting::Image image;            // (A + B) / 2; with crops, the crops' pixels stacked (crops.h)
  double floor = 0;                 // its own relMSE share, referenceFloor(A, B)
  int spp = 0;                      // both halves together
  std::string pathA, pathB;
  bool cached = false;       // both halves read from the cache
  double renderSeconds = 0;  // time spent rendering halves now (0 when cached)
  // Judged on crops (crops.h): the crops of the full film, in order, and each one's floor;
  // empty: the whole image is the reference.
  std::vector<JudgeCrop> crops;
  std::vector<double> cropFloors;
};

// `totalSpp` is split evenly between the halves; it must be even and at least 2. `integrator`
// renders them (referenceIntegrators(); another name is an std::invalid_argument naming
// --reference-integrator). With `crops`, each half is cached as one EXR of the stacked crops,
// whose name carries the crops, and the floor is that of the crops' pixels. The path tracer
// renders only the crops (one crop render per crop: it prepares nothing, so N small renders cost
// what their pixels cost; a crop that wraps around its cell is two or four renders); bdpt and vcm
// render the whole film and the crops are cut from it, because their light sub-paths splat over
// the whole film whatever pixels the camera side renders.
Reference loadReference(const std::string& scenePath, int width, int height, int totalSpp, int threads,
                        const std::vector<JudgeCrop>& crops = {}, const std::string& integrator = "path");

// The "reference" object of every benchmark's JSON: integrator, settings (that integrator's),
// spp, floor, spp_per_half, halves (paths), cached, render_seconds; with crops also crops (each
// one's cell, corner and the rectangles it covers, [x0, y0, x1, y1] each) and crop_size.
nlohmann::json referenceJson(const Reference& reference);

// One result scored against a reference: the corrected and raw relMSE, RMSE, non-finite
// pixels, and whether the error may be judged (>= 5 x floor).
struct Score {
  double relmse = 0, relmseRaw = 0, rmse = 0;
  // Energy: the image's mean luminance over the reference's, minus 1 (-0.05: 5% too dark).
  double meanBias = 0;
  std::int64_t nonfinitePixels = 0;
  FloorJudgement judgement;
  // Judged on crops: each crop's corrected relMSE, and the standard error of relmse as an
  // estimate of the whole image's (crops.h: stratifiedStderr).
  std::vector<double> cropRelmse;
  double relmseStderr = 0;
};
// The whole `test` image against the reference, or its crops' pixels when the reference has crops.
Score scoreAgainst(const lighting::Image& test, const Reference& reference, const std::string& what);
// Mean luminance of `test` over that of `reference`, minus 1 (non-finite pixels count 0).
double meanBias(const lighting::Image& test, const lighting::Image& reference);
// relmse, relmse_raw, rmse, mean_bias, nonfinite_pixels, below_floor; judged on crops also
// crop_relmse_stderr.
nlohmann::json scoreJson(const Score& score);

std::string referenceCacheDir();

}  // namespace bench
