// The `ala` program against hostile arguments: no output may
// name the same file as another role (the scene, its meshes, the model file, the other
// outputs), all outputs land together or not at all, directories are created only for a valid
// run, a signal leaves no temporary (and, before the pixels, no output), and special files and
// absurd numbers are refused with a message, before any work, instead of hanging or being
// silently reinterpreted.

#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "tests/lighting/test_util.h"
#include "tests/testutil/spawn.h"

namespace {

using testutil::CommandResult;
CommandResult run(const std::string& args) { return testutil::runAla(args); }

std::string cornell() { return testutil::sourcePath("scenes/cornell-box.json"); }
const std::string kSmall = " --integrator path --spp 1 --width 8 --height 8 -q";

using testutil::filesIn;
using testutil::slurp;

TEST(CliReliability, AliasedOutputsAreRefusedBeforeAnyWork) {
  auto dir = testutil::tempDir("alias");
  std::string scene = (dir / "scene.json").string();
  std::filesystem::copy_file(cornell(), scene);
  std::string original = slurp(scene);
  std::string sceneDir = testutil::sourcePath("scenes");
  // The stats onto the scene.
  CommandResult r = run("render " + scene + kSmall + " -o " + (dir / "x.exr").string() + " --stats " + scene);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("--stats '" + scene + "': names the same file as scene"), std::string::npos)
      << r.output;
  EXPECT_EQ(slurp(scene), original);
  // A scene named s.exr rendered onto itself (through another spelling of its path).
  std::string sexr = (dir / "s.exr").string();
  std::filesystem::copy_file(cornell(), sexr);
  r = run("render " + sexr + kSmall + " -o " + (dir / "." / "s.exr").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("names the same file as scene"), std::string::npos) << r.output;
  EXPECT_EQ(slurp(sexr), original);
  // The stats onto the image, and onto the PNG beside it.
  r = run("render " + cornell() + kSmall + " -o " + (dir / "a.exr").string() + " --stats " +
          (dir / "a.exr").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("names the same file as --output"), std::string::npos) << r.output;
  r = run("render " + cornell() + kSmall + " -o " + (dir / "a.exr").string() + " --stats " +
          (dir / "a.png").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("names the same file as the PNG"), std::string::npos) << r.output;
  EXPECT_EQ(filesIn(dir), (std::vector<std::string>{"s.exr", "scene.json"}));
}

TEST(CliReliability, OutputsAreCommittedTogetherOrNotAtAll) {
  auto dir = testutil::tempDir("together");
  // A directory where the stats go: refused before the render.
  std::filesystem::create_directories(dir / "stats-dir");
  CommandResult r = run("render " + cornell() + kSmall + " -o " + (dir / "a.exr").string() + " --stats " +
                        (dir / "stats-dir").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("--stats '" + (dir / "stats-dir").string() + "': is a directory"),
            std::string::npos)
      << r.output;
  // Stats under a plain file (cannot be created): no EXR, no PNG, no temporary left.
  testutil::writeFile(dir / "plain", "x");
  r = run("render " + cornell() + kSmall + " -o " + (dir / "b.exr").string() + " --stats " +
          (dir / "plain" / "s.json").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("cannot write '" + (dir / "plain" / "s.json").string() + "'"), std::string::npos)
      << r.output;
  // A directory where the PNG goes.
  std::filesystem::create_directories(dir / "c.png");
  r = run("render " + cornell() + kSmall + " -o " + (dir / "c.exr").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("is a directory"), std::string::npos) << r.output;
  EXPECT_EQ(filesIn(dir), (std::vector<std::string>{"c.png", "plain", "stats-dir"}));
}

TEST(CliReliability, OutputDirectoriesAreCreatedOnlyForAValidRun) {
  auto dir = testutil::tempDir("dirs");
  std::string bad = testutil::writeFile(dir / "bad.json", R"({"camera": {}})");
  CommandResult r = run("render " + bad + " -q -o " + (dir / "new" / "deep" / "x.exr").string() +
                        " --stats " + (dir / "other" / "s.json").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_FALSE(std::filesystem::exists(dir / "new"));
  EXPECT_FALSE(std::filesystem::exists(dir / "other"));
  r = run("render " + cornell() + kSmall + " -o " + (dir / "new" / "deep" / "x.exr").string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "new" / "deep" / "x.png"));
}

