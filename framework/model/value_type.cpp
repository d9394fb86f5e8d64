#include "framework/model/value_type.h"

#include <array>

namespace framework {

namespace {
constexpr std::array<std::string_view, 7> kNames = {"float", "double", "int32", "int64",
                                                    "uint8", "bool",   "vec3"};
}

std::string_view typeName(ValueType t) { return kNames[static_cast<std::size_t>(t)]; }

std::optional<ValueType> parseTypeName(std::string_view s) {
  for (std::size_t i = 0; i < kNames.size(); ++i)
    if (kNames[i] == s) return static_cast<ValueType>(i);
  return std::nullopt;
}

std::size_t storageSize(ValueType t) {
  switch (t) {
    case ValueType::Float:
      return sizeof(float);
    case ValueType::Double:
      return sizeof(double);
    case ValueType::Int32:
      return sizeof(std::int32_t);
    case ValueType::Int64:
      return sizeof(std::int64_t);
    case ValueType::UInt8:
    case ValueType::Bool:
      return 1;
    case ValueType::Vec3:
      return sizeof(Vec3);
  }
  return 0;
}

ValueType typeOf(const Value& v) { return static_cast<ValueType>(v.index()); }

Value defaultValue(ValueType t) {
  switch (t) {
    case ValueType::Float:
      return 0.0f;
    case ValueType::Double:
      return 0.0;
    case ValueType::Int32:
      return std::int32_t{0};
    case ValueType::Int64:
      return std::int64_t{0};
    case ValueType::UInt8:
      return std::uint8_t{0};
    case ValueType::Bool:
      return false;
    case ValueType::Vec3:
      return Vec3{};
  }
  return 0.0f;
}

double toDouble(const Value& v) {
  return std::visit(
      [](const auto& x) -> double {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Vec3>)
          return x.x;
        else
          return static_cast<double>(x);
      },
      v);
}

}  // namespace framework
