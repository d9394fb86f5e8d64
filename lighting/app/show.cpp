#include "lighting/app/show.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "framework/model/value_type.h"
#include "lighting/ala/swarm.h"
#include "lighting/app/registry.h"
#include "lighting/app/render_setup.h"
#include "lighting/film/false_colour.h"
#include "lighting/photon/photon_tracer.h"

namespace lighting {

namespace {
// The background is dimmed so that the points stand out.
constexpr float kBackgroundDim = 0.55f;

struct Point {
  Vec3 p;
  double value;
};
struct Edge {
  std::size_t a, b;
};

// The colour of a value: the false-colour ramp over [lo, hi]; categories (kind, map) use the
// same ramp over their indices.
struct Canvas {
  int width, height;
  std::vector<std::array<float, 3>> rgb;
  void dot(int x, int y, int size, const std::array<float, 3>& c) {
    for (int dy = 0; dy < size; ++dy)
      for (int dx = 0; dx < size; ++dx) {
        int px = x + dx - size / 2, py = y + dy - size / 2;
        if (px >= 0 && py >= 0 && px < width && py < height)
          rgb[static_cast<std::size_t>(py) * width + px] = c;
      }
  }
  void line(float x0, float y0, float x1, float y1, const std::array<float, 3>& c) {
    int steps = static_cast<int>(std::ceil(std::max(std::fabs(x1 - x0), std::fabs(y1 - y0)))) + 1;
    for (int i = 0; i <= steps; ++i) {
      float t = static_cast<float>(i) / static_cast<float>(steps);
      dot(static_cast<int>(std::floor(x0 + t * (x1 - x0))), static_cast<int>(std::floor(y0 + t * (y1 - y0))),
          1, c);
    }
  }
};

std::string scalarVariables(const framework::AgentDescription& type) {
  std::string names;
  for (const auto& v : type.variables())
    if (v.type != framework::ValueType::Vec3) names += (names.empty() ? "" : ", ") + v.name;
  return names;
}

// What is drawn: points with the value they are coloured by, edges between them, and the names
// of a categorical colour (kind, map).
struct Drawing {
  std::vector<Point> points;
  std::vector<Edge> edges;
  std::vector<std::string> categories;
};

Drawing photonPoints(const Scene& scene, const ShowOptions& o, const std::string& colorBy,
                     std::uint64_t seed) {
  if (colorBy != "map" && colorBy != "power")
    throw std::invalid_argument("--color-by " + colorBy + ": photons are coloured by map or power");
  PhotonTraceOptions po;
  po.photons = o.photons;
  po.seed = seed;
  po.maxDepth = scene.defaults.maxDepth;
  po.storeShadow = false;
  TracedPhotons t = tracePhotons(scene, po);
  Drawing d;
  d.categories = {"direct", "caustic", "global"};
  const std::vector<Photon>* maps[3] = {&t.direct, &t.caustic, &t.global};
  for (int m = 0; m < 3; ++m)
    for (const Photon& ph : *maps[m])
      d.points.push_back({ph.position, colorBy == "map" ? static_cast<double>(m) : luminance(ph.power)});
  return d;
}

void sensorPoints(const framework::AgentPopulation& pop, const std::string& colorBy, Drawing& d) {
  const framework::SensorStore& s = pop.sensors();
  const auto& kinds = pop.description().sensorKinds();
  for (const auto& k : kinds) d.categories.push_back(k.name);
  if (colorBy != "kind" && colorBy != "value")
    throw std::invalid_argument("--color-by " + colorBy + ": sensors are coloured by kind or value");
  std::vector<framework::SensorField<float>> value;
  for (const auto& k : kinds) value.push_back(s.field<float>(k.name, "value"));
  for (std::uint32_t i = 0; i < s.size(); ++i) {
    std::uint16_t k = s.kinds()[i];
    d.points.push_back({s.positions()[i], colorBy == "kind" ? k : s.get(value[k], i)});
  }
  if (colorBy == "value") d.categories.clear();
}

// The agents, and with --what network or light-paths the edges of that graph.
void agentPoints(const AlaSwarm& swarm, const std::string& what, const std::string& colorBy, Drawing& d) {
  const framework::AgentPopulation& pop = swarm.agents();
  auto position = pop.column<framework::Vec3>("position");
  int var = pop.description().variableIndex(colorBy);
  if (var < 0 || pop.description().variables()[var].type == framework::ValueType::Vec3)
    throw std::invalid_argument("--color-by " + colorBy + ": agents have no such scalar variable (" +
                                scalarVariables(pop.description()) + ")");
  for (std::size_t i = 0; i < pop.size(); ++i)
    d.points.push_back({position[i], framework::toDouble(pop.get(i, var))});
  if (what == "agents") return;
  const framework::MessageGraph& g = swarm.simulation().graph(what == "network" ? "proximity" : "light_path");
  for (const auto& e : g.edges()) {
    auto a = pop.indexOf(e.from), b = pop.indexOf(e.to);
    if (a && b) d.edges.push_back({*a, *b});
  }
}

Drawing swarmPoints(const Scene& scene, const ShowOptions& o, const std::string& colorBy,
                    std::uint64_t seed) {
  AlaSwarm swarm;
  swarm.begin(scene, swarmOptions(scene, o.agents, seed, o.threads));
  const bool deploy = o.what == "sensors" || colorBy == "sensors";
  swarm.phases().runUntil(deploy ? "deploy" : "network");
  Drawing d;
  if (o.what == "sensors")
    sensorPoints(swarm.agents(), colorBy, d);
  else
    agentPoints(swarm, o.what, colorBy, d);
  return d;
}

// The background: a quick path-traced render, dimmed.
Canvas background(const Scene& scene, const ShowOptions& o, int width, int height, std::uint64_t seed) {
  RenderOverrides quick;
  quick.width = width;
  quick.height = height;
  quick.spp = o.spp;
  quick.seed = seed;
  quick.threads = o.threads;
  quick.sceneCrop = false;  // the points are drawn over the whole film
  const Image image = makeIntegrator("path")->render(scene, renderOptions(scene, quick)).image;
  Canvas canvas{width, height, std::vector<std::array<float, 3>>(static_cast<std::size_t>(width) * height)};
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) canvas.rgb[i][c] = kBackgroundDim * srgbEncode(image.pixels[i][c]);
  return canvas;
}

// The values the colour ramp spans: the points' values, or the categories' indices.
std::pair<double, double> colourRange(const Drawing& d) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Point& p : d.points) {
    lo = std::min(lo, p.value);
    hi = std::max(hi, p.value);
  }
  if (!d.categories.empty()) {
    lo = 0;
    hi = static_cast<double>(d.categories.size() - 1);
  }
  if (d.points.empty()) lo = hi = 0;
  return {lo, hi};
}

