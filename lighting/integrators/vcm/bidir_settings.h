#pragma once
// The settings of the bidirectional integrators (the scene's "render.bdpt" and "render.vcm"
// objects). Spp, max_depth and seed are the RenderOptions every integrator shares: one
// iteration per sample per pixel, each with one light sub-path per pixel (as SmallVCM) unless
// light_paths says otherwise.

#include <nlohmann/json.hpp>

#include <string>

namespace framework::json {
class Node;
}

namespace lighting {

struct BidirSettings {
  // Which techniques contribute (Strategy in bidir_vertex.h): "mis", or one family alone,
  // unweighted, for tests: "s=K", "t=K", and for vcm "merge".
  std::string strategy = "mis";
  // vcm only. The first iteration's merging radius, as a fraction of the radius of the
  // scene's bounding sphere (SmallVCM's default), and the exponent of its shrinking: iteration
  // i (from 0) merges within r_0 / (i + 1)^((1 - alpha) / 2) (Knaus and Zwicker 2011).
  float radiusFactor = 0.003f;
  float alpha = 0.75f;
  // Light sub-paths traced per iteration; 0: one per pixel of the full film (SmallVCM). Fewer
  // cost less per iteration where the camera side renders only part of the film (crop windows):
  // each camera vertex still connects to one of them and merges with all their vertices, the
  // estimates divided by this count, so the image's expectation does not change.
  int lightPaths = 0;

  // The object's keys, each optional, read strictly (an unknown key, a value out of range or a
  // strategy of another form is an InputError naming its JSON path); radius_factor and alpha
  // are keys of vcm's object only.
  static BidirSettings fromJson(const framework::json::Node& object, bool merging);
  nlohmann::json toJson(bool merging) const;
};

}  // namespace lighting
