// An outside project's program: loads a scene, renders it with every integrator (ALA among
// them, whose model is built into the library) and runs a framework model, through the
// installed headers and libraries alone.
#include <cstdio>
#include <exception>

#include "framework/io/model_json.h"
#include "framework/sim/simulation.h"
#include "lighting/app/registry.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: outside_example SCENE.json\n");
    return 2;
  }
  try {
    auto scene = lighting::loadScene(argv[1]);
    for (const std::string& name : lighting::integratorNames()) {
      lighting::RenderOptions o;
      o.width = o.height = 16;
      o.spp = 1;
      o.threads = 1;
      nlohmann::json counts = nlohmann::json::object();
      for (const std::string& count : lighting::integratorCounts(name)) counts[count] = 2000;
      lighting::RenderResult r = lighting::makeIntegrator(name, *scene, counts)->render(*scene, o);
      double sum = 0;
      for (const lighting::Rgb& p : r.image.pixels) sum += lighting::average(p);
      std::printf("%s: mean radiance %.6g\n", name.c_str(), sum / static_cast<double>(r.image.pixels.size()));
    }
    framework::ModelDescription model = framework::loadModelString(
        R"({"model": "counter", "agents": [{"name": "A", "population": 10,
             "variables": [{"name": "x", "type": "float"}]}]})",
        "inline", {});
    framework::Simulation sim(model, {.seed = 1, .threads = 1});
    sim.run(3);
    std::printf("framework: %zu agents after %llu steps\n", sim.agentCount(),
                static_cast<unsigned long long>(sim.stepCount()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "outside_example: %s\n", e.what());
    return 1;
  }
  return 0;
}
