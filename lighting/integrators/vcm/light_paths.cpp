#include "lighting/integrators/vcm/light_paths.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>

namespace lighting {

namespace {

// One block's output, joined in block order after the parallel loop.
struct Block {
  std::vector<LightVertex> vertices;
  std::vector<std::uint32_t> ends;  // per path: the block's vertex count after it
  std::vector<Splat> splats;
  RayCounts counts;
};

// Where a light sub-path starts, for the MIS quantities its first vertex completes.
struct Origin {
  const Light* light = nullptr;
  Vec3 point, normal;
  float pick = 0;         // the light's selection probability
  float emissionPdf = 0;  // pick x position x direction density
};

class LightTracer {
 public:
  LightTracer(const Scene& scene, const ImagePlane& plane, const LightPathSettings& settings)
      : scene_(scene), plane_(plane), s_(settings) {}

  void trace(std::uint32_t path, Block& block) const {
    Sampler sampler(s_.seed, RandomDomain::LightPath, path, static_cast<std::uint64_t>(s_.iteration));
    SubPathState state;
    Origin origin;
    Ray ray;
    if (emit(sampler, state, ray, origin)) walk(sampler, state, ray, origin, block);
    block.ends.push_back(static_cast<std::uint32_t>(block.vertices.size()));
  }

 private:
  // Picks a light by flux and a ray leaving it (tech. rep. (31)-(33), their first half).
  bool emit(Sampler& sampler, SubPathState& state, Ray& ray, Origin& origin) const {
    float pick = 0;
    const int index = scene_.sampleLight(sampler.next1D(), pick);
    const Vec2 uPosition = sampler.next2D(), uDirection = sampler.next2D();
    if (index < 0 || !(pick > 0)) return false;
    const Light& light = scene_.lights[static_cast<std::size_t>(index)];
    const LightEmission e = light.sampleEmission(uPosition, uDirection);
    const float cosAtLight = light.isDelta() ? 1.0f : std::fabs(dot(e.normal, e.ray.direction));
    origin = {&light, e.ray.origin, e.normal, pick, pick * lightEmissionPdf(light, cosAtLight)};
    if (!(origin.emissionPdf > 0) || isBlack(e.flux)) return false;
    state.throughput = e.flux / pick;  // Le cos / (pick x emission density)
    state.dVC = light.isDelta() ? 0.0f : mis(cosAtLight / origin.emissionPdf);
    state.dVM = state.dVC * s_.factors.vcWeight;
    ray = e.ray;
    if (!light.isDelta()) ray.origin = e.ray.origin + e.normal * scene_.offsetFor(e.ray.origin);
    return true;
  }

  void walk(Sampler& sampler, SubPathState& state, Ray ray, const Origin& origin, Block& block) const {
    Vec3 previous = origin.point;
    for (;; ++state.length) {
      SurfaceHit hit;
      ++block.counts.indirect;
      if (!scene_.intersect(ray, hit) || hit.light >= 0 || hit.material < 0) break;  // lights absorb
      const Material& m = scene_.materials[static_cast<std::size_t>(hit.material)];
      if (m.type == MaterialType::Emission) break;
      const VertexBsdf v{&m, hit, -ray.direction, continuationProbability(m)};
      const float cosIn = v.cosWo();
      if (!(cosIn > 0)) break;
      // dVCM of the first vertex: the density of next-event estimation picking the light's
      // point from here (a sphere light's depends on this vertex), over the emission density.
      if (state.length == 1)
        state.dVCM = mis(origin.pick * lightDirectAreaPdf(*origin.light, hit.p, origin.point, origin.normal) /
                         origin.emissionPdf);
      arrive(state, length(hit.p - previous), cosIn);
      if (!v.delta()) {
        if (s_.keepVertices)
          block.vertices.push_back({v, state.throughput, state.length, state.dVCM, state.dVC, state.dVM});
        if (state.length + 1 <= s_.maxDepth) connectToCamera(v, state, block);
      }
      if (state.length + 2 > s_.maxDepth) break;  // no technique could use a longer sub-path
      Vec3 wi;
      if (!scatter(v, sampler, TransportMode::Importance, s_.factors, state, wi)) break;
      ray = scene_.spawnRay(hit, wi);
      previous = hit.p;
    }
  }

  // Light tracing, the technique (s, t) = (length + 1, 1): the vertex seen by the camera, its
  // contribution splatted where it projects (tech. rep. (46)-(47)).
  void connectToCamera(const VertexBsdf& v, const SubPathState& state, Block& block) const {
    if (!s_.strategy.weighted() && !s_.strategy.selects(state.length + 1, 1)) return;
    const Camera& camera = *plane_.camera;
    const Vec3 toCamera = camera.position() - v.hit.p;
    const float dist2 = lengthSquared(toCamera);
    const Vec3 dir = toCamera / std::sqrt(dist2);
    const float cosAtCamera = -dot(camera.forward(), dir);
    float sx = 0, sy = 0, distance = 0;
    if (!(cosAtCamera > 0) || !camera.project(v.hit.p, plane_.width, plane_.height, sx, sy, distance)) return;
    if (!(sx >= 0 && sy >= 0 && sx < static_cast<float>(plane_.width) &&
          sy < static_cast<float>(plane_.height)))
      return;
    const BsdfEval e = evaluate(v, dir);
    if (e.black()) return;
    const float imageToSolidAngle = plane_.solidAnglePdf(cosAtCamera);
    const float cameraPdfA = imageToSolidAngle * e.cos / dist2;  // the camera's density of this vertex
    const float n = s_.factors.lightPaths;
    float weight = 1.0f;
    if (s_.strategy.weighted())
      weight = 1.0f /
               (1.0f + mis(cameraPdfA / n) * (s_.factors.vmWeight + state.dVCM + state.dVC * mis(e.revPdf)));
    const Rgb value = state.throughput * e.fCos * (weight * imageToSolidAngle / (dist2 * n));
    if (isBlack(value)) return;
    if (!isFinite(value)) {  // counted and reported, never splatted
      ++block.counts.nonfiniteSamples;
      return;
    }
    ++block.counts.shadow;
    if (scene_.occluded(scene_.spawnRayTo(v.hit, camera.position()))) return;
    const int x = std::min(static_cast<int>(sx), plane_.width - 1);
    const int y = std::min(static_cast<int>(sy), plane_.height - 1);
    block.splats.push_back({static_cast<std::uint32_t>(y * plane_.width + x), value});
  }