// Starts a long render of the Cornell box to `out` (and `stats`), waits until its
// temporaries are staged (just before the pixels start), and returns its pid.
// `staged`: the temporaries the run stages before its render (its two outputs, the stats, and
// the AOV PNGs of `extra`), all in `dir`: out/ is created only when they are committed.
pid_t startLongRender(const std::filesystem::path& dir, const std::string& out, const std::string& stats,
                      const std::vector<std::string>& extra = {}, std::size_t staged = 3) {
  std::vector<std::string> args = {"render", cornell(), "--integrator", "path", "--spp", "4096", "-q",
                                   "-o",     out,       "--stats",      stats};
  args.insert(args.end(), extra.begin(), extra.end());
  pid_t pid = testutil::spawnAla(args);
  if (pid == 0) return 0;
  testutil::waitForFiles(dir, staged);
  EXPECT_EQ(filesIn(dir).size(), staged) << "the temporaries never appeared";
  return pid;
}

// Starts a long render (startLongRender), lets it run `wait`, sends `sig` and returns the exit
// status. A render still preparing when the signal comes ends with nothing written, as it must;
// on a loaded machine that can take longer than the first wait, so then the run is repeated
// with a longer one (1 s, then 4 s) until it was stopped among its pixels.
int interruptAmongThePixels(const std::filesystem::path& dir, const std::string& out,
                            const std::string& stats, int sig, const std::vector<std::string>& extra = {},
                            std::size_t staged = 3) {
  int status = -1;
  for (int waitMs : {200, 1000, 4000}) {
    pid_t pid = startLongRender(dir, out, stats, extra, staged);
    if (pid <= 0) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(waitMs));
    status = testutil::signalAndWait(pid, sig);
    const bool wroteNothing = WIFEXITED(status) && WEXITSTATUS(status) == 128 + sig && filesIn(dir).empty();
    if (!wroteNothing) break;
  }
  return status;
}

// The AOV PNGs are staged with the other outputs before the render (an unwritable place would
// be found before any work) and committed with them: an interrupted render with --aov leaves
// the partial EXR with its layers, every PNG, the stats listing them, and no temporary.
TEST(CliReliability, AovOutputsAreStagedAndCommittedWithTheOthers) {
  auto dir = testutil::tempDir("interrupt-aov");
  std::string out = (dir / "out" / "x.exr").string(), stats = (dir / "s.json").string();
  const int status = interruptAmongThePixels(dir, out, stats, SIGINT, {"--aov", "albedo,depth"}, 5);
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT);
  EXPECT_EQ(filesIn(dir), (std::vector<std::string>{"out", "out/x.albedo.png", "out/x.depth.png", "out/x.exr",
                                                    "out/x.png", "s.json"}));
  auto s = testutil::readJson(stats);
  EXPECT_EQ(s["partial"], true);
  EXPECT_EQ(s["aovs"]["png"], (nlohmann::json{(dir / "out" / "x.albedo.png").string(),
                                              (dir / "out" / "x.depth.png").string()}));
  EXPECT_EQ(lighting::readImage(out).width, 512);
}

TEST(CliReliability, InterruptKeepsThePartialImageAndNoTemporary) {
  for (int sig : {SIGINT, SIGTERM}) {
    auto dir = testutil::tempDir("interrupt-" + std::to_string(sig));
    std::string out = (dir / "out" / "x.exr").string(), stats = (dir / "s.json").string();
    const int status = interruptAmongThePixels(dir, out, stats, sig);
    ASSERT_TRUE(WIFEXITED(status)) << status;
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    EXPECT_EQ(filesIn(dir), (std::vector<std::string>{"out", "out/x.exr", "out/x.png", "s.json"}));
    auto s = testutil::readJson(stats);
    EXPECT_EQ(s["partial"], true);
    EXPECT_EQ(s["tiles_total"], 32 * 32);
    EXPECT_LT(s["tiles_done"].get<int>(), 32 * 32);
    lighting::Image img = lighting::readImage(out);
    EXPECT_EQ(img.width, 512);
    EXPECT_EQ(img.height, 512);
  }
}

TEST(CliReliability, SecondSignalExitsAtOnceAndLeavesNoTemporary) {
  auto dir = testutil::tempDir("second-signal");
  pid_t pid = startLongRender(dir, (dir / "out" / "x.exr").string(), (dir / "s.json").string());
  ASSERT_GT(pid, 0);
  // Once the workers are inside their first tiles (before, the first signal finds no tile
  // begun and the run ends before the second one arrives).
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(pid, SIGINT);
  // Apart, so that they are two signals (a pending one absorbs the next); the workers are
  // still finishing their tiles (a 16x16 tile at 4096 spp takes far longer than this).
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const int status = testutil::signalAndWait(pid, SIGINT);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) << status;
  EXPECT_EQ(filesIn(dir), std::vector<std::string>{});
}

