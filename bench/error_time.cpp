#include "bench/error_time.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>

#include "bench/crops.h"
#include "lighting/app/registry.h"

namespace bench {

namespace {
// Seven rungs (a nominal 64x in time); --quick six (32x), to stay within its few minutes.
constexpr int kRungs = 7, kQuickRungs = 6;

std::int64_t scaled(std::int64_t base, int exponent) {
  double v = std::ldexp(static_cast<double>(base), exponent);
  return std::max<std::int64_t>(1, std::llround(v));
}
}  // namespace

std::vector<Budget> ladder(const lighting::Scene& scene, const std::string& integrator, bool quick) {
  std::vector<Budget> budgets;
  const int countOffset = quick ? -4 : -3;
  for (int k = 0; k < (quick ? kQuickRungs : kRungs); ++k) {
    Budget b;
    if (integrator == "path") {
      int base = std::max(1, scene.defaults.spp / (quick ? 4 : 2));
      b.spp = base << k;
    } else if (integrator == "pm") {
      b.spp = 1 << k;
      b.photons = scaled(sceneCount(scene, "pm", "photons"), k + countOffset);
    } else if (integrator == "ala") {
      b.spp = 1 << k;
      b.agents = scaled(sceneCount(scene, "ala", "agents"), k + countOffset);
      // The caustic map's photons (scenes with mirrors or glass) scale as pm's photons do.
      b.photons = scaled(sceneCount(scene, "ala", "photons"), k + countOffset);
    } else if (integrator == "ala-path") {
      // The path tracer's samples; the agents that guide them scale as ALA's do.
      b.spp = std::max(1, scene.defaults.spp / (quick ? 4 : 2)) << k;
      b.agents = scaled(sceneCount(scene, "ala-path", "agents"), k + countOffset);
      b.photons = scaled(sceneCount(scene, "ala-path", "photons"), k + countOffset);
    } else if (integrator == "bdpt" || integrator == "vcm") {
      b.spp = std::max(1, scene.defaults.spp / (quick ? 16 : 8)) << k;
    } else {
      throw std::invalid_argument("no ladder for integrator '" + integrator +
                                  "' (known: path, pm, ala, ala-path, bdpt, vcm)");
    }
    budgets.push_back(b);
  }
  return budgets;
}

std::vector<CurvePoint> Curves::curve(const std::string& integrator) const {
  std::vector<CurvePoint> c;
  for (const LadderPoint& p : points)
    if (p.integrator == integrator && p.usable()) c.push_back({p.run.seconds, p.score.relmse});
  return c;
}

double Curves::timeSpan(const std::string& integrator) const {
  double lo = 0, hi = 0;
  for (const LadderPoint& p : points)
    if (p.integrator == integrator) {
      lo = lo == 0 ? p.run.seconds : std::min(lo, p.run.seconds);
      hi = std::max(hi, p.run.seconds);
    }
  return lo > 0 ? hi / lo : 0.0;
}

bool Curves::hasExcluded(const std::string& integrator) const {
  for (const LadderPoint& p : points)
    if (p.integrator == integrator && !p.usable()) return true;
  return false;
}

std::vector<RunOrder> runOrder(const std::vector<std::size_t>& rungs, int seeds) {
  std::vector<RunOrder> order;
  std::size_t most = 0;
  for (std::size_t n : rungs) most = std::max(most, n);
  for (std::size_t rung = 0; rung < most; ++rung)
    for (int seed = 0; seed < std::max(1, seeds); ++seed)
      for (std::size_t i = 0; i < rungs.size(); ++i)
        if (rung < rungs[i]) order.push_back({i, rung, seed});
  return order;
}

Curves measureCurves(const CurveSettings& s) {
  Curves curves;
  curves.integrators = s.integrators;
  // Judged on crops: the reference is rendered there only, each run's error read there.
  const std::vector<JudgeCrop> crops =
      s.judgeCrops > 0 ? stratifiedCrops(s.run.width, s.run.height, s.judgeCrops, s.cropSize, s.run.seed)
                       : std::vector<JudgeCrop>{};
  curves.reference = loadReference(s.scenePath, s.run.width, s.run.height, s.referenceSpp, s.run.threads,
                                   crops, s.referenceIntegrator);
  auto scene = lighting::loadScene(s.scenePath);
  const int seeds = std::max(1, s.seeds);
  // A point's runs so far; it becomes a LadderPoint (and its progress line) once its last seed ran.
  struct Pending {
    std::vector<Score> scores;
    std::vector<RunResult> runs;
    LadderPoint point;
  };
  std::vector<std::vector<Budget>> ladders;
  std::vector<std::vector<Pending>> pending;
  std::vector<std::size_t> rungs;
  for (const std::string& name : s.integrators) {
    ladders.push_back(ladder(*scene, name, s.quick));
    rungs.push_back(ladders.back().size());
    pending.emplace_back(rungs.back());
  }
  // Rung by rung, seed by seed, the methods in turn (runOrder): a slower stretch of a shared
  // machine falls on all methods' runs of a rung alike instead of on one method's whole ladder.
  // Every run has its own seed, so the order changes no figure but the seconds.
  for (const RunOrder& o : runOrder(rungs, seeds)) {
    const std::string& name = s.integrators[o.integrator];
    Pending& p = pending[o.integrator][o.rung];
    RunSettings r = s.run;
    r.seed = s.run.seed + static_cast<std::uint64_t>(o.seed);
    RunResult run = runIntegrator(*scene, name, ladders[o.integrator][o.rung], r);
    const std::string what = describeBudget(name, run.budget);
    p.scores.push_back(scoreAgainst(run.image, curves.reference, what));
    run.image = lighting::Image();  // the ladder keeps figures, not images
    p.runs.push_back(std::move(run));
    if (seeds > 1)
      std::cerr << "ala-bench: " << what << ", seed " << r.seed << ": " << p.scores.back().relmse << "\n";
    if (static_cast<int>(p.runs.size()) < seeds) continue;
    LadderPoint& point = p.point;
    point.integrator = name;
    for (const Score& score : p.scores) point.relmsePerSeed.push_back(score.relmse);
    point.run = averageRuns(std::move(p.runs));
    point.score = averageScores(p.scores, curves.reference, what);
    std::cerr << "ala-bench: " << what << ": " << point.run.seconds << " s, relMSE " << point.score.relmse
              << (point.score.judgement.judgeable ? "" : " (below 5 x floor: not judged)") << "\n";
  }
  // The points in the order of the methods and their ladders.
  for (std::vector<Pending>& method : pending)
    for (Pending& p : method) curves.points.push_back(std::move(p.point));
  return curves;
}

RunResult averageRuns(std::vector<RunResult> runs) {
  if (runs.empty()) throw std::invalid_argument("averageRuns: no run");
  if (runs.size() == 1) return std::move(runs.front());
  RunResult mean = std::move(runs.front());
  const double n = static_cast<double>(runs.size());
  double seconds = mean.seconds, prepare = mean.prepareSeconds, render = mean.renderSeconds;
  double memory = static_cast<double>(mean.memoryBytes);
  for (std::size_t i = 1; i < runs.size(); ++i) {
    seconds += runs[i].seconds;
    prepare += runs[i].prepareSeconds;
    render += runs[i].renderSeconds;
    memory += static_cast<double>(runs[i].memoryBytes);
  }
  mean.seconds = seconds / n;
  mean.prepareSeconds = prepare / n;
  mean.renderSeconds = render / n;
  mean.memoryBytes = static_cast<std::uint64_t>(std::llround(memory / n));
  if (mean.stats.contains("time") && mean.stats["time"].is_object()) {
    nlohmann::json& time = mean.stats["time"];
    for (auto it = time.begin(); it != time.end(); ++it) {
      if (!it.value().is_number()) continue;
      double sum = it.value().get<double>();
      int count = 1;
      for (std::size_t i = 1; i < runs.size(); ++i) {
        const nlohmann::json& stats = runs[i].stats;
        if (!stats.contains("time") || !stats.at("time").is_object()) continue;
        const nlohmann::json& t = stats.at("time");
        if (t.contains(it.key()) && t.at(it.key()).is_number()) {
          sum += t.at(it.key()).get<double>();
          ++count;
        }
      }
      it.value() = sum / count;
    }
  }
  return mean;
}

Score averageScores(const std::vector<Score>& scores, const Reference& reference, const std::string& what) {
  if (scores.empty()) throw std::invalid_argument("averageScores: no score");
  if (scores.size() == 1) return scores.front();
  Score mean;
  for (const Score& s : scores) {
    mean.relmse += s.relmse;
    mean.relmseRaw += s.relmseRaw;
    mean.rmse += s.rmse;
    mean.meanBias += s.meanBias;
    mean.nonfinitePixels += s.nonfinitePixels;
  }
  const double n = static_cast<double>(scores.size());
  // Judged on crops: each crop's mean over the seeds (the seeds share the crops), and the
  // standard error of those means.
  mean.cropRelmse.assign(scores.front().cropRelmse.size(), 0.0);
  for (const Score& s : scores)
    for (std::size_t k = 0; k < mean.cropRelmse.size() && k < s.cropRelmse.size(); ++k)
      mean.cropRelmse[k] += s.cropRelmse[k] / n;
  mean.relmseStderr = stratifiedStderr(mean.cropRelmse);
  mean.relmse /= n;
  mean.relmseRaw /= n;
  mean.rmse /= n;
  mean.meanBias /= n;
  mean.judgement = judgeAgainstFloor(mean.relmse, reference.floor, reference.spp, what);
  return mean;
}

nlohmann::json pointJson(const LadderPoint& p) {
  nlohmann::json j = {{"integrator", p.integrator},
                      {"budget", p.run.budget},
                      {"seconds", p.run.seconds},
                      {"memory_bytes", p.run.memoryBytes},
                      {"time", p.run.stats["time"]}};
  j.update(scoreJson(p.score));
  if (p.relmsePerSeed.size() > 1) j["relmse_per_seed"] = p.relmsePerSeed;
  return j;
}

const std::vector<RatioPair>& ratioPairs() {
  static const std::vector<RatioPair> pairs = {
      {"ala_over_pm", "ala", "pm"},   {"ala_over_path", "ala", "path"},
      {"pm_over_path", "pm", "path"}, {"ala_over_vcm", "ala", "vcm"},
      {"pm_over_vcm", "pm", "vcm"},   {"ala_path_over_path", "ala-path", "path"}};
  return pairs;
}

namespace {
bool ran(const Curves& c, const std::string& name) {
  return std::find(c.integrators.begin(), c.integrators.end(), name) != c.integrators.end();
}

// Both ratio kinds: `read` takes the two curves, `levelKey` / `valueKey` name what the level
// and the two readings are (relmse / seconds).
template <typename Read>
nlohmann::json ratios(const Curves& c, std::vector<std::string>& refusals, Read read, const char* levelKey,
                      const char* valueKey) {
  nlohmann::json out, at;
  for (const RatioPair& pair : ratioPairs()) {
    if (!ran(c, pair.x) || !ran(c, pair.y)) {
      out[pair.key] = nullptr;
      at[pair.key] = {{"reason", std::string("not run: ") + (ran(c, pair.x) ? pair.y : pair.x)}};
      continue;
    }
    RatioReading r = read(c.curve(pair.x), c.curve(pair.y));
    if (r.ratio) {
      out[pair.key] = *r.ratio;
      at[pair.key] = {{levelKey, r.level}, {valueKey, {{pair.x, r.x}, {pair.y, r.y}}}};
    } else {
      out[pair.key] = nullptr;
      std::string reason = r.reason;
      for (const char* name : {pair.x, pair.y})
        if (c.hasExcluded(name))
          reason += std::string("; ") + name + " lost points below 5 x the reference floor";
      at[pair.key] = {{"reason", reason}};
      if (c.hasExcluded(pair.x) || c.hasExcluded(pair.y))
        refusals.push_back(std::string(pair.key) + ": " + reason);
    }
  }
  out["read_at"] = at;
  return out;
}

// Everything a method does before its pixel loop, from its statistics: pm traces photons,
// builds its maps (kd-trees, radiance photons) and its irradiance cache; ALA casts agents,
// builds its networks, deploys and refines sensors, traces its caustic photons and fills its
// irradiance cache (the "cache" mode); bdpt and vcm trace their light sub-paths and (vcm) build
// their grids, every iteration. The path tracer prepares nothing.
double castSeconds(const LadderPoint& p) {
  if (!p.run.stats.is_object() || !p.run.stats.contains("time")) return 0;
  const auto& t = p.run.stats["time"];
  const char* pmKeys[] = {"cast_s", "maps_s", "cache_s"};
  const char* alaKeys[] = {"cast_s", "network_s", "deploy_s", "irradiance_refine_s", "caustic_s", "cache_s"};
  const char* bidirKeys[] = {"light_s", "grid_s"};
  const char* guidedKeys[] = {"cast_s",    "network_s", "deploy_s", "irradiance_refine_s",
                              "caustic_s", "guide_s"};
  double sum = 0;
  if (p.integrator == "pm")
    for (const char* k : pmKeys) sum += t.value(k, 0.0);
  else if (p.integrator == "ala")
    for (const char* k : alaKeys) sum += t.value(k, 0.0);
  else if (p.integrator == "ala-path")
    for (const char* k : guidedKeys) sum += t.value(k, 0.0);
  else if (p.integrator == "bdpt" || p.integrator == "vcm")
    for (const char* k : bidirKeys) sum += t.value(k, 0.0);
  return sum;
}

double interpolate(double a, double b, double t) {
  return a > 0 && b > 0 ? logInterpolate(a, b, t) : (1 - t) * a + t * b;
}
}  // namespace

nlohmann::json figuresAtError(const Curves& curves, const std::string& name, double level) {
  auto envelope = lowerEnvelope(curves.curve(name));
  auto at = positionAtError(envelope, level);
  if (!at) return nullptr;
  auto runAt = [&](std::size_t i) -> const LadderPoint& {
    for (const LadderPoint& p : curves.points)
      if (p.integrator == name && p.usable() && p.run.seconds == envelope[i].seconds &&
          p.score.relmse == envelope[i].error)
        return p;
    throw std::logic_error("an envelope point that is no run");
  };
  const LadderPoint& a = runAt(at->lower);
  const LadderPoint& b = at->lower + 1 < envelope.size() ? runAt(at->lower + 1) : a;
  const double t = at->t;
  return {{"relmse", level},
          {"relmse_raw", level + curves.reference.floor},
          {"seconds", interpolate(a.run.seconds, b.run.seconds, t)},
          {"total_bytes", std::llround(interpolate(static_cast<double>(a.run.memoryBytes),
                                                   static_cast<double>(b.run.memoryBytes), t))},
          {"cast_s", interpolate(castSeconds(a), castSeconds(b), t)},
          {"render_s", interpolate(a.run.renderSeconds, b.run.renderSeconds, t)},
          {"between", {a.run.budget, b.run.budget}},
          {"weight", t}};
}

nlohmann::json equalErrorMemoryRatios(const Curves& curves) {
  nlohmann::json out;
  for (const RatioPair& pair : ratioPairs()) {
    out[pair.key] = nullptr;
    if (!ran(curves, pair.x) || !ran(curves, pair.y)) continue;
    RatioReading r = equalErrorTimeRatio(curves.curve(pair.x), curves.curve(pair.y));
    if (!r.ratio) continue;
    nlohmann::json x = figuresAtError(curves, pair.x, r.level), y = figuresAtError(curves, pair.y, r.level);
    if (x.is_null() || y.is_null() || y["total_bytes"].get<double>() <= 0) continue;
    out[pair.key] = x["total_bytes"].get<double>() / y["total_bytes"].get<double>();
  }
  return out;
}

nlohmann::json equalErrorTimeRatios(const Curves& curves, std::vector<std::string>& refusals) {
  return ratios(curves, refusals, equalErrorTimeRatio, "relmse", "seconds");
}

nlohmann::json equalTimeErrorRatios(const Curves& curves, std::vector<std::string>& refusals) {
  return ratios(curves, refusals, equalTimeErrorRatio, "seconds", "relmse");
}

}  // namespace bench
