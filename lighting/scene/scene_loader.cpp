// Scene::load: the JSON scene format (docs/scene-format.md), read strictly. Every problem is
// an InputError naming the file and the JSON path; nothing is rendered from a scene with one.

#include <tiny_obj_loader.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "framework/core/strict_json.h"
#include "lighting/scene/scene.h"

namespace lighting {

using framework::json::Document;
using framework::json::Node;

namespace {

constexpr int kMaxFilmSize = 16384;
constexpr std::int64_t kMaxSpp = 1 << 20;
constexpr std::int64_t kMaxPhotons = 2000000000;

// The ranges that keep every later float computation finite and meaningful (docs/scene-format.md,
// "Ranges"). Values are read as doubles and checked here, before they are narrowed to float:
// a coordinate of 1e39 is finite as a double but infinite as a float, and Embree aborts on it.
// Coordinates (after a mesh transform) stay within kMaxCoordinate, so that squared distances and
// Embree's ray bounds (|x| < 1.8e18) are far away; lengths stay above kMinLength, so that a
// radius or an edge never rounds to 0; emitted radiance and intensity stay below kMaxEmission,
// so that flux, pixel sums and the agents' squared irradiance stay finite.
constexpr double kMaxCoordinate = 1e6;
constexpr double kMinLength = 1e-6;
constexpr double kMaxEmission = 1e12;
constexpr double kMaxRotation = 360;
constexpr std::uintmax_t kMaxMeshBytes = 1ull << 30;

// Three finite numbers, each in [-bound, bound], as floats.
Vec3 readVec3(const Node& n, double bound, const char* what) {
  auto v = n.numbers(3);
  for (std::size_t i = 0; i < 3; ++i)
    if (!(std::fabs(v[i]) <= bound)) n.at(i).numberInRange(-bound, bound, what);
  return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

Vec3 readPoint(const Node& n) { return readVec3(n, kMaxCoordinate, "a coordinate"); }

Vec3 readDirection(const Node& n) {
  Vec3 v = readPoint(n);
  if (!(length(v) >= kMinLength)) n.fail("expected a vector of length >= 1e-06");
  return v;
}

Rgb readColor(const Node& n, float maxValue) {
  Vec3 c = readVec3(n, 1e30, "a colour component");
  for (int i = 0; i < 3; ++i)
    if (!(c[i] >= 0 && c[i] <= maxValue))
      n.at(static_cast<std::size_t>(i))
          .fail("expected a colour component in [0, " + std::to_string(static_cast<int>(maxValue)) + "]");
  return c;
}

Rgb readRadiance(const Node& n) {
  auto v = n.numbers(3);
  for (std::size_t i = 0; i < 3; ++i) n.at(i).numberInRange(0, kMaxEmission, "a radiance component");
  return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

// A radius or a scale factor.
float readLength(const Node& n, const char* what) {
  return static_cast<float>(n.numberInRange(kMinLength, kMaxCoordinate, what));
}

// A parallelogram's edges: each of length >= kMinLength, not parallel, and an area that a
// float still resolves.
void readEdges(const Node& parent, Vec3& u, Vec3& v) {
  Node ev = parent.at("edge_v");
  u = readDirection(parent.at("edge_u"));
  v = readDirection(ev);
  if (!(length(cross(u, v)) > 1e-6f * length(u) * length(v)))
    ev.fail("edge_v must not be parallel to edge_u");
}

struct ParsedScene {
  Scene& scene;
  std::map<std::string, int> materialByName;
  std::set<std::string> objectNames;  // shapes and lights share one namespace
  std::filesystem::path baseDir;
};

std::string readName(const Node& obj, std::set<std::string>& names) {
  Node n = obj.at("name");
  std::string name = n.string();
  if (name.empty()) n.fail("expected a non-empty name");
  if (!names.insert(name).second) n.fail("duplicate name '" + name + "'");
  return name;
}

int resolveMaterial(const ParsedScene& ps, const Node& ref) {
  std::string name = ref.string();
  auto it = ps.materialByName.find(name);
  if (it == ps.materialByName.end()) ref.fail("no material named '" + name + "'");
  return it->second;
}

void readCamera(Scene& scene, const Node& cam) {
  Vec3 position = readPoint(cam.at("position"));
  Node lookAtNode = cam.at("look_at");
  Vec3 lookAt = readPoint(lookAtNode);
  std::optional<Node> upNode = cam.find("up");
  Vec3 up = upNode ? readDirection(*upNode) : Vec3(0, 1, 0);
  float fov = static_cast<float>(cam.at("fov").numberInRange(1e-3, 179.0, "a field of view in degrees"));
  if (!(lengthSquared(lookAt - position) > 0)) lookAtNode.fail("look_at must differ from position");
  Vec3 forward = normalize(lookAt - position);
  if (!(length(cross(forward, normalize(up))) > 1e-4f))
    (upNode ? *upNode : lookAtNode).fail("up must not be parallel to the viewing direction");
  scene.camera = Camera(position, lookAt, up, fov);
}

void readMaterial(ParsedScene& ps, const Node& m, std::set<std::string>& materialNames) {
  Material mat;
  mat.name = readName(m, materialNames);
  std::string type = m.at("type").oneOf({"diffuse", "mirror", "glass", "emission"});
  if (type == "diffuse") {
    mat.type = MaterialType::Diffuse;
    mat.albedo = readColor(m.at("albedo"), 1.0f);
  } else if (type == "mirror") {
    mat.type = MaterialType::Mirror;
    mat.specular = m.has("reflectance") ? readColor(m.at("reflectance"), 1.0f) : Rgb(1.0f);
  } else if (type == "glass") {
    mat.type = MaterialType::Glass;
    Node ior = m.at("ior");
    double x = ior.number();
    if (!(x > 1.0)) ior.fail("expected a number > 1, got " + std::to_string(x));
    if (x > 10.0) ior.fail("expected an index of refraction <= 10");
    mat.ior = static_cast<float>(x);
    mat.specular = m.has("tint") ? readColor(m.at("tint"), 1.0f) : Rgb(1.0f);
  } else {
    mat.type = MaterialType::Emission;
    mat.radiance = readRadiance(m.at("radiance"));
  }
  ps.materialByName[mat.name] = static_cast<int>(ps.scene.materials.size());
  ps.scene.materials.push_back(mat);
}

// Transform applied to mesh vertices: scale, then rotations about x, y, z (degrees), then
// translation.
struct MeshTransform {
  Vec3 scale{1.0f}, rotateDeg{0.0f}, translate{0.0f};
  Vec3 apply(Vec3 p) const {
    p = p * scale;
    auto rot = [](Vec3 v, int axis, float deg) {
      float a = deg * kPi / 180.0f, c = std::cos(a), s = std::sin(a);
      int i = (axis + 1) % 3, j = (axis + 2) % 3;
      Vec3 r = v;
      r[i] = c * v[i] - s * v[j];
      r[j] = s * v[i] + c * v[j];
      return r;
    };
    for (int axis = 0; axis < 3; ++axis)
      if (rotateDeg[axis] != 0) p = rot(p, axis, rotateDeg[axis]);
    return p + translate;
  }
};

MeshTransform readTransform(const Node& t) {
  MeshTransform x;
  if (auto s = t.find("scale")) {
    if (s->isNumber()) {
      x.scale = Vec3(readLength(*s, "a scale"));
    } else {
      s->numbers(3);
      for (int i = 0; i < 3; ++i) x.scale[i] = readLength(s->at(static_cast<std::size_t>(i)), "a scale");
    }
  }
  if (auto r = t.find("rotate")) x.rotateDeg = readVec3(*r, kMaxRotation, "an angle in degrees");
  if (auto tr = t.find("translate")) x.translate = readPoint(*tr);
  return x;
}

void computeSmoothNormals(Shape& s) {
  s.normals.assign(s.positions.size(), Vec3(0.0f));
  for (std::size_t f = 0; f + 2 < s.indices.size(); f += 3) {
    const Vec3& a = s.positions[s.indices[f]];
    Vec3 n = cross(s.positions[s.indices[f + 1]] - a, s.positions[s.indices[f + 2]] - a);  // area-weighted
    for (int k = 0; k < 3; ++k) s.normals[s.indices[f + k]] += n;
  }
  for (Vec3& n : s.normals) {
    float len = length(n);
    n = len > 0 ? n / len : Vec3(0, 0, 1);
  }
}

// What tinyobjloader reads leniently, checked first: a vertex line needs three finite numbers
// ("v nan 0 0" read as 0, "v 1 2" as (1, 2, 0)) and a face at least three vertices (a truncated
// "f 1 2" was dropped). Returns "" or the first problem, with its line number.
std::string checkObjLines(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    std::istringstream words(line);
    std::string tag;
    words >> tag;
    if (tag != "v" && tag != "f") continue;
    std::vector<std::string> args;
    for (std::string w; words >> w;) args.push_back(w);
    const std::string where = "line " + std::to_string(number) + ": ";
    if (tag == "f") {
      if (args.size() < 3)
        return where + "a face needs at least 3 vertices, got " + std::to_string(args.size());
      continue;
    }
    if (args.size() < 3) return where + "a vertex needs 3 coordinates, got " + std::to_string(args.size());
    for (std::size_t i = 0; i < 3; ++i) {
      char* end = nullptr;
      double x = std::strtod(args[i].c_str(), &end);
      if (end != args[i].c_str() + args[i].size() || !std::isfinite(x))
        return where + "vertex coordinate '" + args[i] + "' is not a finite number";
    }
  }
  return "";
}

// Returns the path of the OBJ file read.
std::string loadMesh(const ParsedScene& ps, const Node& fileNode, Shape& shape) {
  std::filesystem::path rel = fileNode.string();
  std::filesystem::path full = rel.is_absolute() ? rel : ps.baseDir / rel;
  std::error_code ec;
  auto status = std::filesystem::status(full, ec);
  if (!std::filesystem::exists(status))
    fileNode.fail("cannot read mesh '" + full.string() + "': no such file");
  if (std::filesystem::is_directory(status))
    fileNode.fail("cannot read mesh '" + full.string() + "': a directory, not an OBJ file");
  if (!std::filesystem::is_regular_file(status))
    fileNode.fail("cannot read mesh '" + full.string() + "': not a regular file");
  if (std::filesystem::file_size(full, ec) > kMaxMeshBytes)
    fileNode.fail("cannot read mesh '" + full.string() + "': larger than the 1 GiB a mesh file may be");
  if (std::string problem = checkObjLines(full.string()); !problem.empty())
    fileNode.fail("mesh '" + full.string() + "': " + problem);
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(full.string(), config)) {
    std::string err = reader.Error();
    while (!err.empty() && err.back() == '\n') err.pop_back();
    fileNode.fail("cannot read mesh '" + full.string() + "': " + (err.empty() ? "parse error" : err));
  }
  const auto& attrib = reader.GetAttrib();
  std::size_t vertexCount = attrib.vertices.size() / 3;
  for (float c : attrib.vertices)
    if (!std::isfinite(c)) fileNode.fail("mesh '" + full.string() + "' has a non-finite vertex coordinate");
  shape.positions.resize(vertexCount);
  for (std::size_t i = 0; i < vertexCount; ++i)
    shape.positions[i] = Vec3(attrib.vertices[3 * i], attrib.vertices[3 * i + 1], attrib.vertices[3 * i + 2]);
  for (const auto& sh : reader.GetShapes()) {
    for (const auto& idx : sh.mesh.indices) {
      if (idx.vertex_index < 0 || static_cast<std::size_t>(idx.vertex_index) >= vertexCount)
        fileNode.fail("mesh '" + full.string() + "' has a face index out of range");
      shape.indices.push_back(static_cast<std::uint32_t>(idx.vertex_index));
    }
  }
  if (shape.indices.empty()) fileNode.fail("mesh '" + full.string() + "' has no triangles");
  return full.string();
}

void readShape(ParsedScene& ps, const Node& s) {
  Shape shape;
  shape.name = readName(s, ps.objectNames);
  std::string type = s.at("type").oneOf({"mesh", "sphere", "quad"});
  Node matNode = s.at("material");
  shape.material = resolveMaterial(ps, matNode);
  if (ps.scene.materials[static_cast<std::size_t>(shape.material)].type == MaterialType::Emission)
    matNode.fail("emission material '" + matNode.string() +
                 "' can only be used by a light (declare the emitter under \"lights\")");
  if (type == "sphere") {
    shape.kind = ShapeKind::Sphere;
    shape.center = readPoint(s.at("center"));
    shape.radius = readLength(s.at("radius"), "a radius");
  } else if (type == "quad") {
    shape.kind = ShapeKind::Quad;
    Vec3 corner = readPoint(s.at("corner")), u, v;
    readEdges(s, u, v);
    shape.positions = {corner, corner + u, corner + u + v, corner + v};
    shape.indices = {0, 1, 2, 3};
  } else {
    shape.kind = ShapeKind::Mesh;
    Node fileNode = s.at("file");
    ps.scene.meshFiles.push_back({fileNode.path(), loadMesh(ps, fileNode, shape)});
    std::optional<Node> t = s.find("transform");
    if (t) {
      MeshTransform x = readTransform(*t);
      for (Vec3& p : shape.positions) p = x.apply(p);
    }
    // Checked after the transform: a scale of 1e5 on a vertex at 1e10 is as bad as a vertex at 1e15.
    for (std::size_t i = 0; i < shape.positions.size(); ++i) {
      const Vec3& p = shape.positions[i];
      if (!(std::fabs(p.x) <= kMaxCoordinate && std::fabs(p.y) <= kMaxCoordinate &&
            std::fabs(p.z) <= kMaxCoordinate))
        (t ? *t : fileNode)
            .fail("vertex " + std::to_string(i) + " of mesh '" + fileNode.string() + "' is at (" +
                  std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.z) + ")" +
                  (t ? " after the transform" : "") + ", outside [-1e6, 1e6]");
    }
    if (s.booleanOr("smooth_normals", false)) computeSmoothNormals(shape);
  }
  ps.scene.shapes.push_back(std::move(shape));
}

void readLight(ParsedScene& ps, const Node& l) {
  std::string name = readName(l, ps.objectNames);
  std::string type = l.at("type").oneOf({"sphere", "quad", "point"});
  int lightIndex = static_cast<int>(ps.scene.lights.size());
  if (type == "point") {
    ps.scene.lights.push_back(
        Light::point(name, readPoint(l.at("position")), readRadiance(l.at("intensity"))));
    return;
  }
  Node matNode = l.at("material");
  int material = resolveMaterial(ps, matNode);
  const Material& mat = ps.scene.materials[static_cast<std::size_t>(material)];
  if (mat.type != MaterialType::Emission)
    matNode.fail("a light needs an emission material, '" + mat.name + "' is not one");
  Shape shape;
  shape.name = name;
  shape.material = material;
  shape.light = lightIndex;
  if (type == "sphere") {
    Vec3 c = readPoint(l.at("center"));
    float r = readLength(l.at("radius"), "a radius");
    ps.scene.lights.push_back(Light::sphere(name, c, r, mat.radiance));
    shape.kind = ShapeKind::Sphere;
    shape.center = c;
    shape.radius = r;
  } else {
    Vec3 corner = readPoint(l.at("corner")), u, v;
    readEdges(l, u, v);
    bool twoSided = l.booleanOr("two_sided", false);
    ps.scene.lights.push_back(Light::quad(name, corner, u, v, mat.radiance, twoSided));
    shape.kind = ShapeKind::Quad;
    shape.positions = {corner, corner + u, corner + u + v, corner + v};
    shape.indices = {0, 1, 2, 3};
  }
  ps.scene.shapes.push_back(std::move(shape));
}

// [x0, y0, x1, y1]: the pixels x0 <= x < x1, y0 <= y < y1 of the width x height film.
std::array<int, 4> readCrop(const Node& n, int width, int height) {
  if (!n.isArray() || n.size() != 4) n.fail("expected [x0, y0, x1, y1], four integers (pixels of the film)");
  std::array<int, 4> c{};
  for (std::size_t i = 0; i < 4; ++i)
    c[i] = static_cast<int>(n.at(i).integerInRange(0, i % 2 == 0 ? width : height));
  if (c[2] <= c[0] || c[3] <= c[1])
    n.fail("[" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) + ", " +
           std::to_string(c[3]) + "] is empty or reversed (expected x0 < x1 and y0 < y1)");
  return c;
}

