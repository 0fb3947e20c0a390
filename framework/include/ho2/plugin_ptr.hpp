#pragma once
// Owning pointer to an object a plugin created. Its deleter holds the plugin's
// library, so the code of the object's destructor (and vtable) stays mapped for as
// long as the object lives, whatever order owners are destroyed in.
#include <memory>

namespace ho2 {

struct PluginDeleter {
  std::shared_ptr<const void> library;  // keeps the shared library loaded
  template <class T>
  void operator()(T* object) const {
    delete object;  // runs the plugin's destructor while `library` is still held
  }
};

template <class T>
using PluginPtr = std::unique_ptr<T, PluginDeleter>;

// Wraps an object that needs no library (built into the framework or a test).
template <class T>
PluginPtr<T> make_local(T* object) {
  return PluginPtr<T>(object, PluginDeleter{});
}

}  // namespace ho2
