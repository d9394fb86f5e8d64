#pragma once
// The guide field of `--integrator ala-path` (ala_path_integrator.h): what the agents cast from
// the lights know, before the first pixel, about the light arriving near each surface point,
// stored per site so that a path vertex reads it with one hash lookup.
//   site       a voxel of the scene's bounds (edge `cell` x the scene's radius) and the dominant
//              axis and sign of a surface normal (six classes, so the two faces of a thin wall
//              are two sites): every voxel-and-class where an agent landed is one
//   guide      at a site where at least `minAgents` reflected agents arrived (those that carry the
//              light of a diffuse bounce, as the photon mapper's global photons do), the flux of
//              the reflected agents of the site and its 26 neighbours on the same plane, by the
//              (sin^2 theta, phi) cell of the direction they arrived from in their own normal's
//              frame (as guideHistogram, photon_maps.h), mixed with a uniform share: a piecewise
//              density over the hemisphere, cosine-weighted within each cell, that a vertex reads
//              in its own normal's frame
//   caustics   where caustic photons (light that reached the surface through mirrors and glass
//              only, which next-event estimation never finds) landed near the site, their flux
//              density by the cell they arrived through joins the guide (and their irradiance the
//              site's), so that the paths are sent towards the glass that focuses the light;
//              and up to `causticLobes` of them become the site's caustic lobes: each a point
//              its photon's way back to the light shows (the light's mirror image, or where the
//              photon left the glass), towards which a vertex near the site draws directions
//              from a narrow lobe (a cell of the guide is far wider than the bundle of directions
//              through a mirror or glass that reaches a small lamp)
//   irradiance the luminance of the irradiance sensors' total (direct, and indirect as their
//              transport solved it) at the site's centroid, negative where no sensor serves; or,
//              built without sensors, the agents' own flux density there (the flux of every
//              agent on the site's plane within 1.5 cells of its centroid over that disc's area:
//              the photon mapper's estimate, with the agents as photons)
//   shadow     where no direct agent landed near the site and its shadow probes (rays from points
//              of its cell to points of the lights) all ended on a surface, the site is in shadow
//              and a light sample is taken there with a small probability, weighted by its inverse
//              (the paper's "should I trace this shadow ray?", answered without bias)
//   lights     with several lights, the probability of each for next-event estimation: half the
//              share of the direct agents' flux arriving from each light, half the scene's own
//              selection, so that every light keeps a probability above 0
// Only the guide's density enters an estimate (as one part of a mixture whose other part is the
// BSDF); the irradiance steers the roulette and the lights the light selection, each with a
// weight that keeps the path tracer unbiased (docs/ala.md, "Guiding the path tracer").

#include <cstdint>
#include <vector>

#include "lighting/ala/casting.h"
#include "lighting/ala/sensor_field.h"
#include "lighting/core/math.h"
#include "lighting/photon/photon.h"
#include "lighting/scene/scene.h"

