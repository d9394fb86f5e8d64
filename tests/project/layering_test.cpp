// The layers of the tree and the arrows between them (docs/architecture.md): a file may include
// headers of its own layer and of layers below it, never of a layer above nor of a sibling
// (pm and ala, path and pm, scene and film never include each other), framework/ never
// includes lighting/, and the benchmark program (bench/) stands on top: it may include the
// lighting layers and the framework, never the test suites (tests/ is in no layer). The check
// reads the #include lines of every source file, so an upward include fails here even where
// the one-library-per-layer link order would not catch it. The render layer also names nothing
// of ALA's, not even in a comment: no type, enum or enumerator declared in lighting/ala/ headers
// and none of the decision names ALA declares; an integrator's decisions reach the render layer
// as a DecisionGroup of names (lighting/render/aov.h).

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;

struct Layer {
  std::string prefix;  // folder, relative to the source root, with a trailing slash
  int rank;            // a file may include layers of lower rank, or its own layer
};

// The folders the checks read: every layer of the tree.
const std::vector<std::string> kLayeredFolders = {"framework", "lighting", "bench"};

// Lowest first. Equal ranks are siblings: neither may include the other.
const std::vector<Layer>& layers() {
  static const std::vector<Layer> table = {
      {"framework/core/", 0},
      {"framework/distributed/", 1},  // MPI behind framework::Comm; includes core (its byte streams)
      {"framework/model/", 1},
      {"framework/storage/", 2},
      {"framework/graph/", 3},
      {"framework/sim/", 4},
      {"framework/expr/", 5},
      {"framework/io/", 6},
      {"framework/examples/", 7},
      {"lighting/core/", 10},
      {"lighting/scene/", 11},
      {"lighting/film/", 11},
      {"lighting/render/", 12},
      {"lighting/photon/", 13},
      {"lighting/integrators/path/", 14},
      {"lighting/integrators/pm/", 14},
      {"lighting/integrators/vcm/", 14},   // the bidirectional core (bdpt and vcm)
      {"lighting/integrators/bdpt/", 15},  // vcm/'s core without merging
      {"lighting/ala/", 14},
      {"lighting/app/", 16},
      {"lighting/app/cli/", 17},  // the `ala` program's commands and the named options
      {"bench/", 20},             // ala-bench, a program of the project: above every lighting layer
  };
  return table;
}

std::optional<Layer> layerOf(const std::string& path) {
  std::optional<Layer> best;
  for (const Layer& l : layers())
    if (path.rfind(l.prefix, 0) == 0 && (!best || l.prefix.size() > best->prefix.size())) best = l;
  return best;
}

