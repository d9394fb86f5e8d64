#include "framework/io/checkpoint.h"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

namespace framework {

void writeCheckpoint(Simulation& sim, const std::string& path) {
  std::vector<std::byte> bytes = sim.saveState();
  // Written beside the target and renamed over it, so that a run killed while writing leaves
  // the previous checkpoint whole.
  const std::string temporary = path + ".partial";
  {
    std::ofstream f(temporary, std::ios::binary);
    if (!f) throw std::runtime_error(path + ": cannot open file for writing");
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    f.close();
    if (!f) {
      std::remove(temporary.c_str());
      throw std::runtime_error(path + ": write failed");
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw std::runtime_error(path + ": cannot replace the file");
  }
}

void readCheckpoint(Simulation& sim, const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot open checkpoint");
  std::vector<char> text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<std::byte> bytes(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) bytes[i] = static_cast<std::byte>(text[i]);
  sim.loadState(bytes, path);
}

}  // namespace framework
