#include "lighting/integrators/vcm/bidir_settings.h"

#include <stdexcept>

#include "framework/core/strict_json.h"
#include "lighting/core/settings_json.h"
#include "lighting/integrators/vcm/bidir_vertex.h"

namespace lighting {

namespace {
// Every field once, by its JSON name and range (lighting/core/settings_json.h).
template <typename Settings, typename Visitor>
void visitFields(Settings& s, Visitor&& v, bool merging) {
  v.text("strategy", s.strategy);
  v.integer("light_paths", s.lightPaths, 0, 1 << 28);
  if (!merging) return;
  v.number("radius_factor", s.radiusFactor, 1e-6, 0.5);
  v.number("alpha", s.alpha, 0.0, 1.0);
}
}  // namespace

BidirSettings BidirSettings::fromJson(const framework::json::Node& object, bool merging) {
  BidirSettings s;
  if (!object.isObject()) object.fail("expected an object of bidirectional settings");
  visitFields(s, SettingsReader{object}, merging);
  try {
    Strategy::parse(s.strategy, merging);
  } catch (const std::invalid_argument& e) {
    object.at("strategy").fail(e.what());
  }
  return s;
}

nlohmann::json BidirSettings::toJson(bool merging) const {
  nlohmann::json out = nlohmann::json::object();
  visitFields(*this, SettingsWriter{out}, merging);
  return out;
}

}  // namespace lighting