void readRender(Scene& scene, const Node& r, const RenderSettingsSchema& schema) {
  RenderDefaults& d = scene.defaults;
  if (auto n = r.find("integrator")) d.integrator = n->oneOf(schema.integrators);
  for (const std::string& name : schema.integrators)
    if (auto settings = r.find(name)) {
      if (!settings->isObject()) settings->fail("expected an object of " + name + " settings");
      if (schema.validate) schema.validate(name, *settings);
      d.integratorSettings[name] = settings->raw();
    }
  if (auto n = r.find("spp")) d.spp = static_cast<int>(n->integerInRange(1, kMaxSpp));
  if (auto n = r.find("seed")) d.seed = static_cast<std::uint64_t>(n->integerInRange(0, INT64_MAX));
  if (auto n = r.find("max_depth")) d.maxDepth = static_cast<int>(n->integerInRange(1, 1024));
  if (auto n = r.find("photons")) d.photons = n->integerInRange(1, kMaxPhotons);
  if (auto n = r.find("agents")) d.agents = n->integerInRange(1, kMaxPhotons);
  if (auto n = r.find("crop")) d.crop = readCrop(*n, scene.width, scene.height);
}

// The scene of a parsed document, named `name` (its sourceFile), its meshes found from `baseDir`.
std::unique_ptr<Scene> readScene(const Document& doc, const std::string& name,
                                 const std::filesystem::path& baseDir, const RenderSettingsSchema& schema) {
  Node root = doc.root();
  if (!root.isObject()) root.fail("expected a JSON object at the top level");
  auto scene = std::make_unique<Scene>();
  scene->sourceFile = name;
  ParsedScene ps{*scene, {}, {}, baseDir};

  if (auto d = root.find("description")) scene->description = d->string();
  readCamera(*scene, root.at("camera"));
  Node film = root.at("film");
  scene->width = static_cast<int>(film.at("width").integerInRange(1, kMaxFilmSize));
  scene->height = static_cast<int>(film.at("height").integerInRange(1, kMaxFilmSize));
  if (auto r = root.find("render")) readRender(*scene, *r, schema);

  std::set<std::string> materialNames;
  for (const Node& m : root.at("materials").elements()) readMaterial(ps, m, materialNames);
  // Lights first, so that their indices are known; their shapes are appended to the list.
  if (auto lights = root.find("lights"))
    for (const Node& l : lights->elements()) readLight(ps, l);
  for (const Node& s : root.at("shapes").elements()) readShape(ps, s);
  if (scene->lights.empty()) root.fail("the scene has no light (add one under \"lights\")");

  doc.requireAllRead();
  scene->commit();
  return scene;
}

}  // namespace

std::unique_ptr<Scene> Scene::load(const std::string& path, const RenderSettingsSchema& schema) {
  return readScene(Document::fromFile(path), path, std::filesystem::path(path).parent_path(), schema);
}

std::unique_ptr<Scene> Scene::fromText(const std::string& text, const std::string& name,
                                       const std::string& baseDir, const RenderSettingsSchema& schema) {
  return readScene(Document::fromString(text, name), name, baseDir, schema);
}

}  // namespace lighting
