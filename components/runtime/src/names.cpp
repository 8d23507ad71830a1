// SPDX-License-Identifier: Apache-2.0
#include "mpar/runtime/names.hpp"

#include <cctype>
#include <stdexcept>

namespace mpar::rt {

namespace {

bool valid_token(const std::string& t) {
  if (t.empty() || std::isdigit(static_cast<unsigned char>(t[0]))) return false;
  for (char c : t) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

// Checks an absolute name made of '/'-separated tokens.
void check_absolute(const std::string& name, const std::string& what) {
  if (name.empty() || name[0] != '/') throw std::invalid_argument(what + " '" + name + "' must start with '/'");
  if (name == "/") return;
  if (name.back() == '/') throw std::invalid_argument(what + " '" + name + "' must not end with '/'");
  std::size_t start = 1;
  while (start <= name.size()) {
    const std::size_t end = name.find('/', start);
    const std::string token = name.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!valid_token(token)) {
      throw std::invalid_argument(what + " '" + name + "': token '" + token +
                                  "' must be letters, digits and '_' and not start with a digit");
    }
    if (end == std::string::npos) break;
    start = end + 1;
  }
}

}  // namespace

void validate_namespace(const std::string& ns) { check_absolute(ns, "namespace"); }

void validate_node_name(const std::string& name) {
  if (!valid_token(name)) {
    throw std::invalid_argument("node name '" + name + "' must be letters, digits and '_' and not start with a digit");
  }
}

std::string fully_qualified_node_name(const std::string& ns, const std::string& name) {
  return ns == "/" ? "/" + name : ns + "/" + name;
}

std::string expand_topic_name(const std::string& name, const std::string& ns, const std::string& node_name) {
  if (name.empty()) throw std::invalid_argument("topic name must not be empty");
  std::string out;
  if (name[0] == '/') {
    out = name;
  } else if (name[0] == '~') {
    if (name.size() > 1 && name[1] != '/')
      throw std::invalid_argument("topic '" + name + "': '~' must be followed by '/'");
    out = fully_qualified_node_name(ns, node_name) + name.substr(1);
  } else {
    out = (ns == "/" ? "" : ns) + "/" + name;
  }
  check_absolute(out, "topic");
  return out;
}

std::string resolve_topic_name(const std::string& name, const std::string& ns, const std::string& node_name,
                               const std::map<std::string, std::string>& remaps) {
  const std::string expanded = expand_topic_name(name, ns, node_name);
  for (const auto& [from, to] : remaps) {
    if (from.rfind("__", 0) == 0) continue;  // __node, __ns are not topic rules
    if (expand_topic_name(from, ns, node_name) == expanded) return expand_topic_name(to, ns, node_name);
  }
  return expanded;
}

std::string dds_topic_name(const std::string& resolved_name) { return "rt" + resolved_name; }

}  // namespace mpar::rt
