#pragma once
// framework::Vec3 (agent variables, sensor positions) and lighting::Vec3 have the same layout;
// the framework does not know the renderer's type, so values cross here.

#include "framework/model/value_type.h"
#include "lighting/core/math.h"

namespace lighting {

inline framework::Vec3 toFramework(const Vec3& v) { return {v.x, v.y, v.z}; }
inline Vec3 fromFramework(const framework::Vec3& v) { return {v.x, v.y, v.z}; }

}  // namespace lighting