TEST(CliReliability, SpecialFilesAreRefusedInsteadOfRead) {
  auto dir = testutil::tempDir("special");
  CommandResult r = run("info /dev/zero");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("ala: error: /dev/zero: <root>: is not a regular file"), std::string::npos)
      << r.output;
  r = run("compare /dev/zero /dev/zero");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("cannot read image '/dev/zero': not a regular file"), std::string::npos)
      << r.output;
  // A PPM header that claims 100000 x 100000 pixels (30 GB) is refused, not allocated.
  std::string ppm = testutil::writeFile(dir / "huge.ppm", "P6\n100000 100000\n255\n");
  r = run("compare " + ppm + " " + ppm);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("image '" + ppm + "': its header claims 100000x100000 pixels"), std::string::npos)
      << r.output;
}

TEST(CliReliability, NumbersOutOfRangeAreRefusedNotWrapped) {
  auto dir = testutil::tempDir("numbers");
  std::string exr = (dir / "x.exr").string();
  for (const char* seed : {"-1", "18446744073709551615", "18446744073709551616", "1e23"}) {
    CommandResult r = run("render " + cornell() + kSmall + " --seed " + seed + " -o " + exr);
    EXPECT_NE(r.status, 0) << seed << ": " << r.output;
    EXPECT_NE(r.output.find("--seed"), std::string::npos) << seed << ": " << r.output;
  }
  CommandResult r = run("render " + cornell() + " --spp 1 --width 8 --height 8 -q --integrator '' -o " + exr);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("--integrator: expected one of path, pm, ala, ala-path, bdpt, vcm, got ''"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(exr));
  ASSERT_EQ(run("render " + cornell() + kSmall + " -o " + exr).status, 0);
  r = run("compare " + exr + " " + exr + " --max-relmse nan");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("--max-relmse: expected a finite number >= 0"), std::string::npos) << r.output;
}

// Every count an integrator allocates from, and the model file's counts, are refused before any
// work (no output directory, no temporary), naming the flag or the file and JSON path.
TEST(CliReliability, AbsurdCountsAreRefusedBeforeAnyWork) {
  auto dir = testutil::tempDir("counts");
  const std::string out = " -q -o " + (dir / "out" / "x.exr").string();
  auto expectRefused = [&](const std::string& args, const std::string& message) {
    auto t0 = std::chrono::steady_clock::now();
    CommandResult r = run(args);
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.status, 1) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
    EXPECT_LT(seconds, 20.0) << args << ": refused only after work";
    EXPECT_FALSE(std::filesystem::exists(dir / "out")) << args << ": left an output directory";
  };
  // The caustic photons of ALA (the Cornell box has a glass ball): was traced for hours.
  expectRefused("render " + cornell() + " --integrator ala --photons 2000000000" + out,
                "ala: error: --photons 2000000000: the caustic map (at most one record per photon emitted): "
                "needs at least");
  expectRefused("render " + cornell() + " --integrator ala --agents 2000000000" + out,
                "ala: error: --agents 2000000000: the agents and their sensors: needs at least");
  expectRefused("render " + cornell() + " --integrator pm --photons 2000000000" + out,
                "ala: error: --photons 2000000000: the photon maps: needs at least");
  // The same count from the scene names the scene file and its JSON path.
  nlohmann::json scene = testutil::readJson(cornell());
  scene["render"]["ala"] = {{"photons", 2000000000}};
  scene["shapes"][5]["file"] = testutil::sourcePath("scenes/meshes/bunny.obj");
  std::string scenePath = testutil::writeFile(dir / "scene.json", scene.dump());
  expectRefused("render " + scenePath + " --integrator ala" + out,
                scenePath + ": render.ala.photons = 2000000000: the caustic map");
  // The model file: a kNN k of 1024, a population (ALA's agents come from casting).
  nlohmann::json model = nlohmann::json::parse(slurp(testutil::sourcePath("lighting/ala/ala_model.json")));
  ASSERT_EQ(model["graphs"][1]["topology"], "knn");
  model["graphs"][1]["k"] = 1024;
  std::string bigK = testutil::writeFile(dir / "k1024.json", model.dump());
  model["graphs"][1]["k"] = 8;
  model["agents"][0]["population"] = 4294967296LL;
  std::string population = testutil::writeFile(dir / "population.json", model.dump());
  const std::string ala = "render " + cornell() + " --integrator ala --width 8 --height 8 --spp 1";
  ::setenv("ALA_MODEL_FILE", bigK.c_str(), 1);
  expectRefused(ala + out, bigK + ": graphs[1].k: expected an integer in [1, 64] for ALA, got 1024");
  ::setenv("ALA_MODEL_FILE", population.c_str(), 1);
  expectRefused(ala + out, population + ": agents[0].population: ");
  ::unsetenv("ALA_MODEL_FILE");
  std::filesystem::remove(dir / "scene.json");
  EXPECT_EQ(filesIn(dir), (std::vector<std::string>{"k1024.json", "population.json"}));
}

