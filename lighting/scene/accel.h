#pragma once
// The Embree side of a Scene: one device, one robust scene, one Embree geometry per Shape
// (geometry id == shape index). Embree errors become exceptions with context.

#include <embree3/rtcore.h>

#include <atomic>
#include <mutex>
#include <string>
#include <vector>

#include "lighting/scene/scene.h"

namespace lighting {

// An Embree ray (for rtcOccluded1) and ray-hit (for rtcIntersect1) from ours.
inline RTCRay toEmbreeRay(const Ray& ray) {
  RTCRay r;
  r.org_x = ray.origin.x;
  r.org_y = ray.origin.y;
  r.org_z = ray.origin.z;
  r.dir_x = ray.direction.x;
  r.dir_y = ray.direction.y;
  r.dir_z = ray.direction.z;
  r.tnear = ray.tMin;
  r.tfar = ray.tMax;
  r.time = 0;
  r.mask = 0xFFFFFFFFu;
  r.id = 0;
  r.flags = 0;
  return r;
}
inline RTCRayHit toEmbreeRayHit(const Ray& ray) {
  RTCRayHit rh;
  rh.ray = toEmbreeRay(ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

class Accel {
 public:
  Accel();
  ~Accel();
  Accel(const Accel&) = delete;
  Accel& operator=(const Accel&) = delete;

  void build(const std::vector<Shape>& shapes);
  RTCScene scene() const { return scene_; }
  RTCDevice device() const { return device_; }
  std::size_t allocatedBytes() const {
    return static_cast<std::size_t>(std::max<long long>(0, bytes_.load()));
  }

  // Throws std::runtime_error if Embree reported an error since the last check.
  void check(const char* during);

 private:
  static void onError(void* self, RTCError code, const char* message);
  static bool onMemory(void* self, ssize_t bytes, bool post);

  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::atomic<long long> bytes_{0};
  std::mutex errorMutex_;
  std::string error_;
};

}  // namespace lighting
