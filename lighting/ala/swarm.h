#pragma once
// The ALA swarm: the three phases of paper 4 before rendering, on the framework runtime.
//   cast     castAgents (casting.h), then the agents are added to a framework Simulation of
//            the model in lighting/ala/ala_model.json
//   network  Simulation::initialise builds the model's graphs: the `light_path` chains (one
//            per cast ray, ordered by crossings) and the `proximity` kNN network (k from the
//            model file). Agents never move, so the network built before deployment is the
//            one "after all sensors are deployed" (4.3).
//   deploy   one Simulation step: the gold miner behaviour deploys every agent's sensors
//            (over several ranks, each steps its share of the agents and the ranks join them).
// Each phase is a named phase of a framework::PhaseSequence (kAlaPhases), run one at a time by
// stepPhase() (`ala simulate`) or all at once by build(); each runs once, so stepping past the
// deployment does nothing (never a second deployment), and each is timed.

#include <memory>
#include <string>
#include <vector>

#include "framework/sim/phase_sequence.h"
#include "framework/sim/simulation.h"
#include "lighting/ala/casting.h"
#include "lighting/ala/distributed_cast.h"
#include "lighting/ala/gold_miner.h"

namespace lighting {

struct AlaSwarmOptions {
  std::int64_t agents = 50000;  // rays cast
  std::uint64_t seed = 0;
  int threads = 0;
  int maxCrossings = kMaxCrossings;
  int maxBounces = kMaxAgentBounces;
  std::string modelFile;                    // empty: $ALA_MODEL_FILE if set, else the built-in model
  const std::atomic<bool>* stop = nullptr;  // polled by casting and before each phase (core/interrupt.h)
  // The ranks the casting and the deployment are split over (distributed_cast.h).
  const framework::Comm* comm = nullptr;
  // The sensor kinds the caller reads (a renderer: the kinds its oracles read); empty: deploy
  // every kind the model lists. A gold miner's kinds that no caller reads and that come after
  // the last kind it reads are not deployed (trimUnreadKinds); leading ones stay, so the kinds
  // that are deployed get the same sensors either way.
  std::vector<std::string> deployOnly;
};

// Drops from every `ala.gold_miner` behaviour of agent type 'Agent' the trailing kinds of its
// "kinds" parameter that are not in `read`, and returns the dropped kinds (in model order, each
// once). Exact: a kind's sensors depend only on the kinds before it in the list (the shared
// `max_sensors` bound counts them, the random stream is keyed by the kind's place), so the
// kinds kept are deployed sensor for sensor as with the whole list. An empty `read` drops none.
std::vector<std::string> trimUnreadKinds(framework::ModelDescription& model,
                                         const std::vector<std::string>& read);

// The model lighting/ala/ala_model.json as it was when the program was built (embedded, so an
// installed or moved binary has it); it is installed as share/ala/ala_model.json to copy and
// retune, and ALA_MODEL_FILE (or AlaSettings::modelFile) points the program at such a copy.
const std::string& builtInAlaModel();
// The name errors in the built-in model are reported under.
inline constexpr const char* kBuiltInAlaModelName = "ala_model.json (built in)";

// The swarm's phases, in order (the names `ala simulate --until` takes).
inline constexpr const char* kAlaPhases[] = {"cast", "network", "deploy"};

class AlaSwarm {
 public:
  AlaSwarm() = default;
  AlaSwarm(const AlaSwarm&) = delete;
  AlaSwarm& operator=(const AlaSwarm&) = delete;

  // Casts, builds the networks and deploys the sensors: begin() then every phase. Throws
  // json::InputError for a bad model file (naming its path) and framework::ModelError for a bad
  // model.
  void build(const Scene& scene, const AlaSwarmOptions& options);
  // Loads the model and creates the simulation (no agents yet) and declares the phases; the
  // scene must outlive the swarm. Throws as build() does.
  void begin(const Scene& scene, const AlaSwarmOptions& options);
  // Runs the next phase (after begin()); returns false, running nothing, once the deployment
  // has run.
  bool stepPhase() { return phases_.runNext(); }
  framework::PhaseSequence& phases() { return phases_; }
  const framework::PhaseSequence& phases() const { return phases_; }

  // The simulation; throws std::logic_error after release().
  framework::Simulation& simulation();
  const framework::Simulation& simulation() const;
  const framework::AgentPopulation& agents() const { return simulation().population("Agent"); }
  // What a tool reads of the deployed swarm, typed (before release(); throws std::logic_error
  // after): every agent's position, in population order, and every irradiance sensor (Table 1)
  // with its position and its reading `value` (the luminance of its total irradiance).
  std::vector<Vec3> agentPositions() const;
  struct SensorReadings {
    std::vector<Vec3> positions;
    std::vector<float> values;
  };
  SensorReadings irradianceReadings() const;
  // Frees the simulation (agents, sensor store, graphs, mailboxes), the cast agents' list and
  // the swarm's share of the agent kd-tree once the oracles hold what rendering reads (the
  // shadow oracle holds its own share of the kd-tree); the cast's counts, the phase times and
  // castAgentsBytes() stay.
  void release();
  bool released() const { return !sim_; }
  // The cast: its counts always, its agents until release().
  const CastResult& cast() const { return cast_; }
  // The bytes of the cast agents' list, as it was before release().
  std::size_t castAgentsBytes() const { return castAgentsBytes_; }
  // The kd-tree over every cast agent (the environment's `agent_index`), shared with the
  // shadow oracle; null after release().
  std::shared_ptr<const framework::SpatialIndex> agentIndex() const { return agentIndex_; }

  double castSeconds() const { return phases_.seconds("cast"); }
  double networkSeconds() const { return phases_.seconds("network"); }
  double deploySeconds() const { return phases_.seconds("deploy"); }
  // The sensor kinds not deployed because no caller reads them (AlaSwarmOptions::deployOnly).
  const std::vector<std::string>& skippedKinds() const { return skippedKinds_; }

 private:
  void castPhase(const Scene& scene, const AlaSwarmOptions& options);

  std::shared_ptr<const framework::SpatialIndex> agentIndex_;
  std::unique_ptr<framework::Simulation> sim_;
  std::string modelName_;
  std::vector<std::string> skippedKinds_;
  CastResult cast_;
  std::size_t castAgentsBytes_ = 0;
  framework::PhaseSequence phases_;
};

}  // namespace lighting
