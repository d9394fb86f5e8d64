#pragma once
// Pinhole camera from a look-at frame and a vertical field of view.

#include "lighting/core/math.h"

namespace lighting {

class Camera {
 public:
  Camera() = default;
  Camera(const Vec3& position, const Vec3& lookAt, const Vec3& up, float verticalFovDeg)
      : position_(position), fovDeg_(verticalFovDeg) {
    forward_ = normalize(lookAt - position);
    right_ = normalize(cross(forward_, up));
    up_ = cross(right_, forward_);
    tanHalf_ = std::tan(0.5f * verticalFovDeg * kPi / 180.0f);
  }

  // (sx, sy) in pixels with (0, 0) the top-left corner of the image.
  Ray generateRay(float sx, float sy, int width, int height) const {
    float aspect = static_cast<float>(width) / static_cast<float>(height);
    float ndcX = (2.0f * sx / static_cast<float>(width) - 1.0f) * tanHalf_ * aspect;
    float ndcY = (1.0f - 2.0f * sy / static_cast<float>(height)) * tanHalf_;
    Ray r;
    r.origin = position_;
    r.direction = normalize(forward_ + right_ * ndcX + up_ * ndcY);
    return r;
  }

  // The inverse of generateRay: the raster position (sx, sy) whose ray passes through `p`, and
  // the distance from the camera to `p`. False for a point behind the camera or on its plane.
  bool project(const Vec3& p, int width, int height, float& sx, float& sy, float& distance) const {
    Vec3 d = p - position_;
    float z = dot(d, forward_);
    if (!(z > 0)) return false;
    float aspect = static_cast<float>(width) / static_cast<float>(height);
    float ndcX = dot(d, right_) / (z * tanHalf_ * aspect), ndcY = dot(d, up_) / (z * tanHalf_);
    sx = 0.5f * (ndcX + 1.0f) * static_cast<float>(width);
    sy = 0.5f * (1.0f - ndcY) * static_cast<float>(height);
    distance = length(d);
    return true;
  }

  const Vec3& position() const { return position_; }
  const Vec3& forward() const { return forward_; }
  float verticalFovDeg() const { return fovDeg_; }

 private:
  Vec3 position_, forward_{0, 0, -1}, right_{1, 0, 0}, up_{0, 1, 0};
  float tanHalf_ = 1.0f;
  float fovDeg_ = 90.0f;
};

}  // namespace lighting
