// The integrators `ala render --integrator NAME` knows.
#include <stdexcept>

#include "lighting/integrators/path/path_tracer.h"
#include "lighting/integrators/pm/photon_mapper.h"
#include "lighting/render/integrator.h"

namespace lighting {

std::string knownIntegrators() { return "path, pm"; }

std::unique_ptr<Integrator> makeIntegrator(const std::string& name) {
  if (name == "path") return std::make_unique<PathTracer>();
  if (name == "pm") return std::make_unique<PhotonMapper>();
  throw std::invalid_argument("unknown integrator '" + name + "' (known: " + knownIntegrators() + ")");
}

}  // namespace lighting
