#include "framework/io/checkpoint.h"

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

namespace framework {

void writeCheckpoint(Simulation& sim, const std::string& path) {
  std::vector<std::byte> bytes = sim.saveState();
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot open file for writing");
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!f) throw std::runtime_error(path + ": write failed");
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
