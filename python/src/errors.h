#pragma once
// The InputError of a scene, raised in Python as ala.SceneError (python/src/errors.cpp).

#include "framework/core/strict_json.h"

namespace ala_python {

class SceneInputError : public framework::json::InputError {
 public:
  explicit SceneInputError(const framework::json::InputError& e) : InputError(e) {}
};

// Runs `load`, its InputError turned into a SceneInputError.
template <typename Load>
auto asSceneError(Load&& load) {
  try {
    return load();
  } catch (const SceneInputError&) {
    throw;
  } catch (const framework::json::InputError& e) {
    throw SceneInputError(e);
  }
}

}  // namespace ala_python
