#include "lighting/scene/accel.h"

#include <stdexcept>

namespace lighting {

Accel::Accel() {
  device_ = rtcNewDevice(nullptr);
  if (!device_)
    throw std::runtime_error("Embree: cannot create a device (error " +
                             std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  rtcSetDeviceErrorFunction(device_, &Accel::onError, this);
  rtcSetDeviceMemoryMonitorFunction(device_, &Accel::onMemory, this);
}

Accel::~Accel() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

void Accel::onError(void* self, RTCError code, const char* message) {
  auto* accel = static_cast<Accel*>(self);
  std::lock_guard<std::mutex> lock(accel->errorMutex_);
  if (accel->error_.empty())
    accel->error_ =
        "error " + std::to_string(static_cast<int>(code)) + ": " + (message ? message : "(no message)");
}

bool Accel::onMemory(void* self, ssize_t bytes, bool /*post*/) {
  static_cast<Accel*>(self)->bytes_ += static_cast<long long>(bytes);
  return true;
}

void Accel::check(const char* during) {
  std::lock_guard<std::mutex> lock(errorMutex_);
  if (!error_.empty()) {
    std::string message = "Embree " + error_ + " (while " + during + ")";
    error_.clear();
    throw std::runtime_error(message);
  }
}

void Accel::build(const std::vector<Shape>& shapes) {
  if (scene_) rtcReleaseScene(scene_);
  scene_ = rtcNewScene(device_);
  // Robust traversal: watertight triangles, no rays slipping through shared edges.
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  check("creating the scene");

  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const Shape& s = shapes[i];
    RTCGeometry g = nullptr;
    if (s.kind == ShapeKind::Sphere) {
      g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_SPHERE_POINT);
      auto* v = static_cast<float*>(
          rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
      if (v) {
        v[0] = s.center.x;
        v[1] = s.center.y;
        v[2] = s.center.z;
        v[3] = s.radius;
      }
    } else {
      const bool quad = s.kind == ShapeKind::Quad;
      const unsigned perFace = quad ? 4 : 3;
      g = rtcNewGeometry(device_, quad ? RTC_GEOMETRY_TYPE_QUAD : RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), s.positions.size()));
      auto* idx = static_cast<unsigned*>(
          rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, quad ? RTC_FORMAT_UINT4 : RTC_FORMAT_UINT3,
                                  perFace * sizeof(unsigned), s.indices.size() / perFace));
      if (v && idx) {
        for (std::size_t k = 0; k < s.positions.size(); ++k) {
          v[3 * k + 0] = s.positions[k].x;
          v[3 * k + 1] = s.positions[k].y;
          v[3 * k + 2] = s.positions[k].z;
        }
        for (std::size_t k = 0; k < s.indices.size(); ++k) idx[k] = s.indices[k];
      }
    }
    check(("creating the geometry of shape '" + s.name + "'").c_str());
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(scene_, g, static_cast<unsigned>(i));
    rtcReleaseGeometry(g);
    check(("committing the geometry of shape '" + s.name + "'").c_str());
  }
  rtcCommitScene(scene_);
  check("building the BVH");
}

}  // namespace lighting
