#pragma once
// Bidirectional path tracing: the bidirectional core of lighting/integrators/vcm/ without
// vertex merging (every (s, t) technique, MIS-weighted; docs/bidirectional.md).

#include "lighting/integrators/vcm/vcm_integrator.h"

namespace lighting {

class BdptIntegrator : public BidirIntegrator {
 public:
  explicit BdptIntegrator(BidirSettings settings = {}) : BidirIntegrator(std::move(settings), false) {}
};

}  // namespace lighting
