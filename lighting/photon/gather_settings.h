#pragma once
// The settings of the final gather and of the irradiance cache (final_gather.h,
// irradiance_cache.h), shared by the integrators that gather: the photon mapper (its gather
// reads the radiance photons; PmSettings derives from this struct, keys in "render.pm") and
// ALA (its gather reads the agents' irradiance sensors; AlaSettings holds one, keys in
// "render.ala"). The reasons behind each default are in docs/photon-mapping.md.

namespace lighting {

// The fewest rays a gather at a point no cache record serves spends per sample (2 x 6 strata).
constexpr int kMinUncachedRays = 12;

struct GatherCacheSettings {
  // --- Final gather (Jensen 1996; Ward and Heckbert 1992 strata) ---
  int gatherTheta = 6;          // strata in sin^2(theta) (cosine-uniform)
  int gatherPhi = 18;           // strata in phi
  int gatherExtra = 84;         // extra rays given to strata in proportion to the source's importance
  int gatherSpecularDepth = 6;  // specular bounces a gather ray may follow to a diffuse hit
  // Samples per pixel from which a cache record's gather spends the whole gather_theta x
  // gather_phi strata; below, each count is cut to 3/4 (8 x 24 becomes 6 x 18), the extra rays
  // kept: with few samples the pixels' own noise hides the records'. 0: always the whole strata.
  int fullGatherSpp = 0;

  // --- Irradiance cache (Ward et al. 1988, gradients Ward and Heckbert 1992) ---
  float cacheError = 0.3f;       // Ward's a: a record serves x when d/R + sqrt(1 - n.n_i) < a
  int cacheCoarseSpacing = 16;   // pixel spacing of the first candidate grid, halved per level
  int cacheFineSpacing = 2;      // the finest candidate grid
  float cacheMinPixels = 6.0f;   // record radius R clamped to [min, max] pixel footprints
  float cacheMaxPixels = 60.0f;  // (Tabellion and Lamourlette 2004)
  bool gradients = true;
  // Gradients bounded after the radius clamp (Krivanek et al. 2006's limit applied to the
  // gradient: the extrapolation stays within E (1 +- 2a)); off only to measure what it buys.
  bool boundGradients = true;
  // Rays of the gather at a point no cache record serves, which the pixel loop repeats for every
  // sample of the pixel: 0 = the record's count (theta x phi + extra) divided by the samples per
  // pixel, at least kMinUncachedRays, so the samples of a pixel together spend about one
  // record's rays there instead of one record's rays each.
  int uncachedRays = 0;

  // The settings of a cache record's gather for `spp` samples per pixel: the strata cut to 3/4
  // each way below fullGatherSpp, the rest unchanged.
  GatherCacheSettings recordGather(int spp) const;
  // The settings of that gather for `spp` samples per pixel: the strata cut to about
  // uncachedRays rays (at least 2 x 3), no extra rays, the rest unchanged.
  GatherCacheSettings uncachedGather(int spp) const;

  // Throws std::invalid_argument naming the first bad field, prefixed by `owner` ("pm
  // settings", "ala settings").
  void validate(const char* owner) const;
};

// Every field once, by its JSON name and range, for the owners' SettingsReader and
// SettingsWriter (lighting/core/settings_json.h): the keys are the same under "render.pm" and
// "render.ala".
template <typename Settings, typename Visitor>
void visitGatherCacheFields(Settings& s, Visitor&& v) {
  v.flag("gradients", s.gradients);
  v.flag("bound_gradients", s.boundGradients);
  v.integer("gather_theta", s.gatherTheta, 2, 1024);
  v.integer("gather_phi", s.gatherPhi, 3, 1024);
  v.integer("gather_extra", s.gatherExtra, 0, 65536);
  v.integer("gather_specular_depth", s.gatherSpecularDepth, 0, 64);
  v.integer("full_gather_spp", s.fullGatherSpp, 0, 1 << 20);
  v.integer("uncached_rays", s.uncachedRays, 0, 65536);
  v.number("cache_error", s.cacheError, 1e-3, 1.999);
  v.integer("cache_coarse_spacing", s.cacheCoarseSpacing, 1, 4096);
  v.integer("cache_fine_spacing", s.cacheFineSpacing, 1, 4096);
  v.number("cache_min_pixels", s.cacheMinPixels, 1e-3, 1e5);
  v.number("cache_max_pixels", s.cacheMaxPixels, 1e-3, 1e5);
}

}  // namespace lighting
