#pragma once
// The shadow-photon shortcut (Jensen and Christensen 1995) as a ShadowOracle: among the
// nearest direct and shadow photons of the asked light, all direct means the light is
// visible, all shadow means it is blocked; a mix (a penumbra) or too few photons means "trace
// the shadow ray".

#include "lighting/integrators/pm/pm_settings.h"
#include "lighting/photon/photon_maps.h"
#include "lighting/render/direct_light.h"

namespace lighting {

class ShadowPhotonOracle : public ShadowOracle {
 public:
  ShadowPhotonOracle(const Scene& scene, const PhotonMaps& maps, const PmSettings& settings)
      : scene_(scene), maps_(maps), settings_(settings) {}
  Visibility visibility(const SurfaceHit& hit, int light) const override;

 private:
  const Scene& scene_;
  const PhotonMaps& maps_;
  PmSettings settings_;
};

}  // namespace lighting
