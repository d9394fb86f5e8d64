#pragma once
// Per-thread buffers a step fills (messages, sensor edits, births) and the per-behaviour data
// the scheduler binds once. Internal to the scheduler; behaviours see AgentContext only.
// Every buffered effect carries a key (agent index or id, behaviour rank, count within the
// call), so merging the buffers of however many threads in key order gives one result.

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/agent_id.h"
#include "framework/graph/mailbox.h"
#include "framework/model/behaviour_description.h"
#include "framework/model/behaviour_registry.h"
#include "framework/storage/sensor_store.h"

namespace framework {

class Simulation;

struct PendingBirth {
  int agentType;
  AgentId parent;
  std::uint64_t order;                        // (behaviour rank << 32) | births so far in the parent's call
  std::vector<std::pair<int, Value>> values;  // (variable index, value); others take defaults
};

struct ThreadScratch {
  std::vector<Outbox> outboxes;                       // per message graph
  std::vector<std::vector<SensorEdit>> sensorEdits;   // per agent type
  std::vector<std::vector<std::byte>> sensorRecords;  // per agent type: the added sensors' fields
  std::vector<PendingBirth> births;
  std::vector<std::uint32_t> live;  // a block function's agents
};

struct VariableAccess {
  std::string name;
  int column;
  ValueType type;
  bool writable;
};

struct BoundBehaviour {
  const BehaviourDescription* description = nullptr;
  int agentType = -1;
  std::uint32_t rank = 0;  // declaration index: orders this behaviour's effects
  std::vector<VariableAccess> variables;
  std::vector<int> inputs, outputs, births;  // graph and agent type indices
  AgentFunction function;
  BlockFunction block;                             // empty: the scheduler calls `function` per agent
  std::function<void(const Simulation&)> prepare;  // empty: none (BehaviourSetup::setPrepareFunction)
};

}  // namespace framework
