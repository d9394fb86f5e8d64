#include "lighting/ala/run_checks.h"

#include "lighting/ala/model_file.h"
#include "lighting/ala/swarm.h"
#include "lighting/core/memory_budget.h"
#include "lighting/photon/photon.h"

namespace lighting {

namespace {
// What one cast costs once deployed, for the memory guard: measured 1,016 B per cast on the
// Cornell box at 50,000 casts (agents 8.2 MB, ~15 sensors each 29.0 MB, both networks 13.5 MB;
// docs/ala.md). A scene whose rays escape stores less per cast, so the guard may refuse a count
// that would just have fitted; it refuses only beyond 90% of the machine's memory.
constexpr double kBytesPerCast = 1000.0;
// The caustic map's worst case: every photon emitted leaves at most one caustic record (the
// first diffuse hit after only mirrors and glass), and the records are held twice while the
// tracer joins its blocks (photon_tracer.cpp).
constexpr double kWorstBytesPerCausticPhoton = 2.0 * sizeof(Photon);
}  // namespace

void preflightAgents(const Scene& scene, std::int64_t agents, std::int64_t photons,
                     const std::string& modelFile, const SettingOrigin& origin) {
  requireMemory(static_cast<double>(agents) * kBytesPerCast,
                origin("agents") + ": the agents and their sensors");
  if (scene.hasSpecular())
    requireMemory(static_cast<double>(photons) * kWorstBytesPerCausticPhoton,
                  origin("photons") + ": the caustic map (at most one record per photon emitted)");
  loadAlaModel(modelFile);  // throws InputError with the file and the JSON path
}

std::vector<RunInput> alaModelInputs(const std::string& modelFile) {
  const std::string name = alaModelName(modelFile);
  if (name == kBuiltInAlaModelName) return {};
  return {{modelFile.empty() ? "ALA_MODEL_FILE" : "the ALA model file (model_file)", name}};
}

}  // namespace lighting
