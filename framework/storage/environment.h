#pragma once
// The values of a model's environment during a run (EnvironmentDescription declares them).
// Set from C++ before or between steps, read by behaviours through handles (EnvProperty,
// EnvObject) and by C++ by name. During a step the environment is read-only, so every agent of
// a step sees the same values whatever the thread count.

#include <memory>
#include <stdexcept>
#include <string>
#include <typeindex>
#include <typeinfo>
#include <vector>

#include "framework/model/environment_description.h"

namespace framework {

// Handles a behaviour resolves once (BehaviourSetup::environment / environmentObject).
template <typename T>
struct EnvProperty {
  int index = -1;
};
template <typename T>
struct EnvObject {
  int index = -1;
};

class Environment {
 public:
  explicit Environment(const EnvironmentDescription& description);

  const EnvironmentDescription& description() const { return *description_; }

  // By name; T must be the declared type. Errors name the property and the call.
  template <typename T>
  void set(const std::string& name, T value) {
    int i = property<T>(name, "set");
    requireUnlocked("set", name);
    values_[i] = Value(value);
  }
  template <typename T>
  T get(const std::string& name) const {
    return std::get<T>(values_[property<T>(name, "get")]);
  }
  template <typename T>
  T get(EnvProperty<T> h) const {
    return *std::get_if<T>(&values_[h.index]);  // the type was checked when h was issued
  }

  // Opaque objects. The environment shares ownership; the type is checked on every read.
  template <typename T>
  void setObject(const std::string& name, std::shared_ptr<const T> object) {
    int i = objectSlot(name, "setObject");
    requireUnlocked("setObject", name);
    objects_[i] = {std::move(object), std::type_index(typeid(T)), typeid(T).name()};
  }
  template <typename T>
  const T& object(const std::string& name) const {
    return *objectPointer<T>(name);
  }
  template <typename T>
  std::shared_ptr<const T> objectPointer(const std::string& name) const {
    return std::static_pointer_cast<const T>(checked(objectSlot(name, "object"), typeid(T)).pointer);
  }
  template <typename T>
  const T& object(EnvObject<T> h) const {
    return *static_cast<const T*>(checked(h.index, typeid(T)).pointer.get());
  }

  // The Simulation locks the environment while a step runs.
  void lock(bool locked) { locked_ = locked; }

 private:
  struct Slot {
    std::shared_ptr<const void> pointer;
    std::type_index type = std::type_index(typeid(void));
    const char* typeName = "";
  };
  template <typename T>
  int property(const std::string& name, const char* call) const {
    int i = description_->propertyIndex(name);
    if (i < 0) failUndeclared("property", name, call);
    ValueType declared = description_->properties()[i].type;
    if (declared != ValueTypeOf<T>::value) failType(name, declared, ValueTypeOf<T>::value, call);
    return i;
  }
  int objectSlot(const std::string& name, const char* call) const;
  const Slot& checked(int index, const std::type_info& asked) const;
  void requireUnlocked(const char* call, const std::string& name) const;
  [[noreturn]] void failUndeclared(const char* what, const std::string& name, const char* call) const;
  [[noreturn]] void failType(const std::string& name, ValueType declared, ValueType asked,
                             const char* call) const;

  const EnvironmentDescription* description_;
  std::vector<Value> values_;
  std::vector<Slot> objects_;
  bool locked_ = false;
};

}  // namespace framework