  const Scene& scene_;
  const ImagePlane& plane_;
  const LightPathSettings& s_;
};

// Over several ranks: sends this rank's blocks (b = rank, rank + size, ...) and receives the
// others', their vertices' materials re-pointed into this process's scene. True when a rank
// was stopped.
bool shareBlocks(const framework::Comm& comm, const Scene& scene, std::vector<Block>& blocks, bool stopped) {
  const auto step = static_cast<std::size_t>(comm.size());
  framework::ByteWriter out;
  out.put<std::uint8_t>(stopped ? 1 : 0);
  for (std::size_t b = static_cast<std::size_t>(comm.rank()); b < blocks.size(); b += step)
    out.putVector(blocks[b].ends)
        .putVector(blocks[b].vertices)
        .putVector(blocks[b].splats)
        .put(blocks[b].counts);
  const std::vector<framework::Bytes> all = comm.allgather(out.bytes());
  bool any = false;
  for (std::size_t r = 0; r < all.size(); ++r) {
    framework::ByteReader in(all[r]);
    any = in.get<std::uint8_t>() != 0 || any;
    if (static_cast<int>(r) == comm.rank()) continue;
    for (std::size_t b = r; b < blocks.size(); b += step) {
      Block& block = blocks[b];
      block.ends = in.getVector<std::uint32_t>();
      block.vertices = in.getVector<LightVertex>();
      block.splats = in.getVector<Splat>();
      block.counts = in.get<RayCounts>();
      for (LightVertex& v : block.vertices)
        v.bsdf.material = &scene.materials[static_cast<std::size_t>(v.bsdf.hit.material)];
    }
  }
  return any;
}

}  // namespace

bool LightPaths::trace(const Scene& scene, const ImagePlane& plane, const LightPathSettings& settings,
                       std::uint32_t count, std::vector<double>& film) {
  const std::uint32_t blocks = (count + kBlockSize - 1) / kBlockSize;
  std::vector<Block> results(blocks);
  const framework::Comm* comm = settings.comm && settings.comm->distributed() ? settings.comm : nullptr;
  std::vector<std::uint32_t> mine;  // this rank's blocks
  for (std::uint32_t b = 0; b < blocks; ++b)
    if (!comm || static_cast<int>(b % static_cast<std::uint32_t>(comm->size())) == comm->rank())
      mine.push_back(b);
  std::atomic<bool> stopped{false};
  const LightTracer tracer(scene, plane, settings);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, mine.size(), 1),
      [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t k = range.begin(); k != range.end(); ++k) {
          if (settings.stop && settings.stop->load(std::memory_order_relaxed)) {
            stopped = true;
            continue;
          }
          const std::uint32_t b = mine[k];
          const std::uint32_t first = b * kBlockSize, last = std::min(count, first + kBlockSize);
          for (std::uint32_t path = first; path < last; ++path) tracer.trace(path, results[b]);
        }
      },
      tbb::simple_partitioner());
  if (comm ? shareBlocks(*comm, scene, results, stopped.load()) : stopped.load()) return false;

  // Joined in block order: the same vertices, in the same order, and the same film sums
  // whatever thread traced which block.
  std::size_t total = 0, splatBytes = 0, blockVertexBytes = 0;
  for (const Block& block : results) total += block.vertices.size();
  vertices_.clear();
  vertices_.reserve(total);
  starts_.assign(1, 0);
  starts_.reserve(count + 1);
  counts_ = RayCounts{};
  for (const Block& block : results) {
    const auto offset = static_cast<std::uint32_t>(vertices_.size());
    vertices_.insert(vertices_.end(), block.vertices.begin(), block.vertices.end());
    for (std::uint32_t end : block.ends) starts_.push_back(offset + end);
    for (const Splat& splat : block.splats)
      for (int c = 0; c < 3; ++c) film[3 * static_cast<std::size_t>(splat.pixel) + c] += splat.value[c];
    counts_.add(block.counts);
    splatBytes += block.splats.capacity() * sizeof(Splat);
    blockVertexBytes += block.vertices.capacity() * sizeof(LightVertex);
  }
  bytes_ = std::max(bytes_, vertices_.capacity() * sizeof(LightVertex) + blockVertexBytes +
                                starts_.capacity() * sizeof(std::uint32_t) + splatBytes);
  return true;
}

}  // namespace lighting
