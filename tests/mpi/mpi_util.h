#pragma once
// Helpers of the Mpi.* tests: the mpirun command line of this machine, and shell commands.

#include <array>
#include <sstream>
#include <string>

#include "tests/lighting/test_util.h"

namespace mpitest {

inline std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Two ranks on this machine: as root (CI runs in a container as root) Open MPI wants the two
// variables; --oversubscribe lets two ranks run on fewer cores, --bind-to none lets a rank use
// more than one thread, and the shared-memory transport without its single-copy mechanism
// (CMA) works inside containers that forbid ptrace.
inline std::string mpirun(int ranks) {
  return std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ") + ALA_MPIEXEC +
         " --oversubscribe --bind-to none --mca btl self,vader --mca btl_vader_single_copy_mechanism none "
         "-np " +
         std::to_string(ranks) + " " + ALA_BINARY_DIR + "/ala ";
}

inline testutil::CommandResult runShell(const std::string& cmd) {
  testutil::CommandResult r;
  FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  int raw = ::pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

}  // namespace mpitest
