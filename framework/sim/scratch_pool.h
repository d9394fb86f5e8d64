#pragma once
// One ThreadScratch per worker thread (tbb::enumerable_thread_specific), each sized for the
// model's message graphs and agent types. Internal to the scheduler.

#include <tbb/enumerable_thread_specific.h>

#include "framework/sim/simulation.h"

namespace framework {

struct Simulation::ScratchPool {
  ScratchPool(std::size_t graphs, std::size_t types)
      : local([graphs, types] {
          ThreadScratch s;
          s.outboxes.resize(graphs);
          s.sensorEdits.resize(types);
          s.sensorRecords.resize(types);
          return s;
        }) {}
  tbb::enumerable_thread_specific<ThreadScratch> local;
};

}  // namespace framework
