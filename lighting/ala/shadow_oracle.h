#pragma once
// The shadow oracle (paper 4.4): the agents' answer to "should I trace this shadow ray?"
// (AlaShadowOracle, a ShadowOracle). Its vocabulary:
//   voters      the closest agent to the point (agent kd-tree) and its proximity-network
//               neighbours; only agents of the asked light, within `shadowRadius` scene radii, on
//               a surface facing the same way (normal cosine > 0.7 with the side facing the
//               light) vote. Fewer than `shadowMinAgents` voters: Unknown (trace).
//   vote        each voter answers the paper's question: (sum of its penumbra sensors - median)
//               > 0 means YES, in penumbra or shadow. The robust answer is the median of the
//               votes (YES when at least half say YES): then Unknown, the shadow ray is traced.
//   evidence    what a voter's penumbra sensors saw (PenumbraEvidence): every light sample
//               unblocked, every one blocked, or a mix. A NO becomes Visible only when every
//               voter crossed 0 surfaces towards that light and saw every sample unblocked;
//               Occluded only when every voter crossed > 0 surfaces and saw every sample
//               blocked; anything else (variation) stays Unknown. So the oracle answers only
//               where all the local evidence agrees, and traces elsewhere.
//   An area light that straddles the plane of the point (both sides see it): Unknown.

#include <tbb/enumerable_thread_specific.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "framework/graph/spatial_index.h"
#include "lighting/ala/oracle_settings.h"
#include "lighting/ala/swarm.h"
#include "lighting/render/direct_light.h"

namespace lighting {

// What an agent's penumbra sensors saw of its light's samples.
enum class PenumbraEvidence : std::uint8_t {
  Unblocked,  // every light sample of every penumbra sensor unblocked
  Mixed,      // some blocked and some not, or no penumbra sensor
  Blocked,    // every light sample of every penumbra sensor blocked
};

class AlaShadowOracle : public ShadowOracle {
 public:
  AlaShadowOracle(const Scene& scene, const AlaSwarm& swarm, const AlaOracleSettings& settings);
  AlaShadowOracle(const AlaShadowOracle&) = delete;  // uncounted() refers to this object
  AlaShadowOracle& operator=(const AlaShadowOracle&) = delete;
  Visibility visibility(const SurfaceHit& hit, int light) const override;
  // The same answers, not counted: the light samples at gather rays' landing points
  // (SourceDirect::Sample) ask here, so that the counts stay the camera hits' shadow questions
  // (the per-pixel AOV's; and the cache, built on every rank, is not counted once per rank).
  const ShadowOracle& uncounted() const { return uncounted_; }
  OracleAnswers answers() const;
  void setAnswers(const OracleAnswers& total);  // replaces the counts (the sums over ranks)
  std::size_t bytes() const;                    // the voters and their slots
  std::size_t networkBytes() const;             // their proximity network
  std::size_t indexBytes() const;               // the kd-tree over every agent (its closest agent)

 private:
  // What a vote reads of one agent, 32 bytes: of its crossings only whether there were any.
  struct Voter {
    Vec3 position, normal;
    std::int32_t light;
    bool yes;  // the paper's answer: sum of penumbra sensors - median > 0
    PenumbraEvidence evidence;
    bool reflected;  // cast by a reflection (casting.h): its penumbra sensors are its evidence
    bool crossed;    // it crossed surfaces between its light and itself (crossings > 0)
  };
  static_assert(sizeof(Voter) == 32, "a voter is read per vote: keep it to half a cache line");
  struct Uncounted final : ShadowOracle {
    explicit Uncounted(const AlaShadowOracle& o) : oracle(o) {}
    Visibility visibility(const SurfaceHit& hit, int light) const override {
      return oracle.decide(hit, light);
    }
    const AlaShadowOracle& oracle;
  };
  void readVoters(const framework::AgentPopulation& pop);
  void readNetwork(const AlaSwarm& swarm);
  Visibility decide(const SurfaceHit& hit, int light) const;  // vote(), remembered per thread
  Visibility vote(const SurfaceHit& hit, int light) const;
  static std::uint64_t nextSerial();
  Uncounted uncounted_{*this};
  const Scene& scene_;
  AlaOracleSettings settings_;
  std::shared_ptr<const framework::SpatialIndex> agents_;
  std::vector<Voter> voters_;                        // by slot (Morton order)
  std::vector<std::uint32_t> slotOf_;                // population index -> slot
  std::vector<std::uint32_t> offsets_, neighbours_;  // the proximity network, by slot
  float radius_ = 0;
  std::uint64_t serial_;  // this oracle among all built in the process: the key of decide()'s memory
  mutable tbb::enumerable_thread_specific<OracleAnswers> answers_;
};

}  // namespace lighting
