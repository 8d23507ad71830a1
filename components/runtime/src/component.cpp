// SPDX-License-Identifier: Apache-2.0
#include "mpar/runtime/component.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace mpar::rt {

namespace {

std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}

std::map<std::string, ComponentFactory>& registry() {
  static std::map<std::string, ComponentFactory> r;
  return r;
}

std::string dirname_of(const std::string& path) {
  const auto pos = path.rfind('/');
  return pos == std::string::npos ? "." : path.substr(0, pos);
}

}  // namespace

void register_component(const std::string& class_name, ComponentFactory factory) {
  std::lock_guard<std::mutex> lock(registry_mutex());
  registry()[class_name] = std::move(factory);
}

ComponentFactory find_component(const std::string& class_name) {
  std::lock_guard<std::mutex> lock(registry_mutex());
  auto it = registry().find(class_name);
  return it == registry().end() ? ComponentFactory{} : it->second;
}

std::vector<std::string> registered_components() {
  std::lock_guard<std::mutex> lock(registry_mutex());
  std::vector<std::string> out;
  for (const auto& [name, f] : registry()) out.push_back(name);
  return out;
}

std::string executable_dir() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return ".";
  buf[n] = '\0';
  return dirname_of(buf);
}

std::string share_dir() {
  if (const char* v = std::getenv("MPAR_SHARE_DIR")) return v;
  return dirname_of(executable_dir()) + "/share/mpar";
}

std::string resolve_share_path(const std::string& path) {
  return path.empty() || path[0] == '/' ? path : share_dir() + "/" + path;
}

void load_component_library(const std::string& class_name) {
  if (find_component(class_name)) return;
  const char* env = std::getenv("MPAR_COMPONENT_INDEX");
  const std::string index = env ? std::string(env) : share_dir() + "/component_index.txt";
  const std::string prefix = dirname_of(dirname_of(share_dir()));
  std::ifstream in(index);
  if (!in) throw std::runtime_error("component '" + class_name + "': cannot read the component index " + index);
  std::string line, known;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string name, lib;
    if (!(s >> name >> lib)) continue;
    known += (known.empty() ? "" : ", ") + name;
    if (name != class_name) continue;
    const std::string path = lib[0] == '/' ? lib : prefix + "/" + lib;
    if (!dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL)) {
      throw std::runtime_error("component '" + class_name + "': cannot load " + path + ": " + dlerror());
    }
    if (!find_component(class_name)) {
      throw std::runtime_error("component '" + class_name + "': " + path + " loaded but did not register it");
    }
    return;
  }
  throw std::runtime_error("component '" + class_name + "' is not in " + index + " (known: " + known + ")");
}

std::shared_ptr<Node> make_component(const std::string& class_name, const NodeOptions& options) {
  load_component_library(class_name);
  const ComponentFactory factory = find_component(class_name);
  if (!factory) throw std::runtime_error("component '" + class_name + "' is not registered by any loaded library");
  auto node = factory(options);
  node->finalize_parameters();
  return node;
}

}  // namespace mpar::rt
