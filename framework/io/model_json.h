#pragma once
// Loading a ModelDescription from a JSON model file, with the same checks as the builder API.
// The reading is strict: a wrong type, a missing key or a key nobody reads is an error, and
// every error (including the builder's declaration errors and a behaviour's bad parameters) is
// a json::InputError "<file>: <json path>: <message>". The format is in docs/framework.md.

#include <string>

#include "framework/core/strict_json.h"
#include "framework/model/model_description.h"

namespace framework {

// Behaviour functions named in the file are looked up in `registry` (copied into the model).
ModelDescription loadModelFile(const std::string& path, const BehaviourRegistry& registry);
ModelDescription loadModelString(const std::string& text, const std::string& name,
                                 const BehaviourRegistry& registry);
ModelDescription loadModel(const json::Document& document, const BehaviourRegistry& registry);

// Reads a value of `type` from a JSON node (vec3 as an array of three numbers).
Value readValue(const json::Node& node, ValueType type);

}  // namespace framework
