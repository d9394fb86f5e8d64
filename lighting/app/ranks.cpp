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
  if (world.distributed()) world.abort(1);
  return 1;
}

}  // namespace lighting
