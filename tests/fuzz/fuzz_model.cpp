// Fuzz target: the ALA model file (lighting::loadAlaModel: the framework's strict model reader,
// the ALA behaviours' parameters, ALA's limits: lighting/ala/model_file.h). Any input must end
// in a model, an InputError or a ModelError: no crash, no hang, no sanitizer report.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "framework/core/strict_json.h"
#include "framework/model/model_error.h"
#include "lighting/ala/model_file.h"

namespace {
struct ScratchFile {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("ala-fuzz-model-" + std::to_string(::getpid()) + ".json");
  ~ScratchFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ScratchFile scratch;
  {
    std::ofstream(scratch.path, std::ios::binary)
        .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    framework::ModelDescription model = lighting::loadAlaModel(scratch.path.string());
    (void)model.agents().size();
  } catch (const framework::json::InputError&) {
  } catch (const framework::ModelError&) {
  }
  return 0;
}
