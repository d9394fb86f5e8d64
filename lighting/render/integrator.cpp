#include "lighting/render/integrator.h"

#include <chrono>

#include "lighting/core/interrupt.h"
#include "lighting/core/stopwatch.h"
#include "lighting/render/rank_times.h"

namespace lighting {

void TileIntegrator::preflight(const Scene&, const RenderOptions& options, const SettingOrigin&) const {
  TileDriver::requireFilmFits(options);
}

namespace {
// Every rank's counters summed, on rank 0 (the others get their own back).
std::vector<std::uint64_t> sumOnRoot(const framework::Comm& comm, const std::vector<std::uint64_t>& mine) {
  framework::ByteWriter out;
  out.putVector(mine);
  std::vector<framework::Bytes> all = comm.gather(out.bytes());
  std::vector<std::uint64_t> sums = mine;
  for (std::size_t r = 1; r < all.size(); ++r) {
    framework::ByteReader in(all[r]);
    const std::vector<std::uint64_t> theirs = in.getVector<std::uint64_t>();
    if (theirs.size() != sums.size())
      throw std::runtime_error("rank " + std::to_string(r) + " sent other counters");
    for (std::size_t k = 0; k < sums.size(); ++k) sums[k] += theirs[k];
  }
  return sums;
}
}  // namespace

RenderResult TileIntegrator::render(const Scene& scene, const RenderOptions& options) {
  const nlohmann::json values = settings();
  preflight(scene, options, [&](const std::string& key) {
    return "the " + name() + " setting " + key + (values.contains(key) ? " = " + values[key].dump() : "");
  });
  TileDriver driver(options);
  RenderResult result;
  nlohmann::json& stats = result.stats;
  stats["integrator"] = name();
  stats["width"] = options.width;
  stats["height"] = options.height;
  // width and height are the full film's; a crop is its pixels [x0, y0, x1, y1] of that film.
  if (options.crop) stats["crop"] = {options.crop->x0, options.crop->y0, options.crop->x1, options.crop->y1};
  stats["spp"] = options.spp;
  stats["seed"] = options.seed;
  stats["max_depth"] = options.maxDepth;
  stats["threads"] = driver.threads();
  stats["settings"] = settings();
  stats["skipped"] = nlohmann::json::array();

  const double commBefore = options.comm ? options.comm->seconds() : 0.0;
  auto t0 = std::chrono::steady_clock::now();
  driver.execute([&] { prepare(scene, options); });
  // A stop during the preparation ends the run without an image (core/interrupt.h), even when
  // it came after the preparation's last check.
  throwIfStopped(options.stop, "preparing the render");
  double prepareSeconds = secondsSince(t0);

  auto t1 = std::chrono::steady_clock::now();
  result.rays = driver.addSamples(scene, *this, 0, options.spp);
  result.image = driver.image(options.spp);
  result.aovs = driver.aovLayers(options.spp, decisionGroup());
  double renderSeconds = secondsSince(t1);

  stats["time"] = {{"total_s", prepareSeconds + renderSeconds},
                   {"prepare_s", prepareSeconds},
                   {"render_s", renderSeconds}};
  stats["rays"] = {{"camera", result.rays.camera},
                   {"shadow", result.rays.shadow},
                   {"indirect", result.rays.indirect},
                   {"shadow_skipped", result.rays.shadowSkipped},
                   {"total", result.rays.total()},
                   {"per_second", renderSeconds > 0 ? result.rays.total() / renderSeconds : 0.0}};
  stats["nonfinite_samples"] = result.rays.nonfiniteSamples;
  if (options.comm && options.comm->distributed()) {
    const std::vector<std::uint64_t> sums = sumOnRoot(*options.comm, pixelCounters());
    if (options.comm->isRoot()) setPixelCounters(sums);
    stats["ranks"] = rankTimes(*options.comm, driver.threads(), prepareSeconds, renderSeconds,
                               options.comm->seconds() - commBefore, rankPhaseTimes());
  }
  if (driver.tilesSkipped() > 0) {
    // Interrupted: what was done is kept and said (the tiles done hold all their samples).
    result.partial = true;
    stats["partial"] = true;
    stats["tiles_done"] = driver.tileCount() - driver.tilesSkipped();
    stats["tiles_total"] = driver.tileCount();
  }
  stats["memory"] = baseMemoryStats(scene, result.image);
  report(stats);
  addTotalBytes(stats);
  return result;
}

nlohmann::json baseMemoryStats(const Scene& scene, const Image& image) {
  return {{"film_bytes", image.bytes()},
          {"bvh_bytes", scene.bvhBytes()},
          {"geometry_bytes", scene.geometryBytes()}};
}

void addTotalBytes(nlohmann::json& stats) {
  std::uint64_t total = 0;
  for (auto& [key, value] : stats["memory"].items())
    if (key.size() > 6 && key.compare(key.size() - 6, 6, "_bytes") == 0) total += value.get<std::uint64_t>();
  stats["memory"]["total_bytes"] = total;
}

}  // namespace lighting