// "a.cpp:12: includes lighting/ala/oracle.h (lighting/ala/, a layer above lighting/render/)".
std::vector<std::string> violations(const fs::path& root, const std::vector<std::string>& folders) {
  static const std::regex include(R"(^\s*#\s*include\s*"((framework|lighting|bench|tests)/[^"]+)\")");
  std::vector<std::string> out;
  for (const std::string& folder : folders) {
    if (!fs::exists(root / folder)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(root / folder))
      if (e.is_regular_file() &&
          (e.path().extension() == ".h" || e.path().extension() == ".cpp" || e.path().extension() == ".in"))
        files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      const std::string rel = fs::relative(file, root).generic_string();
      std::optional<Layer> from = layerOf(rel);
      std::ifstream in(file);
      std::string line;
      for (int number = 1; std::getline(in, line); ++number) {
        std::smatch m;
        if (!std::regex_search(line, m, include)) continue;
        const std::string target = m[1];
        std::optional<Layer> to = layerOf(target);
        std::string where = rel + ":" + std::to_string(number) + ": includes " + target;
        if (!from) {
          out.push_back(where + " from a folder that is in no layer (add it to the table)");
        } else if (!to) {
          out.push_back(where + ", which is in no layer");
        } else if (to->prefix != from->prefix && to->rank >= from->rank) {
          out.push_back(where + " (" + to->prefix +
                        (to->rank == from->rank ? ", a sibling of " : ", a layer above ") + from->prefix +
                        ")");
        }
      }
    }
  }
  return out;
}

// A file's relative path and its text.
using SourceText = std::pair<std::string, std::string>;

std::string withoutComments(const std::string& text) {
  static const std::regex comment(R"(//[^\n]*|/\*[\s\S]*?\*/)");
  return std::regex_replace(text, comment, " ");
}

// The names ALA's headers declare: every class, struct, union, alias, enum and enumerator (a
// forward declaration declares nothing here), and, of every DecisionGroup a header defines as
// {"<prefix>", {"<decision>", ...}}, each decision and its channel "<prefix>_<decision>".
std::set<std::string> alaNames(const std::vector<std::string>& headers) {
  static const std::regex type(R"(\b(?:class|struct|union)\s+(\w+)\s*(?:final\s*)?[:{])");
  static const std::regex alias(R"(\busing\s+(\w+)\s*=)");
  static const std::regex enumeration(
      R"(\benum\s+(?:class\s+|struct\s+)?(\w+)\s*(?::\s*[\w:]+\s*)?\{([^}]*)\})");
  static const std::regex enumerator(R"((?:^|,)\s*(\w+))");
  static const std::regex group(R"(\bDecisionGroup\s+\w+\s*\{([^;]*)\}\s*;)");
  static const std::regex literal(R"re("([^"]*)")re");
  std::set<std::string> names;
  auto each = [](const std::string& text, const std::regex& re, auto&& f) {
    for (std::sregex_iterator m(text.begin(), text.end(), re), end; m != end; ++m) f(*m);
  };
  for (const std::string& header : headers) {
    const std::string code = withoutComments(header);
    each(code, type, [&](const std::smatch& m) { names.insert(m[1]); });
    each(code, alias, [&](const std::smatch& m) { names.insert(m[1]); });
    each(code, enumeration, [&](const std::smatch& m) {
      names.insert(m[1]);
      const std::string body = m[2];
      each(body, enumerator, [&](const std::smatch& e) { names.insert(e[1]); });
    });
    each(code, group, [&](const std::smatch& m) {
      const std::string body = m[1];
      std::vector<std::string> strings;
      each(body, literal, [&](const std::smatch& s) { strings.push_back(s[1]); });
      for (std::size_t i = 1; i < strings.size(); ++i) {
        names.insert(strings[i]);
        names.insert(strings[0] + "_" + strings[i]);
      }
    });
  }
  return names;
}

// "lighting/render/aov.h:12: names Foo, which lighting/ala/ declares" for every identifier of
// `files` (code and comments alike) that is one of `names`.
std::vector<std::string> namingViolations(const std::vector<SourceText>& files,
                                          const std::set<std::string>& names) {
  static const std::regex identifier(R"([A-Za-z_]\w*)");
  std::vector<std::string> out;
  for (const auto& [path, text] : files) {
    std::istringstream in(text);
    std::string line;
    for (int number = 1; std::getline(in, line); ++number)
      for (std::sregex_iterator m(line.begin(), line.end(), identifier), end; m != end; ++m)
        if (names.count(m->str()))
          out.push_back(path + ":" + std::to_string(number) + ": names " + m->str() +
                        ", which lighting/ala/ declares");
  }
  return out;
}

// The .h and .cpp files under `folder` of the source tree, sorted by path.
std::vector<SourceText> sourcesUnder(const std::string& folder, bool headersOnly) {
  std::vector<SourceText> files;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(ALA_SOURCE_DIR) / folder))
    if (e.is_regular_file() &&
        (e.path().extension() == ".h" || (!headersOnly && e.path().extension() == ".cpp"))) {
      std::ifstream in(e.path());
      std::stringstream text;
      text << in.rdbuf();
      files.emplace_back(fs::relative(e.path(), ALA_SOURCE_DIR).generic_string(), text.str());
    }
  std::sort(files.begin(), files.end());
  return files;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += "  " + l + "\n";
  return s;
}

fs::path scratchTree(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("ala-layering-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

void writeFile(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

}  // namespace

TEST(Layering, TheTreeIncludesOnlyDownwards) {
  auto v = violations(ALA_SOURCE_DIR, kLayeredFolders);
  EXPECT_TRUE(v.empty()) << "upward or sideways includes:\n" << joined(v);
}

TEST(Layering, EveryFolderOfTheTreeIsInALayer) {
  std::vector<std::string> unplaced;
  for (const std::string& top : kLayeredFolders)
    for (const auto& e : fs::recursive_directory_iterator(fs::path(ALA_SOURCE_DIR) / top))
      if (e.is_regular_file() && (e.path().extension() == ".h" || e.path().extension() == ".cpp")) {
        std::string rel = fs::relative(e.path(), ALA_SOURCE_DIR).generic_string();
        if (!layerOf(rel)) unplaced.push_back(rel);
      }
  EXPECT_TRUE(unplaced.empty()) << joined(unplaced);
}

TEST(Layering, AnUpwardIncludeIsCaught) {
  fs::path root = scratchTree("upward");
  writeFile(root / "lighting/render/integrator.h", "#pragma once\n#include \"lighting/core/math.h\"\n");
  writeFile(root / "lighting/scene/scene.cpp",
            "#include \"lighting/scene/scene.h\"\n#include \"lighting/render/integrator.h\"\n");
  auto v = violations(root, {"lighting"});
  ASSERT_EQ(v.size(), 1u) << joined(v);
  EXPECT_EQ(
      v[0],
      "lighting/scene/scene.cpp:2: includes lighting/render/integrator.h (lighting/render/, a layer above "
      "lighting/scene/)");
  fs::remove_all(root);
}

TEST(Layering, SiblingsAndFrameworkToLightingAreCaught) {
  fs::path root = scratchTree("siblings");
  writeFile(root / "lighting/ala/oracle.cpp", "#include \"lighting/integrators/pm/photon_mapper.h\"\n");
  writeFile(root / "framework/sim/simulation.cpp", "#include \"lighting/scene/scene.h\"\n");
  auto v = violations(root, {"framework", "lighting"});
  ASSERT_EQ(v.size(), 2u) << joined(v);
  EXPECT_NE(v[0].find("a layer above framework/sim/"), std::string::npos) << v[0];
  EXPECT_NE(v[1].find("a sibling of lighting/ala/"), std::string::npos) << v[1];
  fs::remove_all(root);
}

TEST(Layering, TheBenchmarkStandsAboveTheLightingLayersAndBesideTheTests) {
  fs::path root = scratchTree("bench");
  writeFile(root / "bench/run.cpp",
            "#include \"bench/run.h\"\n#include \"lighting/app/registry.h\"\n"
            "#include \"framework/sim/simulation.h\"\n#include \"tests/testutil/spawn.h\"\n");
  writeFile(root / "lighting/app/main.cpp", "#include \"bench/bench.h\"\n");
  auto v = violations(root, {"bench", "lighting"});
  ASSERT_EQ(v.size(), 2u) << joined(v);
  EXPECT_EQ(v[0], "bench/run.cpp:4: includes tests/testutil/spawn.h, which is in no layer");
  EXPECT_EQ(v[1], "lighting/app/main.cpp:1: includes bench/bench.h (bench/, a layer above lighting/app/)");
  fs::remove_all(root);
}

TEST(Layering, TheRenderLayerNamesNothingOfAla) {
  std::vector<std::string> headers;
  for (const auto& [path, text] : sourcesUnder("lighting/ala", true)) headers.push_back(text);
  const std::set<std::string> names = alaNames(headers);
  // The scan sees ALA's declarations, its decision group among them.
  for (const char* name : {"AlaIntegrator", "AlaShadowOracle", "IrradianceDecision", "RecomputedSensorsFar",
                           "recomputed_few_sensors", "irradiance_recomputed_far"})
    EXPECT_EQ(names.count(name), 1u) << name;
  auto v = namingViolations(sourcesUnder("lighting/render", false), names);
  EXPECT_TRUE(v.empty()) << "the render layer names ALA's types or decisions:\n" << joined(v);
}

TEST(Layering, ARenderFileNamingAnAlaTypeOrDecisionIsCaught) {
  const std::set<std::string> names =
      alaNames({"#pragma once\nclass AlaThing;  // forward: declares nothing\n"
                "// struct InAComment {\n"
                "enum class Verdict : std::uint8_t { Kept, Dropped = 2 };\n"
                "struct AlaThing final : public Base {\n  using Count = int;\n};\n"
                "inline const DecisionGroup kVerdicts{\"verdict\", {\"kept\", \"dropped\"}};\n"});
  EXPECT_EQ(names, (std::set<std::string>{"AlaThing", "Count", "Dropped", "Kept", "Verdict", "dropped",
                                          "kept", "verdict_dropped", "verdict_kept"}));
  auto v = namingViolations(
      {{"lighting/render/tile_driver.h",
        "struct RayCounts {\n  // counts Verdict::Kept\n  int keptCount;  // not a name\n};\n"},
       {"lighting/render/aov.cpp", "const char* c = \"oracle.verdict_dropped\";\n"}},
      names);
  EXPECT_EQ(v, (std::vector<std::string>{
                   "lighting/render/tile_driver.h:2: names Verdict, which lighting/ala/ declares",
                   "lighting/render/tile_driver.h:2: names Kept, which lighting/ala/ declares",
                   "lighting/render/aov.cpp:1: names verdict_dropped, which lighting/ala/ declares"}));
}