namespace lighting {

// What a site's guide is made of.
enum class GuideSource {
  Trace,   // "trace": the radiance arriving at the site, traced from it (guide_field.h)
  Agents,  // "agents": the reflected agents' arrival directions, weighted by their flux
};

struct GuideFieldSettings {
  GuideSource source = GuideSource::Trace;
  int raysPerCell = 2;  // "trace": rays per cell of a site's guide
  // "trace": a site's guide also counts the rays of its neighbours on the same plane (the 3 x 3 x 3
  // voxels around it), each weighted `filter` against its own 1 (0: its own rays alone).
  float filter = 0.5f;
  float cell = 0.05f;        // the voxel's edge / the scene's radius
  int thetaCells = 4;        // cells in sin^2 theta
  int phiCells = 8;          // cells in phi
  int minAgents = 8;         // reflected agents a site needs to have a guide
  float uniform = 0.2f;      // the uniform share mixed into every guide (0: the agents' flux alone)
  int irradianceLookup = 8;  // sensors blended for a site's irradiance
  // A site where no direct agent landed and none of `shadowProbes` shadow rays (from points of
  // its cell to points of the lights) is unoccluded is in shadow: a light sample is taken there
  // with this probability (1: always).
  float shadowProbability = 1.0f;
  // A guide none of whose cells holds more than this many times its even share is not kept (the
  // site draws from the BSDF alone); 0 keeps every guide.
  float minPeak = 2.0f;
  int shadowProbes = 8;
  // Caustic lobes: at a site where caustic photons landed, up to this many of them (0: none),
  // each traced back to the light: through mirrors alone, remembered by the light's mirror image
  // (a lobe as narrow as the light looks from there); through glass, by the point where the photon
  // left the glass, with this concentration (the lobe's angular radius is about 1 / sqrt(kappa)).
  // A vertex near the site draws a direction around the one towards that point, from a von
  // Mises-Fisher lobe.
  int causticLobes = 16;
  float causticKappa = 200.0f;
};

class GuideField {
 public:
  struct Site {
    float irradiance = -1;         // luminance of the sensors' total irradiance; < 0: unknown
    std::uint32_t guide = kNone;   // offset of its cells' cumulative distribution, or kNone
    std::uint32_t lights = kNone;  // offset of its light probabilities, or kNone (the scene's)
    // The probability of taking a light sample here: 1, or the settings' shadowProbability where
    // no direct agent landed near the site and none of its shadow probes reached a light.
    float lightSampleProbability = 1.0f;
    std::uint32_t lobes = kNone;  // offset of its caustic lobes, or kNone
    std::uint32_t lobeCount = 0;
  };
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;

  // A point where the camera's paths meet a diffuse surface (`n` facing the path), which makes a
  // site even where no agent landed (a wall lit only after two bounces).
  struct SurfacePoint {
    Vec3 p, n;
  };
  // Builds the sites from the cast agents, the camera's points and the sensors (`field`, read for
  // the irradiance; null: the agents' flux density is). A site no agent reached takes the
  // irradiance its guide rays found (pi x their mean radiance). Deterministic: the same agents and
  // points give the same field whatever the thread count.
  // `caustic` (or null): caustic photons (light after mirrors and glass only, L S+ D), which join
  // each site's guide by the direction they arrived from and its irradiance.
  void build(const Scene& scene, const std::vector<CastAgent>& agents,
             const std::vector<SurfacePoint>& points, const SensorField* field,
             const GuideFieldSettings& settings, std::uint64_t seed,
             const std::vector<Photon>* caustic = nullptr);

  // The site of the point p whose surface faces n (unit, on the side the path arrives from);
  // null where no agent landed.
  const Site* find(const Vec3& p, const Vec3& n) const;
  // A direction from the site's guide in `frame` (the vertex's normal frame): `uCell` picks the
  // cell, `u` the point in it. The site must have a guide.
  Vec3 sample(const Site& site, const Frame& frame, float uCell, Vec2 u) const;
  // The guide's solid-angle density of the unit direction wi in `frame` (0 below the surface).
  float pdf(const Site& site, const Frame& frame, const Vec3& wi) const;
  // The caustic lobes' mixture at the vertex x near the site (the site must have lobes): a lobe
  // picked by `uLobe` (by the flux of its photon), a direction around the one from x towards the
  // lobe's source by `u`; and that mixture's solid-angle density of the unit direction wi
  // (over the whole sphere: a direction below the surface is drawn, and carries nothing).
  Vec3 sampleCaustic(const Site& site, const Vec3& x, float uLobe, Vec2 u) const;
  float causticPdf(const Site& site, const Vec3& x, const Vec3& wi) const;
  // The site's light probabilities (one per scene light), or null for the scene's own.
  const float* lightPmf(const Site& site) const {
    return site.lights == kNone ? nullptr : lightPmfs_.data() + site.lights;
  }

