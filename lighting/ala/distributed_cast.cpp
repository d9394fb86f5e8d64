#include "lighting/ala/distributed_cast.h"

#include <type_traits>

#include "framework/model/model_error.h"

namespace lighting {

static_assert(std::is_trivially_copyable_v<CastAgent>, "agents travel between ranks as bytes");

CastResult castAgentsOver(const framework::Comm& comm, const Scene& scene, const CastOptions& options) {
  if (!comm.distributed()) {
    CastOptions all = options;
    all.first = 0;
    all.end = -1;
    return castAgents(scene, all);
  }
  CastOptions mine = options;
  const framework::IndexRange range = comm.share(options.agents, kCastShareBlock);
  mine.first = range.begin;
  mine.end = range.end;
  CastResult part = castAgents(scene, mine);
  framework::ByteWriter out;
  out.putVector(part.agents).put(part.rays).putVector(part.castPerLight);
  part = CastResult();
  std::vector<framework::Bytes> blobs = comm.allgather(out.bytes());
  CastResult all;
  all.castPerLight.assign(scene.lights.size(), 0);
  for (framework::Bytes& blob : blobs) {
    framework::ByteReader in(blob);
    CastResult theirs;
    in.appendVector(theirs.agents);
    theirs.rays = in.get<std::uint64_t>();
    in.appendVector(theirs.castPerLight);
    appendCasts(all, std::move(theirs));
    blob = framework::Bytes();
  }
  // Every cast index was cast by one rank; castAgents counts a range empty of lights as 0.
  all.cast = options.agents > 0 && !scene.lights.empty() ? static_cast<std::uint64_t>(options.agents) : 0;
  return all;
}

void stepAgentsOver(const framework::Comm& comm, framework::Simulation& sim, const std::string& agentType) {
  if (!comm.distributed()) {
    sim.step();
    return;
  }
  framework::AgentPopulation& pop = sim.population(agentType);
  const framework::IndexRange range = comm.share(static_cast<std::int64_t>(pop.size()), kDeployShareBlock);
  const std::size_t before = pop.size();
  sim.stepSlice(agentType, static_cast<std::size_t>(range.begin), static_cast<std::size_t>(range.end));
  // Births and deaths of a slice stay with its rank (Simulation::stepSlice): such a model's
  // step cannot be joined.
  if (pop.size() != before)
    throw framework::ModelError("the model's step added or removed '" + agentType +
                                "' agents: it cannot be split over ranks; run it in one process");
  framework::ByteWriter out;
  pop.saveRange(out, static_cast<std::size_t>(range.begin), static_cast<std::size_t>(range.end));
  std::vector<framework::Bytes> blobs = comm.allgather(out.bytes());
  // The ranges in rank order are the agents in order: the store is rebuilt as one step builds it.
  pop.sensors().clear();
  for (framework::Bytes& blob : blobs) {
    framework::ByteReader in(blob);
    pop.loadRange(in);
    blob = framework::Bytes();
  }
}

}  // namespace lighting
