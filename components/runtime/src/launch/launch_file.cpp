// SPDX-License-Identifier: Apache-2.0
#include "launch/launch_file.hpp"

#include <cstdlib>
#include <set>

#include <yaml-cpp/yaml.h>

#include "launch/param_value_text.hpp"

namespace mpar::launch {

namespace {

struct Ctx {
  std::string file;
  std::string dir;
  const LaunchEnvironment* env;
  std::map<std::string, std::string> vars;
};

std::string substitute(const std::string& in, const Ctx& c, const std::string& where) {
  std::string out;
  std::size_t i = 0;
  while (i < in.size()) {
    const auto start = in.find("$(", i);
    if (start == std::string::npos) {
      out += in.substr(i);
      break;
    }
    out += in.substr(i, start - i);
    const auto end = in.find(')', start);
    if (end == std::string::npos) throw LaunchError(where + ": unterminated substitution in '" + in + "'");
    const std::string body = in.substr(start + 2, end - start - 2);
    const auto space = body.find(' ');
    const std::string verb = body.substr(0, space);
    const std::string rest = space == std::string::npos ? "" : body.substr(space + 1);
    if (verb == "var") {
      auto it = c.vars.find(rest);
      if (it == c.vars.end()) throw LaunchError(where + ": $(var " + rest + "): no such launch argument");
      out += it->second;
    } else if (verb == "env") {
      const auto sp = rest.find(' ');
      const std::string name = rest.substr(0, sp);
      const char* v = std::getenv(name.c_str());
      if (v) {
        out += v;
      } else if (sp != std::string::npos) {
        out += rest.substr(sp + 1);
      } else {
        throw LaunchError(where + ": $(env " + name + "): variable is not set and has no default");
      }
    } else if (verb == "find-pkg-share") {
      if (rest != "mpar") throw LaunchError(where + ": $(find-pkg-share " + rest + "): only package 'mpar' is known");
      out += c.env->share_dir;
    } else if (verb == "dirname") {
      out += c.dir;
    } else {
      throw LaunchError(where + ": unknown substitution '$(" + verb +
                        " ...)' (known: var, env, find-pkg-share, dirname)");
    }
    i = end + 1;
  }
  return out;
}

std::string str(const YAML::Node& n, const Ctx& c, const std::string& where) {
  if (!n.IsScalar()) throw LaunchError(where + ": must be a scalar");
  return substitute(n.Scalar(), c, where);
}

void check_keys(const YAML::Node& n, const std::set<std::string>& known, const std::string& where) {
  if (!n.IsMap()) throw LaunchError(where + ": must be a map");
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    if (!known.count(k)) {
      std::string list;
      for (const auto& x : known) list += (list.empty() ? "" : ", ") + x;
      throw LaunchError(where + ": unknown key '" + k + "' (known: " + list + ")");
    }
  }
}

// A param value given inline becomes YAML text, substitutions applied to every scalar; string
// values are read as YAML as ROS 2 launch does (param_value_text.hpp).
std::string value_text(const YAML::Node& n, const Ctx& c, const std::string& where) {
  if (n.IsScalar()) return scalar_value_text(str(n, c, where), where);
  if (n.IsSequence()) {
    std::vector<std::string> items;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string w = where + "[" + std::to_string(i) + "]";
      if (!n[i].IsScalar()) throw LaunchError(w + ": list elements must be scalars");
      items.push_back(str(n[i], c, w));
    }
    return list_value_text(items, where);
  }
  throw LaunchError(where + ": parameter value must be a scalar or a list");
}

struct Wiring {
  std::string name, ns;
  std::vector<std::string> param_files;
  std::vector<std::pair<std::string, std::string>> params;
  std::vector<std::pair<std::string, std::string>> remaps;
};