  std::size_t sites() const { return siteCount_; }
  std::size_t guidedSites() const { return guided_; }
  std::size_t shadowedSites() const { return shadowed_; }
  std::size_t causticSites() const { return causticSites_; }
  std::size_t causticLobes() const { return lobes_.size(); }
  std::uint64_t rays() const { return rays_; }  // the guide rays traced (segments)
  std::size_t bytes() const;
  const GuideFieldSettings& settings() const { return settings_; }

 private:
  class Builder;
  std::uint64_t key(const Vec3& p, const Vec3& n) const;
  int cellIndex(const Vec3& local) const;  // the cell of a direction in a frame (local.z > 0)
  // Do all the shadow probes from points of the site's cell (p, n, edge cellWorld) end on a
  // surface before the light?
  bool inShadow(const Scene& scene, const Vec3& p, const Vec3& n, float cellWorld, std::uint64_t seed,
                std::size_t site) const;
  // The radiance arriving at (p, n) by cell: raysPerCell rays per cell, each reading the site
  // where it lands (its irradiance x albedo / pi), or the light after mirrors and glass.
  // `throughSpecular`: count the light seen through mirrors and glass (off when caustic photons
  // bring it instead).
  std::vector<double> tracedRadiance(const Scene& scene, const Vec3& p, const Vec3& n, std::uint64_t seed,
                                     std::size_t site, bool throughSpecular, std::uint64_t& rays) const;
  int cells() const { return settings_.thetaCells * settings_.phiCells; }
  struct Lobe;
  // The caustic photon's lobe (caustic_lobes.cpp): false when its way back through mirrors and
  // glass reaches no light. `rays` counts the segments traced.
  bool causticLobe(const Scene& scene, const Photon& ph, std::uint64_t& rays, Lobe& lobe) const;

  GuideFieldSettings settings_;
  Vec3 origin_;
  float invCell_ = 1;
  // key -> site, an open-addressing table (linear probing, a power-of-two size at most half full):
  // one probe or two per vertex, against a node per lookup for a std::unordered_map.
  // While building: the keys and their sites' indices, in the table's slots. Once built, each slot
  // holds its key and its site's data side by side (slots_), so that a vertex's lookup reads one
  // cache line where three dependent reads (key, index, site) missed the cache a third of the
  // time; the build's tables are then freed.
  std::vector<std::uint64_t> slotKeys_;
  std::vector<std::uint32_t> slotSites_;
  std::uint64_t slotMask_ = 0;
  // 32 bytes, aligned to 32: a slot never straddles two cache lines.
  struct alignas(32) Slot {
    std::uint64_t key;
    Site site;
  };
  static_assert(sizeof(Slot) == 32, "a slot is half a cache line");
  std::vector<Slot> slots_;
  std::size_t siteCount_ = 0;
  void insert(std::uint64_t key, std::uint32_t site);
  std::uint32_t lookup(std::uint64_t key) const;  // kNone when absent
  std::vector<Site> sites_;
  std::vector<float> cdfs_;       // per guided site, cells() cumulative probabilities ending at 1
  std::vector<float> lightPmfs_;  // per site with light probabilities, one per light
  // A caustic lobe: the point its photon left last (on a mirror or glass), and the cumulative
  // share of its site's caustic flux up to it.
  struct Lobe {
    Vec3 source;
    float cdf;
    float kappa;  // the von Mises-Fisher concentration
    float norm;   // its normalisation, kappa / (2 pi (1 - e^(-2 kappa)))
    float cut;    // the cosine from its mean beyond which its density is not summed (caustic_lobes.cpp)
  };
  std::vector<Lobe> lobes_;  // per site with caustic lobes, lobeCount of them
  std::size_t guided_ = 0, shadowed_ = 0, causticSites_ = 0;
  std::uint64_t rays_ = 0;
};

}  // namespace lighting
