// Fuzz target: the strict JSON reader (framework/core/strict_json.h). Any input must end in a
// Document or an InputError: no crash, no hang, no other exception, no sanitizer report.
#include <cstddef>
#include <cstdint>
#include <string>

#include "framework/core/strict_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace framework::json;
  try {
    Document d = Document::fromString(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
    Node root = d.root();
    if (root.isObject()) {
      for (const std::string& k : root.keys()) {
        Node n = root.at(k);
        if (n.isNumber()) {
          (void)n.number();
          if (n.raw().is_number_integer()) (void)n.integer();
        }
      }
      if (auto first = root.find("a")) first->markSubtreeRead();
    }
    d.requireAllRead();
  } catch (const InputError&) {
  }
  return 0;
}
