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

// When only the caustic map is wanted (ALA), a photon counts only if its first hit is a mirror
// or glass surface: one whose emission ray misses a bounding sphere of every specular shape
// cannot leave a caustic record, so it is not traced (a projection map in Jensen's sense, by
// rejection: every photon keeps its own random numbers, so the map is the same photon for
// photon). The spheres are padded well beyond float error and the spawn offset, since a
// tight one could only lose photons and a loose one only costs rays.
struct SpecularBounds {
  bool active = false;  // caustic-only tracing
  std::vector<Vec3> centre;
  std::vector<float> radius2;

  SpecularBounds(const Scene& scene, const PhotonTraceOptions& o) {
    active = o.storeCaustic && !o.storeDirect && !o.storeGlobal && !o.storeShadow;
    if (!active) return;
    for (const Shape& shape : scene.shapes) {
      if (shape.material < 0 || !scene.materials[static_cast<std::size_t>(shape.material)].isSpecular())
        continue;
      Vec3 c;
      float r = 0;
      if (shape.kind == ShapeKind::Sphere) {
        c = shape.center;
        r = shape.radius;
      } else {
        Bounds3 b;
        for (const Vec3& p : shape.positions) b.extend(p);
        c = 0.5f * (b.lo + b.hi);
        for (const Vec3& p : shape.positions) r = std::max(r, length(p - c));
      }
      r = r * 1.001f + 16.0f * scene.offsetFor(c) + 1e-4f * scene.radius();
      centre.push_back(c);
      radius2.push_back(r * r);
    }
  }

  // Whether the ray can reach some specular shape before anything else could stop it.
  bool mayHit(const Ray& ray) const {
    for (std::size_t i = 0; i < centre.size(); ++i) {
      const Vec3 oc = centre[i] - ray.origin;
      const float oc2 = dot(oc, oc);
      if (oc2 <= radius2[i]) return true;  // the ray starts inside the sphere
      const float along = dot(oc, ray.direction);
      if (along > 0 && oc2 - along * along <= radius2[i]) return true;
    }
    return false;
  }
};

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

void traceOne(const Scene& scene, const PhotonTraceOptions& o, const SpecularBounds& bounds,
              std::uint64_t index, TracedPhotons& out) {
  Sampler sampler(o.seed, RandomDomain::Photon, index);
  float pmf = 0;
  int light = scene.sampleLight(sampler.next1D(), pmf);
  Vec2 uPos = sampler.next2D(), uDir = sampler.next2D();
  if (light < 0 || !(pmf > 0)) return;
  LightEmission e = leaveLight(scene, light, uPos, uDir);
  Rgb power = e.flux / (pmf * static_cast<float>(o.photons));
  if (isBlack(power)) return;
  Ray ray = e.ray;
  if (bounds.active && !bounds.mayHit(ray)) {
    ++out.culled;
    return;
  }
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
    // A photon is worth following only while some map still wants what it can become: past a
    // diffuse hit it can no longer become a caustic.
    if (!o.storeGlobal && !(onlySpecular && m.isSpecular() && o.storeCaustic)) return;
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
  all.culled += part.culled;
  part = TracedPhotons();
}

// The photons of blocks [firstBlock, endBlock), joined in block order.
TracedPhotons traceBlocks(const Scene& scene, const PhotonTraceOptions& o, std::int64_t firstBlock,
                          std::int64_t endBlock) {
  const SpecularBounds bounds(scene, o);
  std::vector<TracedPhotons> parts(
      static_cast<std::size_t>(std::max<std::int64_t>(0, endBlock - firstBlock)));
  tbb::parallel_for(firstBlock, endBlock, [&](std::int64_t b) {
    throwIfStopped(o.stop, "tracing photons");
    TracedPhotons& part = parts[static_cast<std::size_t>(b - firstBlock)];
    std::int64_t end = std::min(o.photons, (b + 1) * kBlock);
    for (std::int64_t i = b * kBlock; i < end; ++i)
      traceOne(scene, o, bounds, static_cast<std::uint64_t>(i), part);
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
  out.put(mine.rays).put(mine.specularHits).put(mine.culled);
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
    all.culled += in.get<std::uint64_t>();
    blob = framework::Bytes();
  }
  return all;
}
}  // namespace

TracedPhotons traceCausticPhotons(const Scene& scene, std::int64_t photons, std::uint64_t seed, int maxDepth,
                                  const std::atomic<bool>* stop, const framework::Comm* comm) {
  PhotonTraceOptions po;
  po.photons = photons;
  po.seed = seed;
  po.maxDepth = maxDepth;
  po.storeDirect = po.storeGlobal = po.storeShadow = false;
  po.stop = stop;
  po.comm = comm;
  return tracePhotons(scene, po);
}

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