// No output may overwrite an input found by loading the scene (its meshes) or the model file,
// nor another output (the AOV PNGs), whichever spelling names it: a symlink, `..`.
TEST(CliReliability, OutputsThatNameAnInputOrAnAovAreRefused) {
  auto dir = testutil::tempDir("inputs");
  std::filesystem::create_directories(dir / "meshes");
  std::filesystem::create_directories(dir / "sub");
  std::string mesh = testutil::writeFile(dir / "meshes" / "tri.obj", "v 1 0 1\nv 2 0 1\nv 1 1 1\nf 1 2 3\n");
  nlohmann::json scene = testutil::readJson(cornell());
  ASSERT_EQ(scene["shapes"][5]["type"], "mesh");
  scene["shapes"][5]["file"] = "meshes/tri.obj";
  std::string scenePath = testutil::writeFile(dir / "scene.json", scene.dump());
  std::filesystem::create_symlink(dir / "meshes" / "tri.obj", dir / "link.obj");
  const std::string exr = " -o " + (dir / "x.exr").string();
  for (const std::string& stats :
       {mesh, (dir / "link.obj").string(), (dir / "sub" / ".." / "meshes" / "tri.obj").string()}) {
    CommandResult r = run("render " + scenePath + kSmall + exr + " --stats " + stats);
    EXPECT_EQ(r.status, 1) << stats << "\n" << r.output;
    EXPECT_NE(r.output.find("--stats '" + stats + "': names the same file as " + scenePath +
                            ": shapes[5].file '" + mesh + "'"),
              std::string::npos)
        << r.output;
  }
  EXPECT_EQ(slurp(mesh), "v 1 0 1\nv 2 0 1\nv 1 1 1\nf 1 2 3\n");
  // The model file, by ALA_MODEL_FILE and by the scene's render.ala.model_file.
  std::string model =
      testutil::writeFile(dir / "model.json", slurp(testutil::sourcePath("lighting/ala/ala_model.json")));
  const std::string ala = " --integrator ala --spp 1 --width 8 --height 8 -q";
  ::setenv("ALA_MODEL_FILE", model.c_str(), 1);
  CommandResult r =
      run("render " + scenePath + ala + exr + " --stats " + (dir / "sub" / ".." / "model.json").string());
  ::unsetenv("ALA_MODEL_FILE");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("names the same file as ALA_MODEL_FILE '" + model + "'"), std::string::npos)
      << r.output;
  scene["render"]["ala"] = {{"model_file", model}};
  std::string withModel = testutil::writeFile(dir / "with-model.json", scene.dump());
  r = run("render " + withModel + ala + exr + " --stats " + model);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("names the same file as the ALA model file (model_file) '" + model + "'"),
            std::string::npos)
      << r.output;
  // An AOV PNG as the stats.
  r = run("render " + scenePath + kSmall + exr + " --aov depth --stats " + (dir / "x.depth.png").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("--aov '" + (dir / "x.depth.png").string() + "': names the same file as --stats"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(slurp(model), slurp(testutil::sourcePath("lighting/ala/ala_model.json")));
  std::filesystem::remove(dir / "link.obj");  // filesIn would name it by its target
  EXPECT_EQ(filesIn(dir), (std::vector<std::string>{"meshes", "meshes/tri.obj", "model.json", "scene.json",
                                                    "sub", "with-model.json"}));
}

// A signal while the photons are traced (long before the pixels) ends the run with 128 + the
// signal, and writes nothing: no image, no PNG, no stats, no temporary, no directory.
TEST(CliReliability, InterruptBeforeThePixelsWritesNothing) {
  auto dir = testutil::tempDir("interrupt-photons");
  // 20 million photons take many seconds to trace on any machine (and fit: about 3.4 GB if
  // they were all traced); the image is 8x8.
  std::vector<std::string> args = {"render",
                                   cornell(),
                                   "--integrator",
                                   "pm",
                                   "--photons",
                                   "20000000",
                                   "--width",
                                   "8",
                                   "--height",
                                   "8",
                                   "--spp",
                                   "1",
                                   "-q",
                                   "-o",
                                   (dir / "out" / "x.exr").string(),
                                   "--stats",
                                   (dir / "s.json").string()};
  pid_t pid = testutil::spawnAla(args);
  ASSERT_GT(pid, 0);
  // The three temporaries are staged in `dir` just before the preparation starts (out/ is
  // created only at the commit).
  ASSERT_TRUE(testutil::waitForFiles(dir, 3, std::chrono::milliseconds(10)))
      << "the temporaries never appeared";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  auto t0 = std::chrono::steady_clock::now();
  const int status = testutil::signalAndWait(pid, SIGINT);
  ASSERT_NE(status, -1);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT);
  EXPECT_LT(seconds, 10.0) << "the tracing did not stop";
  EXPECT_EQ(filesIn(dir), std::vector<std::string>{});
}

}  // namespace
