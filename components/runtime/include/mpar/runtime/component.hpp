// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mpar/runtime/node.hpp"

namespace mpar::rt {

using ComponentFactory = std::function<std::shared_ptr<Node>(const NodeOptions&)>;

/// Process-wide registry filled by MPAR_REGISTER_COMPONENT when a component library loads.
void register_component(const std::string& class_name, ComponentFactory factory);
/// Null if no loaded library registered `class_name`.
ComponentFactory find_component(const std::string& class_name);
std::vector<std::string> registered_components();

template <class T>
struct ComponentRegistrar {
  explicit ComponentRegistrar(const char* class_name) {
    register_component(class_name, [](const NodeOptions& o) { return std::make_shared<T>(o); });
  }
};

/// Loads (dlopen) the library that the component index names for `class_name` unless the
/// class is registered already. Throws std::runtime_error naming the class and the index.
void load_component_library(const std::string& class_name);

/// Loads the library of `class_name` if needed, constructs the component with `options` and
/// checks its parameters (finalize_parameters), as a container does. Throws
/// std::runtime_error if no library registers the class, and whatever the component's
/// constructor or parameter check throws.
std::shared_ptr<Node> make_component(const std::string& class_name, const NodeOptions& options);

/// Directory of the running executable.
std::string executable_dir();
/// The package share directory: <prefix>/share/mpar next to the executable's bin/
/// (MPAR_SHARE_DIR overrides it).
std::string share_dir();
/// A file named in a parameter: absolute paths stay, relative ones ("params/x.yaml") are taken
/// from the share directory; empty stays empty.
std::string resolve_share_path(const std::string& path);

}  // namespace mpar::rt

/// Registers a component class (a Node subclass with a `(const NodeOptions&)` constructor)
/// under its fully qualified name. Put it once at the end of the component's .cpp.
#define MPAR_REGISTER_COMPONENT(CLASS)                                                   \
  namespace {                                                                            \
  const ::mpar::rt::ComponentRegistrar<CLASS> mpar_component_registrar_instance(#CLASS); \
  }
