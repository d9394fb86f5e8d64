#include "lighting/scene/scene.h"

#include <algorithm>
#include <stdexcept>

#include "lighting/scene/accel.h"

namespace lighting {

namespace {
// Rays leave a surface from a point pushed off it by this fraction of the coordinates'
// magnitude: float rounding in the hit point grows with |p|, so a fixed epsilon would leak
// light in a scene scaled by 1e3 and swallow contact shadows in a scene scaled by 1e-3.
constexpr float kRelativeOffset = 3e-5f;
}  // namespace

Scene::Scene() = default;
Scene::~Scene() = default;

void Scene::commit() {
  bounds_ = Bounds3();
  for (const Shape& s : shapes) {
    if (s.kind == ShapeKind::Sphere) {
      bounds_.extend(s.center - Vec3(s.radius));
      bounds_.extend(s.center + Vec3(s.radius));
    } else {
      for (const Vec3& p : s.positions) bounds_.extend(p);
    }
  }
  for (const Light& l : lights)
    if (l.type() == LightType::Point) bounds_.extend(l.center());
  if (bounds_.empty()) throw std::runtime_error(sourceFile + ": the scene has no geometry");
  radius_ = std::max(0.5f * length(bounds_.diagonal()), 1e-30f);

  // Flux-proportional light selection.
  lightCdf_.assign(lights.size() + 1, 0.0f);
  lightPmf_.assign(lights.size(), 0.0f);
  double total = 0;
  for (const Light& l : lights) total += average(l.flux());
  double running = 0;
  for (std::size_t i = 0; i < lights.size(); ++i) {
    double w = total > 0 ? average(lights[i].flux()) / total : 1.0 / lights.size();
    lightPmf_[i] = static_cast<float>(w);
    running += w;
    lightCdf_[i + 1] = static_cast<float>(running);
  }
  if (!lights.empty()) lightCdf_.back() = 1.0f;

  accel_ = std::make_unique<Accel>();
  accel_->build(shapes);
}

int Scene::sampleLight(float u, float& pmf) const {
  if (lights.empty()) {
    pmf = 0;
    return -1;
  }
  auto it = std::upper_bound(lightCdf_.begin() + 1, lightCdf_.end(), u);
  int i = std::min<int>(static_cast<int>(it - lightCdf_.begin()) - 1, static_cast<int>(lights.size()) - 1);
  // Skip zero-probability lights that a rounding of u could land on.
  while (i > 0 && lightPmf_[static_cast<std::size_t>(i)] == 0) --i;
  pmf = lightPmf_[static_cast<std::size_t>(i)];
  return i;
}

bool Scene::intersect(const Ray& ray, SurfaceHit& hit) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = toEmbreeRayHit(ray);
  rtcIntersect1(accel_->scene(), &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;

  const Shape& s = shapes[rh.hit.geomID];
  hit.t = rh.ray.tfar;
  hit.shape = static_cast<int>(rh.hit.geomID);
  hit.material = s.material;
  hit.light = s.light;
  hit.primitive = rh.hit.primID;
  Vec3 p = ray.origin + ray.direction * hit.t;
  switch (s.kind) {
    case ShapeKind::Sphere: {
      hit.ng = normalize(p - s.center);
      hit.p = s.center + hit.ng * s.radius;  // reproject: removes the error along the ray
      hit.ns = hit.ng;
      break;
    }
    case ShapeKind::Quad: {
      const std::uint32_t* q = &s.indices[4 * rh.hit.primID];
      hit.ng = normalize(cross(s.positions[q[1]] - s.positions[q[0]], s.positions[q[3]] - s.positions[q[0]]));
      hit.p = p;
      hit.ns = hit.ng;
      break;
    }
    case ShapeKind::Mesh: {
      const std::uint32_t* tri = &s.indices[3 * rh.hit.primID];
      const Vec3& p0 = s.positions[tri[0]];
      hit.ng = normalize(cross(s.positions[tri[1]] - p0, s.positions[tri[2]] - p0));
      hit.p = p;
      if (!s.normals.empty()) {
        float u = rh.hit.u, v = rh.hit.v;
        Vec3 n = s.normals[tri[0]] * (1.0f - u - v) + s.normals[tri[1]] * u + s.normals[tri[2]] * v;
        float len = length(n);
        hit.ns = len > 0 ? n / len : hit.ng;
        if (dot(hit.ns, hit.ng) < 0) hit.ns = -hit.ns;
      } else {
        hit.ns = hit.ng;
      }
      break;
    }
  }
  return true;
}

bool Scene::occluded(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r = toEmbreeRay(ray);
  rtcOccluded1(accel_->scene(), &context, &r);
  return r.tfar < 0;  // Embree sets tfar to -inf on a hit
}

float Scene::offsetFor(const Vec3& p) const {
  return kRelativeOffset * std::max(maxAbsComponent(p), 1e-2f * radius_);
}

Ray Scene::spawnRay(const SurfaceHit& hit, const Vec3& direction) const {
  Vec3 n = dot(hit.ng, direction) >= 0 ? hit.ng : -hit.ng;
  Ray r;
  r.origin = hit.p + n * offsetFor(hit.p);
  r.direction = direction;
  return r;
}

Ray Scene::spawnRayTo(const SurfaceHit& hit, const Vec3& target) const {
  Vec3 d = target - hit.p;
  Vec3 n = dot(hit.ng, d) >= 0 ? hit.ng : -hit.ng;
  Ray r;
  r.origin = hit.p + n * offsetFor(hit.p);
  Vec3 toTarget = target - r.origin;
  float dist = length(toTarget);
  r.direction = toTarget / dist;
  r.tMax = std::max(0.0f, dist - 2.0f * offsetFor(target));
  return r;
}

bool Scene::hasSpecular() const {
  for (const Shape& s : shapes)
    if (s.material >= 0 && materials[static_cast<std::size_t>(s.material)].isSpecular()) return true;
  return false;
}

std::size_t Scene::bvhBytes() const { return accel_ ? accel_->allocatedBytes() : 0; }

std::size_t Scene::geometryBytes() const {
  std::size_t b = 0;
  for (const Shape& s : shapes) b += s.bytes();
  return b;
}

std::size_t Scene::triangleCount() const {
  std::size_t n = 0;
  for (const Shape& s : shapes) n += s.triangleCount();
  return n;
}

}  // namespace lighting
