#include "lighting/ala/shadow_oracle.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <span>

#include "lighting/photon/light_side.h"
#include "lighting/photon/same_surface.h"

namespace lighting {

AlaShadowOracle::AlaShadowOracle(const Scene& scene, const AlaSwarm& swarm, const AlaOracleSettings& settings)
    : scene_(scene),
      settings_(settings),
      agents_(swarm.agentIndex()),
      radius_(settings.shadowRadius * scene.radius()),
      serial_(nextSerial()) {
  readVoters(swarm.agents());
  readNetwork(swarm);
}

// Each agent's vote and evidence, read from its penumbra sensors once.
void AlaShadowOracle::readVoters(const framework::AgentPopulation& pop) {
  const framework::SensorStore& sensors = pop.sensors();
  const auto value = sensors.field<float>("penumbra", "value");
  const auto blockedSamples = sensors.field<std::uint8_t>("penumbra", "blocked");
  const auto samples = sensors.field<std::uint8_t>("penumbra", "samples");
  auto position = pop.column<framework::Vec3>("position");
  auto normal = pop.column<framework::Vec3>("normal");
  auto light = pop.column<std::int32_t>("light");
  auto crossings = pop.column<std::int32_t>("crossings");
  auto bounces = pop.column<std::int32_t>("bounces");
  // The voters in Morton order of their positions (slots): an agent's network neighbours lie
  // near it, so a query reads a few cache lines instead of one per voter. The answers do not
  // depend on the order (vote() counts and ANDs over the voters).
  const std::vector<std::uint32_t> order =
      framework::mortonOrder(std::span<const framework::Vec3>(position.data(), pop.size()));
  slotOf_.assign(pop.size(), 0);
  for (std::size_t s = 0; s < order.size(); ++s) slotOf_[order[s]] = static_cast<std::uint32_t>(s);
  voters_.resize(pop.size());
  for (std::size_t i = 0; i < pop.size(); ++i) {
    Voter& v = voters_[slotOf_[i]];
    v.position = position[i];
    v.normal = normal[i];
    v.light = light[i];
    v.crossed = crossings[i] > 0;
    v.reflected = bounces[i] > 0;
    double sum = 0;
    int ordinal = 0, unblocked = 0, blocked = 0;
    for (std::uint32_t s = sensors.begin(i); s < sensors.end(i); ++s) {
      if (sensors.kinds()[s] != value.kind) continue;
      ++ordinal;
      sum += sensors.get(value, s);
      int b = sensors.get(blockedSamples, s);
      if (b == 0) ++unblocked;
      if (b == sensors.get(samples, s)) ++blocked;
    }
    v.yes = sum - settings_.penumbraMedian > 0;
    v.evidence = ordinal == 0           ? PenumbraEvidence::Mixed
                 : unblocked == ordinal ? PenumbraEvidence::Unblocked
                 : blocked == ordinal   ? PenumbraEvidence::Blocked
                                        : PenumbraEvidence::Mixed;
  }
}

// The proximity network as adjacency lists over slots (both directions).
void AlaShadowOracle::readNetwork(const AlaSwarm& swarm) {
  const framework::AgentPopulation& pop = swarm.agents();
  const framework::MessageGraph& g = swarm.simulation().graph("proximity");
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  pairs.reserve(g.edgeCount() * 2);
  for (const framework::GraphEdge& e : g.edges()) {
    auto a = pop.indexOf(e.from), b = pop.indexOf(e.to);
    if (!a || !b) continue;
    const std::uint32_t sa = slotOf_[*a], sb = slotOf_[*b];
    pairs.emplace_back(sa, sb);
    if (!g.directed()) pairs.emplace_back(sb, sa);
  }
  std::sort(pairs.begin(), pairs.end());
  offsets_.assign(pop.size() + 1, 0);
  for (const auto& [a, b] : pairs) ++offsets_[a + 1];
  for (std::size_t i = 0; i < pop.size(); ++i) offsets_[i + 1] += offsets_[i];
  neighbours_.resize(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) neighbours_[k] = pairs[k].second;
}

std::uint64_t AlaShadowOracle::nextSerial() {
  static std::atomic<std::uint64_t> serials{0};
  return ++serials;  // never 0, the serial of no oracle
}

Visibility AlaShadowOracle::visibility(const SurfaceHit& hit, int light) const {
  OracleAnswers& count = answers_.local();
  const Visibility v = decide(hit, light);
  ++(v == Visibility::Visible ? count.visible : v == Visibility::Occluded ? count.occluded : count.traced);
  return v;
}

Visibility AlaShadowOracle::decide(const SurfaceHit& hit, int light) const {
  // The last question asked on this thread, and its answer: a camera hit asks once per light
  // sample (AlaSettings::directSamples), all at the same point, and the answer depends on the
  // point, its normal and the light only.
  struct Last {
    std::uint64_t oracle = 0;
    Vec3 p, ng;
    int light = -1;
    Visibility answer = Visibility::Unknown;
  };
  thread_local Last last;
  if (last.oracle == serial_ && last.light == light && last.p.x == hit.p.x && last.p.y == hit.p.y &&
      last.p.z == hit.p.z && last.ng.x == hit.ng.x && last.ng.y == hit.ng.y && last.ng.z == hit.ng.z)
    return last.answer;
  const Visibility answer = vote(hit, light);
  last = {serial_, hit.p, hit.ng, light, answer};
  return answer;
}

Visibility AlaShadowOracle::vote(const SurfaceHit& hit, int light) const {
  if (voters_.empty()) return Visibility::Unknown;
  const Vec3 side = sideSeeingWholeLight(scene_.lights[static_cast<std::size_t>(light)], hit);
  if (isBlack(side)) return Visibility::Unknown;
  thread_local std::vector<framework::SpatialIndex::Neighbour> nearest;
  agents_->kNearest(hit.p, 1, nearest);
  if (nearest.empty()) return Visibility::Unknown;
  const std::uint32_t closest = slotOf_[nearest.front().index];
  const float r2 = radius_ * radius_;
  int votes = 0, yes = 0;
  bool allLit = true, allShadowed = true;
  // Voters on the query's surface only (normal, and the disc of same_surface.h); an agent of
  // another surface within the radius that does not lie behind the query's plane is evidence
  // of an obstacle (a wall on this floor, with lit agents coplanar beyond it): trace.
  const SurfaceQuery q = surfaceQuery(hit.p, side, radius_, kShadowVoterCos);
  bool evidence = false;
  auto consider = [&](std::uint32_t i) {
    const Voter& v = voters_[i];
    Vec3 d = v.position - hit.p;
    if (dot(d, d) > r2) return;
    if (!onSameSurface(q, v.position, v.normal)) {
      evidence = evidence || isObstacleEvidence(q, v.position, v.normal);
      return;
    }
    if (v.light != light) return;
    ++votes;
    if (v.yes) ++yes;
    // A reflected agent (casting.h) has no crossings towards the light: its penumbra sensors
    // are its only evidence.
    if (!((v.reflected || !v.crossed) && v.evidence == PenumbraEvidence::Unblocked)) allLit = false;
    if (!((v.reflected || v.crossed) && v.evidence == PenumbraEvidence::Blocked)) allShadowed = false;
  };
  // Once there is evidence of an obstacle, or one voter that is not lit and one that is not
  // shadowed, every answer below is Unknown: the remaining voters cannot change it.
  auto settled = [&] { return evidence || (!allLit && !allShadowed); };
  consider(closest);
  for (std::uint32_t k = offsets_[closest]; k < offsets_[closest + 1] && !settled(); ++k)
    consider(neighbours_[k]);
  if (evidence || votes < settings_.shadowMinAgents) return Visibility::Unknown;
  if (2 * yes >= votes) return Visibility::Unknown;  // the median answer is YES: trace
  if (allLit) return Visibility::Visible;
  if (allShadowed) return Visibility::Occluded;
  return Visibility::Unknown;
}

OracleAnswers AlaShadowOracle::answers() const { return OracleAnswers::total(answers_); }

void AlaShadowOracle::setAnswers(const OracleAnswers& total) { OracleAnswers::assign(answers_, total); }

std::size_t AlaShadowOracle::bytes() const {
  return voters_.capacity() * sizeof(Voter) + slotOf_.capacity() * sizeof(std::uint32_t);
}

std::size_t AlaShadowOracle::networkBytes() const {
  return (offsets_.capacity() + neighbours_.capacity()) * sizeof(std::uint32_t);
}

std::size_t AlaShadowOracle::indexBytes() const { return agents_ ? agents_->bytes() : 0; }

}  // namespace lighting
