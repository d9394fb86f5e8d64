#pragma once
// Surface materials as plain data. The scattering code lives in lighting/render/bsdf.h and is
// shared by every integrator.

#include <string>

#include "lighting/core/math.h"

namespace lighting {

enum class MaterialType { Diffuse, Mirror, Glass, Emission };

struct Material {
  std::string name;
  MaterialType type = MaterialType::Diffuse;
  Rgb albedo{0.5f};    // Diffuse: reflectance in [0, 1]
  Rgb specular{1.0f};  // Mirror: reflectance; Glass: transmittance and reflectance tint
  float ior = 1.5f;    // Glass: index of refraction (> 1), relative to the outside medium
  Rgb radiance{0.0f};  // Emission: emitted radiance

  bool isSpecular() const { return type == MaterialType::Mirror || type == MaterialType::Glass; }
  bool isDiffuse() const { return type == MaterialType::Diffuse; }
};

}  // namespace lighting