Wiring read_wiring(const YAML::Node& n, const Ctx& c, const std::string& where) {
  Wiring w;
  if (n["name"]) w.name = str(n["name"], c, where + ".name");
  if (n["namespace"]) w.ns = str(n["namespace"], c, where + ".namespace");
  if (!w.ns.empty() && w.ns[0] != '/') w.ns = "/" + w.ns;
  if (const auto p = n["param"]) {
    if (!p.IsSequence()) throw LaunchError(where + ".param: must be a list");
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::string pw = where + ".param[" + std::to_string(i) + "]";
      if (p[i]["from"]) {
        check_keys(p[i], {"from"}, pw);
        w.param_files.push_back(str(p[i]["from"], c, pw + ".from"));
      } else {
        check_keys(p[i], {"name", "value"}, pw);
        if (!p[i]["name"] || !p[i]["value"]) throw LaunchError(pw + ": needs 'from', or 'name' and 'value'");
        w.params.emplace_back(str(p[i]["name"], c, pw + ".name"), value_text(p[i]["value"], c, pw + ".value"));
      }
    }
  }
  if (const auto r = n["remap"]) {
    if (!r.IsSequence()) throw LaunchError(where + ".remap: must be a list");
    for (std::size_t i = 0; i < r.size(); ++i) {
      const std::string rw = where + ".remap[" + std::to_string(i) + "]";
      check_keys(r[i], {"from", "to"}, rw);
      if (!r[i]["from"] || !r[i]["to"]) throw LaunchError(rw + ": needs 'from' and 'to'");
      w.remaps.emplace_back(str(r[i]["from"], c, rw + ".from"), str(r[i]["to"], c, rw + ".to"));
    }
  }
  return w;
}

std::vector<std::string> ros_args(const Wiring& w) {
  std::vector<std::string> a{"--ros-args"};
  if (!w.name.empty()) {
    a.push_back("-r");
    a.push_back("__node:=" + w.name);
  }
  if (!w.ns.empty()) {
    a.push_back("-r");
    a.push_back("__ns:=" + w.ns);
  }
  for (const auto& f : w.param_files) {
    a.push_back("--params-file");
    a.push_back(f);
  }
  for (const auto& [k, v] : w.params) {
    a.push_back("-p");
    a.push_back(k + ":=" + v);
  }
  for (const auto& [f, t] : w.remaps) {
    a.push_back("-r");
    a.push_back(f + ":=" + t);
  }
  return a;
}

std::string executable(const YAML::Node& n, const Ctx& c, const std::string& where) {
  if (!n["pkg"] || !n["exec"]) throw LaunchError(where + ": 'pkg' and 'exec' are required");
  const std::string pkg = str(n["pkg"], c, where + ".pkg");
  if (pkg != "mpar") throw LaunchError(where + ": package '" + pkg + "' is unknown (only 'mpar')");
  return c.env->bin_dir + "/" + str(n["exec"], c, where + ".exec");
}

void read_respawn(const YAML::Node& n, const Ctx& c, const std::string& where, ProcessSpec& p) {
  if (n["respawn"]) {
    const std::string v = str(n["respawn"], c, where + ".respawn");
    if (v != "true" && v != "false") throw LaunchError(where + ".respawn: must be true or false, got '" + v + "'");
    p.respawn = v == "true";
  }
  if (n["respawn_delay"]) p.respawn_delay_s = std::stod(str(n["respawn_delay"], c, where + ".respawn_delay"));
  if (n["on_exit"]) {
    const std::string v = str(n["on_exit"], c, where + ".on_exit");
    if (v != "shutdown") throw LaunchError(where + ".on_exit: only 'shutdown' is supported, got '" + v + "'");
    p.shutdown_on_exit = true;
  }
}

// Quotes a string for the container spec file.
std::string q(const std::string& s) {
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("''") : std::string(1, ch);
  return out + "'";
}

}  // namespace

