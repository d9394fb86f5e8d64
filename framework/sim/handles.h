#pragma once
// Typed handles a behaviour resolves once, when it is bound (BehaviourSetup), and then uses for
// every agent: reading a variable through a handle is an indexed load, with no name lookup and
// no check left to do, because the check that the behaviour declared the access was made when
// the handle was issued.

#include <cstdint>

namespace framework {

template <typename T>
struct VarRead {
  int column = -1;
};
template <typename T>
struct VarWrite {
  int column = -1;
  operator VarRead<T>() const { return {column}; }
};

struct SensorKindRef {
  std::uint16_t kind = 0;
  bool writable = false;
};

struct MessageInput {
  int graph = -1;
};
struct MessageOutput {
  int graph = -1;
};

struct BirthType {
  int agentType = -1;
};

}  // namespace framework