// The colour bar below the picture, from lo (left) to hi (right); returns its rows.
int addColourBar(Canvas& canvas) {
  const int rows = colourBarRows(canvas.height);
  canvas.rgb.resize(static_cast<std::size_t>(canvas.width) * (canvas.height + rows));
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < canvas.width; ++x)
      canvas.rgb[static_cast<std::size_t>(canvas.height + y) * canvas.width + x] =
          falseColour(canvas.width > 1 ? static_cast<double>(x) / (canvas.width - 1) : 0.5);
  return rows;
}
}  // namespace

Projection projectPoint(const Scene& scene, int width, int height, const Vec3& p) {
  Projection r;
  float distance = 0;
  if (!scene.camera.project(p, width, height, r.sx, r.sy, distance)) return r;
  r.inFront = true;
  r.x = static_cast<int>(std::floor(r.sx));
  r.y = static_cast<int>(std::floor(r.sy));
  if (r.x < 0 || r.y < 0 || r.x >= width || r.y >= height) return r;
  Ray ray;
  ray.origin = scene.camera.position();
  ray.direction = normalize(p - ray.origin);
  SurfaceHit hit;
  const float tolerance = 1e-3f * scene.radius() + 1e-3f * distance;
  r.visible = !scene.intersect(ray, hit) || hit.t >= distance - tolerance;
  return r;
}

nlohmann::json show(const Scene& scene, const ShowOptions& o) {
  const std::string& what = o.what;
  if (what != "agents" && what != "sensors" && what != "network" && what != "photons" &&
      what != "light-paths")
    throw std::invalid_argument("--what " + what +
                                ": expected agents, sensors, network, photons or light-paths");
  if (std::filesystem::path(o.output).extension() != ".png")
    throw std::invalid_argument("--output '" + o.output + "': expected a path ending in .png");
  const int width = o.width.value_or(scene.width), height = o.height.value_or(scene.height);
  const std::uint64_t seed = o.seed.value_or(scene.defaults.seed);
  std::string colorBy = o.colorBy;
  if (colorBy.empty()) colorBy = what == "sensors" ? "kind" : what == "photons" ? "map" : "crossings";

  const Drawing d =
      what == "photons" ? photonPoints(scene, o, colorBy, seed) : swarmPoints(scene, o, colorBy, seed);
  Canvas canvas = background(scene, o, width, height, seed);
  const auto range = colourRange(d);  // not a structured binding: clang 14 cannot capture one
  const double lo = range.first, hi = range.second;
  const double span = hi > lo ? hi - lo : 1.0;
  auto colour = [&](double v) { return falseColour((v - lo) / span); };

  std::vector<Projection> seen(d.points.size());
  std::size_t visible = 0;
  for (std::size_t i = 0; i < d.points.size(); ++i) {
    seen[i] = projectPoint(scene, width, height, d.points[i].p);
    visible += seen[i].visible;
  }
  std::size_t drawnEdges = 0;
  for (const Edge& e : d.edges) {
    if (!seen[e.a].visible || !seen[e.b].visible) continue;
    canvas.line(seen[e.a].sx, seen[e.a].sy, seen[e.b].sx, seen[e.b].sy,
                colour(0.5 * (d.points[e.a].value + d.points[e.b].value)));
    ++drawnEdges;
  }
  if (d.edges.empty())
    for (std::size_t i = 0; i < d.points.size(); ++i)
      if (seen[i].visible) canvas.dot(seen[i].x, seen[i].y, o.pointSize, colour(d.points[i].value));
  const int rows = addColourBar(canvas);
  writeColourPng(o.output, width, height + rows, canvas.rgb);

  nlohmann::json out = {{"what", what},
                        {"color_by", colorBy},
                        {"range", {lo, hi}},
                        {"points", d.points.size()},
                        {"visible", visible},
                        {"hidden", d.points.size() - visible},
                        {"edges", d.edges.size()},
                        {"edges_drawn", drawnEdges},
                        {"png", o.output},
                        {"width", width},
                        {"height", height + rows},
                        {"colour_bar_rows", rows}};
  if (!d.categories.empty()) out["categories"] = d.categories;
  return out;
}

}  // namespace lighting
