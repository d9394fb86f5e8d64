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