LaunchPlan load_launch_file(const std::string& path, const std::map<std::string, std::string>& cli_args,
                            const LaunchEnvironment& env) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw LaunchError(path + ": cannot open launch file");
  } catch (const YAML::Exception& e) {
    throw LaunchError(path + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  if (!root.IsMap() || !root["launch"] || !root["launch"].IsSequence()) {
    throw LaunchError(path + ": top level must be 'launch: [ ... ]'");
  }
  Ctx c{path, path.find('/') == std::string::npos ? "." : path.substr(0, path.rfind('/')), &env, {}};
  LaunchPlan plan;
  std::set<std::string> declared;
  const YAML::Node list = root["launch"];
  int containers = 0;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node e = list[i];
    const std::string where = path + ": launch[" + std::to_string(i) + "]";
    if (!e.IsMap() || e.size() != 1)
      throw LaunchError(where + ": each entry is a map with one key (arg, node, node_container)");
    const std::string kind = e.begin()->first.as<std::string>();
    const YAML::Node n = e.begin()->second;
    const std::string w = where + "." + kind;
    if (kind == "arg") {
      check_keys(n, {"name", "default", "description"}, w);
      if (!n["name"]) throw LaunchError(w + ": 'name' is required");
      const std::string name = n["name"].as<std::string>();
      declared.insert(name);
      auto it = cli_args.find(name);
      if (it != cli_args.end()) {
        c.vars[name] = it->second;
      } else if (n["default"]) {
        c.vars[name] = str(n["default"], c, w + ".default");
      } else {
        throw LaunchError(path + ": launch argument '" + name + "' is required (give " + name + ":=value)");
      }
    } else if (kind == "node") {
      check_keys(n,
                 {"pkg", "exec", "name", "namespace", "param", "remap", "respawn", "respawn_delay", "on_exit", "output",
                  "args"},
                 w);
      ProcessSpec p;
      p.argv.push_back(executable(n, c, w));
      if (n["args"]) {
        std::string extra = str(n["args"], c, w + ".args");
        std::size_t s = 0;
        while (s < extra.size()) {
          const auto sp = extra.find(' ', s);
          const std::string tok = extra.substr(s, sp - s);
          if (!tok.empty()) p.argv.push_back(tok);
          if (sp == std::string::npos) break;
          s = sp + 1;
        }
      }
      const Wiring wiring = read_wiring(n, c, w);
      for (auto& a : ros_args(wiring)) p.argv.push_back(a);
      p.label = wiring.name.empty() ? n["exec"].as<std::string>() : wiring.name;
      p.parameter_source = w;
      read_respawn(n, c, w, p);
      plan.processes.push_back(std::move(p));
    } else if (kind == "node_container") {
      check_keys(n,
                 {"pkg", "exec", "name", "namespace", "composable_node", "respawn", "respawn_delay", "on_exit",
                  "output", "threads"},
                 w);
      ProcessSpec p;
      p.argv.push_back(executable(n, c, w));
      const Wiring wiring = read_wiring(n, c, w);
      p.label = wiring.name.empty() ? "container" + std::to_string(containers) : wiring.name;
      p.parameter_source = w;
      p.spec_path = env.scratch_dir + "/" + p.label + "_" + std::to_string(containers++) + ".components.yaml";
      p.argv.push_back("--components");
      p.argv.push_back(p.spec_path);
      if (n["threads"]) {
        p.argv.push_back("--threads");
        p.argv.push_back(str(n["threads"], c, w + ".threads"));
      }
      for (auto& a : ros_args(wiring)) p.argv.push_back(a);
      read_respawn(n, c, w, p);
      const YAML::Node comps = n["composable_node"];
      if (!comps || !comps.IsSequence() || comps.size() == 0)
        throw LaunchError(w + ": 'composable_node' must be a non-empty list");
      std::string spec = "components:\n";
      for (std::size_t k = 0; k < comps.size(); ++k) {
        const std::string cw = w + ".composable_node[" + std::to_string(k) + "]";
        check_keys(comps[k], {"pkg", "plugin", "name", "namespace", "param", "remap", "extra_arg"}, cw);
        if (!comps[k]["plugin"]) throw LaunchError(cw + ": 'plugin' is required");
        Wiring cwr = read_wiring(comps[k], c, cw);
        if (cwr.ns.empty()) cwr.ns = wiring.ns;
        spec += "  - plugin: " + q(str(comps[k]["plugin"], c, cw + ".plugin")) + "\n";
        if (!cwr.name.empty()) spec += "    name: " + q(cwr.name) + "\n";
        if (!cwr.ns.empty()) spec += "    namespace: " + q(cwr.ns) + "\n";
        spec += "    parameter_files: [";
        for (std::size_t f = 0; f < cwr.param_files.size(); ++f) spec += (f ? ", " : "") + q(cwr.param_files[f]);
        spec += "]\n    parameters: {";
        for (std::size_t f = 0; f < cwr.params.size(); ++f)
          spec += (f ? ", " : "") + q(cwr.params[f].first) + ": " + q(cwr.params[f].second);
        spec += "}\n    remaps: {";
        for (std::size_t f = 0; f < cwr.remaps.size(); ++f)
          spec += (f ? ", " : "") + q(cwr.remaps[f].first) + ": " + q(cwr.remaps[f].second);
        spec += "}\n";
      }
      p.spec_content = spec;
      plan.processes.push_back(std::move(p));
    } else {
      throw LaunchError(where + ": unknown entry '" + kind + "' (known: arg, node, node_container)");
    }
  }
  for (const auto& [k, v] : cli_args) {
    if (!declared.count(k)) {
      std::string list;
      for (const auto& d : declared) list += (list.empty() ? "" : ", ") + d;
      throw LaunchError(path + ": argument '" + k + "' is not declared (declared: " + (list.empty() ? "none" : list) +
                        ")");
    }
  }
  plan.args = c.vars;
  if (plan.processes.empty()) throw LaunchError(path + ": nothing to launch (no node or node_container)");
  return plan;
}

}  // namespace mpar::launch
