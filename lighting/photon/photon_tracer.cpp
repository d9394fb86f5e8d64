#include "lighting/photon/photon_tracer.h"

#include <tbb/parallel_for.h>

#include "lighting/core/interrupt.h"
#include "lighting/core/sampler.h"
#include "lighting/photon/emission.h"
#include "lighting/render/bsdf.h"

namespace lighting {

namespace {
// Photons per block: each block fills its own vectors; blocks are joined in order.
constexpr std::int64_t kBlock = 2048;

void storeShadowPhotons(const Scene& scene, const SurfaceHit& first, const Vec3& direction, int light,
                        int depth, TracedPhotons& out) {
  SurfaceHit hit = first;
  for (int i = 0; i < depth; ++i) {
    Ray ray = scene.spawnRay(hit, direction);
    ++out.rays;
    SurfaceHit next;
    if (!scene.intersect(ray, next)) return;
    if (next.light >= 0) return;  // emitters are not receivers
    const Material& m = scene.materials[static_cast<std::size_t>(next.material)];
    if (m.isDiffuse()) {
      Vec3 n = dot(next.ns, direction) < 0 ? next.ns : -next.ns;
      out.shadow.push_back({next.p, n, light});
    }
    hit = next;
  }
}

void traceOne(const Scene& scene, const PhotonTraceOptions& o, std::uint64_t index, TracedPhotons& out) {
  Sampler sampler(o.seed, RandomDomain::Photon, index);
  float pmf = 0;
  int light = scene.sampleLight(sampler.next1D(), pmf);
  Vec2 uPos = sampler.next2D(), uDir = sampler.next2D();
  if (light < 0 || !(pmf > 0)) return;
  LightEmission e = leaveLight(scene, light, uPos, uDir);
  Rgb power = e.flux / (pmf * static_cast<float>(o.photons));
  if (isBlack(power)) return;
  Ray ray = e.ray;
  bool onlySpecular = true;
  for (int bounce = 0; bounce + 1 <= o.maxDepth; ++bounce) {
    SurfaceHit hit;
    ++out.rays;
    if (!scene.intersect(ray, hit) || hit.light >= 0) return;  // emitters do not reflect
    const Material& m = scene.materials[static_cast<std::size_t>(hit.material)];
    Vec3 wo = -ray.direction;
    if (bounce == 0 && o.storeShadow)
      storeShadowPhotons(scene, hit, ray.direction, light, o.shadowPhotonDepth, out);
    if (m.isDiffuse()) {
      Vec3 n = dot(hit.ng, wo) >= 0 ? hit.ns : -hit.ns;
      Photon p{hit.p, wo, n, power, light};
      if (bounce == 0) {
        if (o.storeDirect) out.direct.push_back(p);
      } else if (onlySpecular) {
        if (o.storeCaustic) out.caustic.push_back(p);
      } else if (o.storeGlobal) {
        out.global.push_back(p);
      }
    } else {
      ++out.specularHits;
    }
    // A photon is worth following only while some map still wants what it can become.
    if (!o.storeGlobal && !(onlySpecular && o.storeCaustic)) return;
    BsdfSample bs;
    Vec2 u = sampler.next2D();
    float uLobe = sampler.next1D();
    float uRoulette = sampler.next1D();
    if (!bsdfSample(m, hit, wo, u, uLobe, TransportMode::Importance, bs)) return;
    // Russian roulette on the reflectance keeps photon powers nearly equal (Jensen 2001, 2.4).
    float survive = std::min(1.0f, maxComponent(bs.weight));
    if (!(survive > 0) || uRoulette >= survive) return;
    power = power * bs.weight / survive;
    if (!bs.delta) onlySpecular = false;
    ray = scene.spawnRay(hit, bs.wi);
  }
}

// Appends `part`'s records after `all`'s (photon order is kept when parts come in order).
void append(TracedPhotons& all, TracedPhotons&& part) {
  all.direct.insert(all.direct.end(), part.direct.begin(), part.direct.end());
  all.caustic.insert(all.caustic.end(), part.caustic.begin(), part.caustic.end());
  all.global.insert(all.global.end(), part.global.begin(), part.global.end());
  all.shadow.insert(all.shadow.end(), part.shadow.begin(), part.shadow.end());
  all.rays += part.rays;
  all.specularHits += part.specularHits;
  part = TracedPhotons();
}

// The photons of blocks [firstBlock, endBlock), joined in block order.
TracedPhotons traceBlocks(const Scene& scene, const PhotonTraceOptions& o, std::int64_t firstBlock,
                          std::int64_t endBlock) {
  std::vector<TracedPhotons> parts(
      static_cast<std::size_t>(std::max<std::int64_t>(0, endBlock - firstBlock)));
  tbb::parallel_for(firstBlock, endBlock, [&](std::int64_t b) {
    throwIfStopped(o.stop, "tracing photons");
    TracedPhotons& part = parts[static_cast<std::size_t>(b - firstBlock)];
    std::int64_t end = std::min(o.photons, (b + 1) * kBlock);
    for (std::int64_t i = b * kBlock; i < end; ++i) traceOne(scene, o, static_cast<std::uint64_t>(i), part);
  });
  TracedPhotons all;
  std::size_t nd = 0, nc = 0, ng = 0, ns = 0;
  for (const TracedPhotons& p : parts) {
    nd += p.direct.size();
    nc += p.caustic.size();
    ng += p.global.size();
    ns += p.shadow.size();
  }
  all.direct.reserve(nd);
  all.caustic.reserve(nc);
  all.global.reserve(ng);
  all.shadow.reserve(ns);
  for (TracedPhotons& p : parts) append(all, std::move(p));
  return all;
}

// Every rank's blocks, joined in rank order on every rank.
TracedPhotons allgatherPhotons(const framework::Comm& comm, TracedPhotons&& mine) {
  framework::ByteWriter out;
  out.putVector(mine.direct).putVector(mine.caustic).putVector(mine.global).putVector(mine.shadow);
  out.put(mine.rays).put(mine.specularHits);
  mine = TracedPhotons();
  std::vector<framework::Bytes> blobs = comm.allgather(out.bytes());
  TracedPhotons all;
  for (framework::Bytes& blob : blobs) {
    framework::ByteReader in(blob);
    in.appendVector(all.direct);
    in.appendVector(all.caustic);
    in.appendVector(all.global);
    in.appendVector(all.shadow);
    all.rays += in.get<std::uint64_t>();
    all.specularHits += in.get<std::uint64_t>();
    blob = framework::Bytes();
  }
  return all;
}
}  // namespace

TracedPhotons tracePhotons(const Scene& scene, const PhotonTraceOptions& o) {
  const std::uint64_t emitted = static_cast<std::uint64_t>(std::max<std::int64_t>(0, o.photons));
  if (o.photons <= 0 || scene.lights.empty()) {
    TracedPhotons none;
    none.emitted = emitted;
    return none;
  }
  const std::int64_t blocks = (o.photons + kBlock - 1) / kBlock;
  TracedPhotons all;
  if (o.comm && o.comm->distributed()) {
    const framework::IndexRange mine = o.comm->share(blocks);
    all = allgatherPhotons(*o.comm, traceBlocks(scene, o, mine.begin, mine.end));
  } else {
    all = traceBlocks(scene, o, 0, blocks);
  }
  all.emitted = emitted;
  return all;
}

}  // namespace lighting
