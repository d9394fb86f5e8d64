#include "lighting/app/ranks.h"

#include <iostream>
#include <stdexcept>

namespace lighting {

void checkRanks(const framework::Comm& world, const std::string& command) {
  if (!framework::MpiSession::builtWithMpi() && framework::MpiSession::launcherSize() > 1)
    throw std::runtime_error("started as " + std::to_string(framework::MpiSession::launcherSize()) +
                             " ranks, but " + framework::MpiSession::noMpiMessage());
  if (world.distributed() && command != "render" && command != "sweep")
    throw std::runtime_error("ala " + command +
                             " runs in one process; only render and sweep split their work "
                             "over ranks: run it without mpirun");
}

int reportError(const framework::Comm& world, const std::exception& e) {
  if (world.isRoot())
    std::cerr << "ala: error: " << e.what() << std::endl;
  else
    std::cerr << "ala: rank " << world.rank() << ": error: " << e.what() << std::endl;
  // Before the first collective the ranks have all checked the same input and failed alike
  // (a bad scene, a bad flag): they end normally. Later, the others may be waiting for this
  // one inside a collective: only MPI_Abort ends them.
  if (world.distributed() && world.collectives() > 0) world.abort(1);
  return 1;
}

}  // namespace lighting
