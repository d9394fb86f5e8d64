#include "lighting/ala/irradiance_oracle.h"

#include <algorithm>

#include "lighting/ala/sensors.h"

namespace lighting {

namespace {
// The raw bits of three sample numbers key a stream for the recomputing gather, so it stays a
// function of the pixel sample.
Sampler streamFrom(Sampler& sampler) {
  auto bits = [&] { return static_cast<std::uint64_t>(sampler.next1D() * 16777216.0f); };
  std::uint64_t a = bits(), b = bits(), c = bits();
  return Sampler(framework::CounterRng(a, b, c, 0xA1A));
}
}  // namespace

AlaIrradianceOracle::AlaIrradianceOracle(const Scene& scene, const AlaSwarm& swarm,
                                         const AlaOracleSettings& settings, const framework::Comm* comm,
                                         const PhotonMaps* caustics)
    : scene_(scene), settings_(settings), field_(scene, swarm, settings) {
  const framework::Comm one;
  const framework::Comm& ranks = comm ? *comm : one;
  if (settings_.guideAgents > 0) {
    // Only the reflected agents: like the photon mapper's global photons, they carry the light
    // that arrives after a diffuse bounce, which is what the gather integrates (the agents cast
    // straight from the lights point at the lights, whose light the gather does not count).
    std::vector<Photon> guide;
    for (const CastAgent& a : swarm.cast().agents)
      if (a.bounces > 0) guide.push_back({a.position, a.wi, a.normal, a.power, a.light});
    guide_.build(std::move(guide));
  }
  if (caustics && !caustics->caustic().empty()) field_.addCaustics(*caustics);
  field_.probe(ranks);
  const std::uint64_t seed = swarm.simulation().seed();
  if (settings_.refinement == SensorRefinement::Solve) {
    transport_ = solveSensorTransport(scene_, field_, settings_, seed, ranks);
  } else {
    transport_ = refineSensorsByPasses(field_, settings_, seed, ranks, [&](std::size_t s, Sampler& rng) {
      return gatherSensors(field_.position(s), field_.normal(s), settings_.refineRays, rng, nullptr);
    });
  }
}

SensorValue AlaIrradianceOracle::landingValue() const {
  return settings_.sourceDirect == SourceDirect::Sample ? SensorValue::IndirectCaustic : SensorValue::Total;
}

void AlaIrradianceOracle::keepOnlyWhatIsRead(bool cameraBlend) {
  if (cameraBlend)
    field_.keepOnly({landingValue(), SensorValue::Indirect});
  else
    field_.keepOnly({landingValue()});
}

// Where sensors serve: their indirect (and caustic) blend plus the direct light of one light
// sample there (its shadow ray asked to the shadow oracle), or with SourceDirect::Sensors their
// total blend. Elsewhere one light sample plus a cosine ray onwards (final_gather.h's
// unservedIrradiance), so a region no sensor reaches (a room lit only through a doorway) still
// passes its indirect light on.
Rgb AlaIrradianceOracle::landingIrradiance(const Vec3& at, const Vec3& atNormal, Sampler& sampler,
                                           std::uint64_t* rays) const {
  const bool sample = settings_.sourceDirect == SourceDirect::Sample;
  return unservedIrradiance(scene_, at, atNormal, sampler, rays, [&](const Vec3& p, const Vec3& n, Rgb& E) {
    const SensorField::Blend b = field_.blend(p, n, settings_.sourceLookup, landingValue());
    if (b.used == 0) return false;
    E = sample ? b.value + sampleDirectIrradiance(scene_, p, n, 1, sampler, rays, shadowOracle_) : b.value;
    return true;
  });
}

Rgb AlaIrradianceOracle::irradiance(const Vec3& p, const Vec3& n, Sampler& sampler, RayCounts& counts) const {
  std::uint64_t rays = 0;
  const Rgb E = landingIrradiance(p, n, sampler, &rays);
  counts.indirect += rays;
  return E;
}

Rgb AlaIrradianceOracle::gatherSensors(const Vec3& p, const Vec3& n, int rays, Sampler& rng,
                                       std::uint64_t* rayCount) const {
  // The sensors' gather (sensors.h), whose hits read the irradiance where they land: one more
  // bounce.
  return cosineGather(scene_, {p, n}, rays, rng, rayCount, [&](const SensorSite& at, Sampler& r) {
    return landingIrradiance(at.p, at.n, r, rayCount);
  });
}

Rgb AlaIrradianceOracle::cameraIndirect(const Vec3& p, const Vec3& n, Sampler& sampler,
                                        RayCounts& counts) const {
  OracleAnswers& count = answers_.local();
  // (mean distance to the closest sensors - median) > 0: recompute; else the blend.
  const SensorField::Blend b = field_.blend(p, n, settings_.irradianceLookup, SensorValue::Indirect);
  const bool served = b.used > 0 && b.used >= settings_.irradianceMinSensors;
  if (served && b.meanDistance - field_.medianDistance() <= 0) {
    ++count.interpolated;
    recordDecision(counts, IrradianceDecision::Interpolated);  // the per-pixel AOV (render/aov.h)
    return b.value;
  }
  ++count.recomputed;
  recordDecision(
      counts, served ? IrradianceDecision::RecomputedSensorsFar : IrradianceDecision::RecomputedFewSensors);
  Sampler rng = streamFrom(sampler);
  std::uint64_t rays = 0;
  const Rgb E = gatherSensors(p, n, settings_.recomputeRays, rng, &rays);
  counts.indirect += rays;
  return E;
}

bool AlaIrradianceOracle::fluxHistogram(const Vec3& p, const Frame& frame, int thetaCells, int phiCells,
                                        std::vector<float>& cells) const {
  const int counted = guideHistogram(guide_, settings_.guideAgents, settings_.guideRadius * scene_.radius(),
                                     p, frame, thetaCells, phiCells, cells);
  // Too few agents make a histogram that sends the extra rays to a few cells at random; the
  // gather is then better without one (the extra rays go to the first strata, allocate()).
  if (counted < settings_.guideMinAgents) {
    std::fill(cells.begin(), cells.end(), 0.0f);
    return false;
  }
  return true;
}

OracleAnswers AlaIrradianceOracle::answers() const { return OracleAnswers::total(answers_); }

void AlaIrradianceOracle::setAnswers(const OracleAnswers& total) { OracleAnswers::assign(answers_, total); }

}  // namespace lighting
