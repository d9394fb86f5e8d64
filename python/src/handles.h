#pragma once
// The C++ objects behind the module's Python classes, shared by the files that bind them.

#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>

#include "lighting/ala/ala_integrator.h"
#include "lighting/ala/irradiance_oracle.h"
#include "lighting/ala/shadow_oracle.h"
#include "lighting/ala/swarm.h"
#include "lighting/scene/scene.h"

namespace ala_python {

// ala.Scene: a loaded scene, shared by the renders and swarms made from it.
struct SceneHandle {
  std::shared_ptr<lighting::Scene> scene;
  std::string path;  // the file it was read from; empty for Scene.from_dict
};

// The oracles over a deployed swarm, built on first use (python/src/oracles.cpp).
struct SwarmOracles {
  std::unique_ptr<lighting::AlaShadowOracle> shadow;
  std::unique_ptr<lighting::AlaIrradianceOracle> irradiance;
};

// ala.Swarm: the ALA swarm of a scene, stepped phase by phase, with the integrator whose settings
// (the scene's render.ala) it was cast with and the scene it keeps alive.
struct SwarmHandle {
  std::shared_ptr<lighting::Scene> scene;
  std::unique_ptr<lighting::AlaIntegrator> integrator;
  lighting::AlaSwarmOptions options;
  std::unique_ptr<lighting::AlaSwarm> swarm;  // null once ala.render used it, or a phase was interrupted
  std::string gone;                           // why it is null
  std::atomic<bool> stop{false};              // polled by the cast (a Ctrl-C)
  SwarmOracles oracles;

  // The swarm; throws std::runtime_error saying why it is gone.
  lighting::AlaSwarm& live() {
    if (!swarm) throw std::runtime_error(gone);
    return *swarm;
  }
  // Drops the swarm (and the oracles over it), saying why.
  std::unique_ptr<lighting::AlaSwarm> takeAway(std::string why) {
    oracles = {};
    gone = std::move(why);
    return std::move(swarm);
  }
};

}  // namespace ala_python
