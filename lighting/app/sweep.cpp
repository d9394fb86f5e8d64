#include "lighting/app/sweep.h"

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "framework/io/model_json.h"
#include "framework/io/snapshot.h"
#include "framework/sim/simulation.h"
#include "lighting/ala/gold_miner.h"
#include "lighting/app/output_rules.h"
#include "lighting/app/registry.h"
#include "lighting/app/render_setup.h"
#include "lighting/core/stopwatch.h"
#include "lighting/film/image.h"
#include "lighting/film/staged_outputs.h"

namespace lighting {

namespace {

struct Param {
  std::string path;                   // as given
  std::vector<std::string> segments;  // the JSON path, split
  std::vector<nlohmann::json> values;
};

std::vector<std::string> split(const std::string& text, char by) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string part; std::getline(s, part, by);) out.push_back(part);
  if (!text.empty() && text.back() == by) out.emplace_back();
  return out;
}

// "v1,v2,...": split at the commas outside brackets and quotes, so that a value may be a JSON
// array or object ("[0.5,0.1,0.1]").
std::vector<std::string> splitValues(const std::string& text) {
  std::vector<std::string> out(1);
  int depth = 0;
  bool quoted = false;
  for (char c : text) {
    if (c == '"') quoted = !quoted;
    if (!quoted && (c == '[' || c == '{')) ++depth;
    if (!quoted && (c == ']' || c == '}')) --depth;
    if (c == ',' && depth == 0 && !quoted)
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

// The node at `segments`, or throws naming where the path left the file.
nlohmann::json& resolve(nlohmann::json& root, const Param& p, const std::string& file) {
  nlohmann::json* node = &root;
  std::string at;
  for (const std::string& seg : p.segments) {
    const std::string where = at.empty() ? "the top level" : at;
    nlohmann::json* next = nullptr;
    if (node->is_object()) {
      if (node->contains(seg)) next = &(*node)[seg];
    } else if (node->is_array()) {
      char* end = nullptr;
      unsigned long index = std::strtoul(seg.c_str(), &end, 10);
      if (!seg.empty() && *end == '\0') {
        if (index < node->size()) next = &(*node)[index];
      } else {
        for (auto& element : *node)
          if (element.is_object() && element.contains("name") && element["name"] == seg) next = &element;
      }
    }
    if (!next)
      throw std::runtime_error("--param '" + p.path + "': " + file + " has no '" + seg + "' at " + where);
    node = next;
    at += (at.empty() ? "" : ".") + seg;
  }
  return *node;
}

// "v": JSON if it parses (numbers, true, false, "quoted"), else the text as a string.
nlohmann::json parseValue(const std::string& text) {
  nlohmann::json v = nlohmann::json::parse(text, nullptr, false);
  return v.is_discarded() ? nlohmann::json(text) : v;
}

const char* typeName(const nlohmann::json& v) {
  return v.is_boolean()          ? "a boolean"
         : v.is_number_integer() ? "an integer"
         : v.is_number()         ? "a number"
         : v.is_string()         ? "a string"
         : v.is_array()          ? "an array"
         : v.is_object()         ? "an object"
                                 : "null";
}

// A value may replace the file's if it has its JSON type (an integer may stand for a number).
bool sameType(const nlohmann::json& old, const nlohmann::json& value) {
  if (old.is_number_integer()) return value.is_number_integer();
  if (old.is_number()) return value.is_number();
  return old.type() == value.type();
}

std::vector<Param> parseParams(const std::vector<std::string>& texts, nlohmann::json& root,
                               const std::string& file) {
  std::vector<Param> params;
  for (const std::string& text : texts) {
    const std::size_t eq = text.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
      throw std::runtime_error("--param '" + text + "': expected PATH=v1,v2,...");
    Param p;
    p.path = text.substr(0, eq);
    p.segments = split(p.path, '.');
    for (const std::string& s : p.segments)
      if (s.empty())
        throw std::runtime_error("--param '" + text + "': empty key in the path '" + p.path + "'");
    const nlohmann::json& old = resolve(root, p, file);
    for (const std::string& v : splitValues(text.substr(eq + 1))) {
      if (v.empty()) throw std::runtime_error("--param '" + text + "': an empty value");
      nlohmann::json value = parseValue(v);
      if (!sameType(old, value))
        throw std::runtime_error("--param '" + text + "': " + file + ": " + p.path + " is " + typeName(old) +
                                 ", got '" + v + "'");
      p.values.push_back(value);
    }
    params.push_back(p);
  }
  return params;
}

struct Member {
  std::vector<nlohmann::json> values;  // one per param
  int run = 0;
  std::uint64_t seed = 0;
};

// A scene's mesh files are relative to its folder: a member's scene, written elsewhere, names
// them absolutely.
void absoluteFiles(nlohmann::json& scene, const std::filesystem::path& folder) {
  if (!scene.contains("shapes") || !scene["shapes"].is_array()) return;
  for (auto& s : scene["shapes"])
    if (s.is_object() && s.contains("file") && s["file"].is_string()) {
      std::filesystem::path f = s["file"].get<std::string>();
      if (f.is_relative()) s["file"] = (folder / f).string();
    }
}

std::string number(double x) {
  std::ostringstream s;
  s.precision(9);
  s << x;
  return s.str();
}

// FNV-1a over the final state: two runs with equal states print the same digest.
std::string digest(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  std::ostringstream s;
  s << std::hex << h;
  return s.str();
}

class Study {
 public:
  // With `files`, the meshes every swept scene names join its inputs and are checked with it
  // (a member's mesh may not be the CSV).
  Study(const SweepOptions& o, const framework::Comm& comm, OutputRules* files = nullptr)
      : o_(o), comm_(comm), files_(files) {
    if (o.runs < 1) throw std::runtime_error("--runs: expected at least 1, got " + std::to_string(o.runs));
    if (o.steps < 0) throw std::runtime_error("--steps: expected >= 0, got " + std::to_string(o.steps));
    std::ifstream in(o.file);
    if (!in) throw std::runtime_error(o.file + ": cannot open");
    root_ = nlohmann::json::parse(in, nullptr, false);
    if (root_.is_discarded() || !root_.is_object()) throw std::runtime_error(o.file + ": not a JSON object");
    scene_ = root_.contains("camera");
    if (!scene_ && !(root_.contains("agents") && root_.contains("behaviours")))
      throw std::runtime_error(o.file +
                               ": neither a scene (no 'camera') nor a model file (no 'agents' and "
                               "'behaviours')");
    if (!o.reference.empty() && !scene_)
      throw std::runtime_error("--reference: only for a scene (" + o.file + " is a model file)");
    params_ = parseParams(o.params, root_, o.file);
    std::uint64_t base = o.seed.value_or(0);
    if (!o.seed && scene_ && root_.contains("render") && root_["render"].contains("seed") &&
        root_["render"]["seed"].is_number_unsigned())
      base = root_["render"]["seed"].get<std::uint64_t>();
    // The cartesian product, the last list fastest, each combination run o.runs times.
    std::size_t combos = 1;
    for (const Param& p : params_) combos *= p.values.size();
    for (std::size_t c = 0; c < combos; ++c) {
      std::vector<nlohmann::json> values(params_.size());
      std::size_t rest = c;
      for (std::size_t k = params_.size(); k-- > 0;) {
        values[k] = params_[k].values[rest % params_[k].values.size()];
        rest /= params_[k].values.size();
      }
      for (int r = 0; r < o.runs; ++r) members_.push_back({values, r, base + static_cast<std::uint64_t>(r)});
    }
    if (!o.reference.empty()) reference_ = readImage(o.reference);
    tempDir_ = std::filesystem::temp_directory_path() /
               ("ala-sweep-" + std::to_string(::getpid()) + "-" + std::to_string(comm.rank()));
    std::filesystem::create_directories(tempDir_);
    // Every combination checked before any work: its file loaded as a member would load it.
    for (std::size_t m = 0; m < members_.size(); m += static_cast<std::size_t>(o.runs)) check(m);
    if (files_) files_->check();
  }
  ~Study() {
    std::error_code ec;
    std::filesystem::remove_all(tempDir_, ec);
  }

  std::string run() {
    std::vector<std::string> mine;  // rows of this rank's members, in member order
    for (std::size_t m = static_cast<std::size_t>(comm_.rank()); m < members_.size();
         m += static_cast<std::size_t>(comm_.size()))
      mine.push_back(runMember(m));
    framework::ByteWriter out;
    out.put<std::uint64_t>(mine.size());
    for (const std::string& row : mine) out.putVector(std::vector<char>(row.begin(), row.end()));
    std::vector<framework::Bytes> all = comm_.gather(out.bytes());
    if (!comm_.isRoot()) return "";
    std::vector<std::vector<std::string>> rows(all.size());
    for (std::size_t r = 0; r < all.size(); ++r) {
      framework::ByteReader in(all[r]);
      const auto n = in.get<std::uint64_t>();
      for (std::uint64_t i = 0; i < n; ++i) {
        std::vector<char> text;
        in.appendVector(text);
        rows[r].emplace_back(text.begin(), text.end());
      }
    }
    std::string csv = header();
    for (std::size_t m = 0; m < members_.size(); ++m)
      csv += rows[m % rows.size()][m / rows.size()];  // round robin, back in member order
    return csv;
  }

 private:
  std::string label(std::size_t m) const {
    std::string s = "member " + std::to_string(m) + " (";
    for (std::size_t k = 0; k < params_.size(); ++k)
      s += (k ? ", " : "") + params_[k].path + "=" + members_[m].values[k].dump();
    return s + ")";
  }

  nlohmann::json memberJson(std::size_t m) const {
    nlohmann::json doc = root_;
    for (std::size_t k = 0; k < params_.size(); ++k)
      resolve(doc, params_[k], o_.file) = members_[m].values[k];
    return doc;
  }

  std::string memberFile(std::size_t m) const {
    nlohmann::json doc = memberJson(m);
    absoluteFiles(doc, std::filesystem::absolute(o_.file).parent_path());
    const std::string path = (tempDir_ / ("member-" + std::to_string(m) + ".json")).string();
    std::ofstream(path) << doc.dump(1);
    return path;
  }

  framework::ModelDescription loadModel(std::size_t m) const {
    framework::BehaviourRegistry registry;
    registerAlaBehaviours(registry);
    return framework::loadModelString(memberJson(m).dump(), o_.file + " " + label(m), registry);
  }

  void check(std::size_t m) {
    std::string file;
    try {
      if (scene_) {
        file = memberFile(m);
        auto scene = loadScene(file);
        // The image is the crop's when the member has a render.crop.
        const PixelRect film = renderOptions(*scene, {}).pixels();
        if (!o_.reference.empty() && (film.width() != reference_.width || film.height() != reference_.height))
          throw std::runtime_error(std::string(scene->defaults.crop ? "the crop" : "the film") + " is " +
                                   std::to_string(film.width()) + "x" + std::to_string(film.height()) +
                                   ", --reference '" + o_.reference + "' is " +
                                   std::to_string(reference_.width) + "x" +
                                   std::to_string(reference_.height));
        makeIntegrator(scene->defaults.integrator, *scene);
        if (files_)
          for (const auto& mesh : scene->meshFiles)
            files_->input(o_.file + ": " + label(m) + ": " + mesh.jsonPath, mesh.file);
      } else {
        loadModel(m);
      }
    } catch (const std::exception& e) {
      // The member's file is a temporary: its name says nothing to the user.
      std::string what = e.what();
      if (!file.empty() && what.rfind(file + ": ", 0) == 0) what = what.substr(file.size() + 2);
      throw std::runtime_error(o_.file + ": " + label(m) + ": " + what);
    }
  }

  std::string header() const {
    std::string h = "member";
    for (const Param& p : params_) h += "," + p.path;
    h += ",run,seed,time_s,memory_bytes";
    h += scene_ ? ",mean_luminance" : ",agents,state_digest";
    if (!o_.reference.empty()) h += ",relmse";
    return h + "\n";
  }

  std::string runMember(std::size_t m) {
    const Member& member = members_[m];
    std::string row = std::to_string(m);
    for (const nlohmann::json& v : member.values) {
      std::string text = v.is_string() ? v.get<std::string>() : v.dump();
      if (text.find_first_of(",\"\n") != std::string::npos) {  // RFC 4180: quoted, quotes doubled
        std::string quoted = "\"";
        for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
        text = quoted + "\"";
      }
      row += "," + text;
    }
    row += "," + std::to_string(member.run) + "," + std::to_string(member.seed);
    if (scene_) {
      auto scene = loadScene(memberFile(m));
      auto integrator = makeIntegrator(scene->defaults.integrator, *scene);
      RenderOverrides overrides;
      overrides.seed = member.seed;
      overrides.threads = o_.threads;
      RenderResult r = integrator->render(*scene, renderOptions(*scene, overrides));
      double luminanceSum = 0;
      for (const Rgb& p : r.image.pixels) luminanceSum += luminance(p);
      row += "," + number(r.stats["time"]["total_s"].get<double>()) + "," +
             std::to_string(r.stats["memory"]["total_bytes"].get<std::uint64_t>()) + "," +
             number(luminanceSum / static_cast<double>(r.image.pixels.size()));
      if (!o_.reference.empty()) row += "," + number(compareImages(r.image, reference_).relmse);
    } else {
      framework::ModelDescription model = loadModel(m);
      auto t0 = std::chrono::steady_clock::now();
      framework::Simulation sim(model, framework::SimulationConfig{member.seed, o_.threads});
      sim.run(static_cast<std::uint64_t>(o_.steps));
      const double seconds = secondsSince(t0);
      std::size_t bytes = 0;
      for (std::size_t t = 0; t < model.agents().size(); ++t)
        bytes += sim.population(static_cast<int>(t)).bytes();
      row += "," + number(seconds) + "," + std::to_string(bytes) + "," + std::to_string(sim.agentCount()) +
             "," + digest(framework::snapshotText(sim));
    }
    return row + "\n";
  }

  const SweepOptions& o_;
  const framework::Comm& comm_;
  OutputRules* files_;
  nlohmann::json root_;
  bool scene_ = false;
  std::vector<Param> params_;
  std::vector<Member> members_;
  Image reference_;
  std::filesystem::path tempDir_;
};

}  // namespace

std::string sweep(const SweepOptions& options, const framework::Comm& comm) {
  Study study(options, comm);
  return study.run();
}

int runSweep(const SweepOptions& options, const framework::Comm& comm) {
  if (!options.output.empty() && std::filesystem::path(options.output).extension() != ".csv")
    throw std::runtime_error("--output '" + options.output + "': expected a path ending in .csv");
  // The CSV may be neither the swept file, the reference nor a mesh of a swept scene
  // (lighting/app/output_rules.h); it is staged before the runs (an unwritable place is found
  // first) and committed after them.
  OutputRules files;
  files.input("file", options.file);
  if (!options.reference.empty()) files.input("--reference", options.reference);
  if (!options.output.empty()) files.output("--output", options.output);
  files.check();
  Study study(options, comm, &files);  // every member checked, its meshes among the inputs
  std::optional<StagedOutputs> staged;
  if (comm.isRoot() && !options.output.empty()) staged.emplace(files.outputs());
  const std::string csv = study.run();
  if (!comm.isRoot()) return 0;
  if (options.output.empty()) {
    std::cout << csv;
  } else {
    writeTextFile(staged->temporary(0), csv);
    staged->commit();
  }
  return 0;
}

}  // namespace lighting
