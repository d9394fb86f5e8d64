#pragma once
// The one exception type for declaration errors: thrown at once, by the call that makes the
// mistake, with a message that names the agent, behaviour or graph involved.

#include <stdexcept>
#include <string>

namespace framework {

class ModelError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace framework
