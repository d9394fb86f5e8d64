#pragma once
// Error against run time: each integrator at a ladder of budgets, every run scored against a
// two-half reference (reference.h), and the ratios read off the curves (loglog.h). Shared by
// `ala-bench error-time` and `ala-bench paper`.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "bench/loglog.h"
#include "bench/reference.h"
#include "bench/run.h"
#include "lighting/scene/scene.h"

namespace bench {

// The budgets of one integrator, each about twice the time of the one before, from the
// scene's render defaults (docs/benchmarks.md, "Ladders"):
//   path: spp = max(1, render.spp / 2) * 2^k (quick: render.spp / 4);
//   pm:   photons = render.photons * 2^(k - 3) (quick: 2^(k - 4)), spp = 2^k;
//   ala:  agents = render.agents * 2^(k - 3) (quick: 2^(k - 4)), spp = 2^k
//         (ALA's caustic photons stay at render.photons);
//   bdpt, vcm: spp (iterations) = max(1, render.spp / 8) * 2^k (quick: render.spp / 16): an
//         iteration of theirs costs about two of the path tracer's samples;
// k = 0..6, a nominal 64x in time (quick: k = 0..5, 32x); the measured span is printed
// (`time_span`).
std::vector<Budget> ladder(const lighting::Scene& scene, const std::string& integrator, bool quick);

// One run of a ladder, scored; with several seeds (CurveSettings::seeds), the seeds' runs
// averaged (averageRuns) and the mean of their scores (averageScores).
struct LadderPoint {
  std::string integrator;
  RunResult run;  // image dropped after scoring
  Score score;
  std::vector<double> relmsePerSeed;  // corrected, one per seed
  bool usable() const { return score.judgement.judgeable && score.nonfinitePixels == 0; }
};

struct Curves {
  Reference reference;
  std::vector<std::string> integrators;
  std::vector<LadderPoint> points;
  // The judged points of one integrator as (seconds, corrected relMSE).
  std::vector<CurvePoint> curve(const std::string& integrator) const;
  // The measured time span of one integrator's ladder: its slowest run over its fastest.
  double timeSpan(const std::string& integrator) const;
  bool hasExcluded(const std::string& integrator) const;
};

struct CurveSettings {
  std::string scenePath;
  std::vector<std::string> integrators;  // each of path, pm, ala, bdpt, vcm at most once
  RunSettings run;
  int referenceSpp = 0;
  std::string referenceIntegrator = "path";  // what renders the reference: path, bdpt or vcm
  bool quick = false;
  // Seeds per rung (run.seed, run.seed + 1, ...): each point is the mean of their errors and
  // times. The record noise of the irradiance caches is low-frequency and changes with the
  // seed, so one seed's error at the top rungs can be 20% off the mean (docs/results.md).
  int seeds = 1;
  // --judge-crops N --crop-size S (crops.h): the reference rendered only for N crops of S x S
  // pixels, stratified over the image and drawn from run.seed; each run, rendered whole, judged
  // on their pixels. 0: the whole image.
  int judgeCrops = 0;
  int cropSize = 32;
};
Curves measureCurves(const CurveSettings& settings);
// The order measureCurves runs in: rung by rung (cheapest first), within a rung seed by seed,
// within a seed each method in turn; `rungs[i]` is method i's ladder length. Every (method, rung,
// seed) comes exactly once.
struct RunOrder {
  std::size_t integrator, rung;
  int seed;
};
std::vector<RunOrder> runOrder(const std::vector<std::size_t>& rungs, int seeds);
// Several seeds' runs of one budget as one: the first run (its budget and statistics) with
// the runs' mean wall, prepare and render seconds, mean memory, and the mean of every number
// in the statistics' "time" object (the phase times that `paper` sums into its cast time). A
// key that some run lacks is averaged over the runs that have it. One run comes back as it was.
RunResult averageRuns(std::vector<RunResult> runs);
// The mean of several seeds' scores of one budget (relmse, relmse_raw, rmse, mean_bias; the
// non-finite pixels summed), judged against the floor as one error.
Score averageScores(const std::vector<Score>& scores, const Reference& reference, const std::string& what);

// The JSON of one run: integrator, budget, seconds, relmse, relmse_raw, rmse, nonfinite_pixels,
// memory_bytes, below_floor, time (the stats' phase times).
nlohmann::json pointJson(const LadderPoint& p);

// The ratio pairs every comparison prints, X over Y.
struct RatioPair {
  const char* key;  // "ala_over_pm"
  const char* x;
  const char* y;
};
// ala_over_pm, ala_over_path, pm_over_path, ala_over_vcm, pm_over_vcm
const std::vector<RatioPair>& ratioPairs();

// {"ala_over_pm": ratio or null, ..., "read_at": {"ala_over_pm": {level and both readings, or
// "reason"}}}. `refusals` collects, for each null ratio of two integrators that were run whose
// curve lost points below the floor, the message of why.
nlohmann::json equalErrorTimeRatios(const Curves& curves, std::vector<std::string>& refusals);
// One method's figures at corrected relMSE `level`, or null if its curve does not reach it:
// relmse, relmse_raw, seconds, total_bytes, cast_s (everything before the pixel loop),
// render_s, between (the two bracketing budgets) and weight. Each is interpolated between the two
// ladder runs that bracket the level with the log-log weight that gives the time at that error
// (a geometric mean of the two runs' figures, weighted alike).
nlohmann::json figuresAtError(const Curves& curves, const std::string& integrator, double level);
// {"ala_over_pm": memory of ala over memory of pm at the level their equal-error time ratio is
// read at, or null, ...} for every ratio pair (ratioPairs).
nlohmann::json equalErrorMemoryRatios(const Curves& curves);
nlohmann::json equalTimeErrorRatios(const Curves& curves, std::vector<std::string>& refusals);

}  // namespace bench
