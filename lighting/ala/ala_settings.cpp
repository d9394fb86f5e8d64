#include "lighting/ala/ala_settings.h"

#include "framework/core/strict_json.h"
#include "lighting/core/float_text.h"

namespace lighting {

namespace {
// Every field once, by its JSON name and range: fromJson reads through this table and toJson
// writes through it, so the two cannot disagree.
template <typename Settings, typename Visitor>
void visitFields(Settings& s, Visitor&& v) {
  v.count("agents", s.agents, 1, 2000000000);
  v.count("photons", s.photons, 1, 2000000000);
  v.text("model_file", s.modelFile);
  v.integer("max_crossings", s.maxCrossings, 1, 1024);
  v.integer("direct_samples", s.directSamples, 1, 1024);
  v.flag("shadow_oracle", s.shadowOracle);
  auto& o = s.oracle;
  v.number("shadow_radius", o.shadowRadius, 1e-6, 1.0);
  v.integer("shadow_min_agents", o.shadowMinAgents, 1, 1024);
  v.number("penumbra_median", o.penumbraMedian, 1e-6, 1e6);
  v.integer("irradiance_lookup", o.irradianceLookup, 1, 1024);
  v.number("irradiance_normal_cos", o.irradianceNormalCos, -0.999, 0.999);
  v.integer("irradiance_min_sensors", o.irradianceMinSensors, 1, 1024);
  v.number("irradiance_median_factor", o.irradianceMedianFactor, 1e-6, 1e6);
  v.integer("recompute_rays", o.recomputeRays, 1, 65536);
  v.integer("refine_passes", o.refinePasses, 0, 64);
  v.integer("refine_rays", o.refineRays, 1, 65536);
}

struct Reader {
  const framework::json::Node& object;
  void flag(const char* key, bool& field) {
    if (auto n = object.find(key)) field = n->boolean();
  }
  void integer(const char* key, int& field, int lo, int hi) {
    if (auto n = object.find(key)) field = static_cast<int>(n->integerInRange(lo, hi));
  }
  void count(const char* key, std::int64_t& field, std::int64_t lo, std::int64_t hi) {
    if (auto n = object.find(key)) field = n->integerInRange(lo, hi);
  }
  void number(const char* key, float& field, double lo, double hi) {
    if (auto n = object.find(key)) field = static_cast<float>(n->numberInRange(lo, hi, "a number"));
  }
  void text(const char* key, std::string& field) {
    if (auto n = object.find(key)) field = n->string();
  }
};

struct Writer {
  nlohmann::json& out;
  void flag(const char* key, const bool& field) { out[key] = field; }
  void integer(const char* key, const int& field, int, int) { out[key] = field; }
  void count(const char* key, const std::int64_t& field, std::int64_t, std::int64_t) { out[key] = field; }
  void number(const char* key, const float& field, double, double) { out[key] = shortestDouble(field); }
  void text(const char* key, const std::string& field) { out[key] = field; }
};
}  // namespace

AlaSettings AlaSettings::fromJson(const framework::json::Node& object) {
  AlaSettings s;
  if (!object.isObject()) object.fail("expected an object of ALA settings");
  visitFields(s, Reader{object});
  return s;
}

nlohmann::json AlaSettings::toJson() const {
  nlohmann::json out = nlohmann::json::object();
  visitFields(*this, Writer{out});
  return out;
}

}  // namespace lighting
