// SPDX-License-Identifier: Apache-2.0
#include "mpar/params/param_table.hpp"

#include <cmath>
#include <sstream>

namespace mpar::params {

namespace {

std::string number_text(double x) {
  std::ostringstream s;
  s.precision(15);
  s << x;
  std::string t = s.str();
  return t;
}

template <class T>
std::string scalar_text(const T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_same_v<T, std::string>) {
    return "\"" + v + "\"";
  } else if constexpr (std::is_same_v<T, double>) {
    // A double is written so that YAML reads it back as a double (1.0, not 1).
    std::string t = number_text(v);
    if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
    return t;
  } else {
    return std::to_string(v);
  }
}

std::vector<double> numbers(const Value& v) {
  std::vector<double> out;
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::int64_t> || std::is_same_v<T, double>) {
          out.push_back(static_cast<double>(x));
        } else if constexpr (std::is_same_v<T, std::vector<std::int64_t>> || std::is_same_v<T, std::vector<double>>) {
          for (auto e : x) out.push_back(static_cast<double>(e));
        }
      },
      v);
  return out;
}

std::vector<std::string> strings(const Value& v) {
  if (auto s = std::get_if<std::string>(&v)) return {*s};
  if (auto l = std::get_if<std::vector<std::string>>(&v)) return *l;
  return {};
}

std::string rule_text(const Rule& r) {
  if (!r.choices.empty()) {
    std::string t;
    for (const auto& c : r.choices) t += (t.empty() ? "" : " \\| ") + ("`" + c + "`");
    return t;
  }
  const std::string unit = r.unit.empty() ? "" : " " + r.unit;
  if (r.min && r.max) {
    return (r.min_exclusive ? "(" : "[") + number_text(*r.min) + ", " + number_text(*r.max) + "]" + unit;
  }
  if (r.min) return (r.min_exclusive ? "> " : "≥ ") + number_text(*r.min) + unit;
  if (r.max) return "≤ " + number_text(*r.max) + unit;
  return "";
}

}  // namespace

std::string type_name(const Value& v) {
  static const char* const kNames[] = {"bool",       "integer",       "double",       "string",
                                       "bool array", "integer array", "double array", "string array"};
  return kNames[v.index()];
}

std::string to_string(const Value& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::vector<bool>>) {
          std::string t;
          for (bool e : x) t += (t.empty() ? "" : ", ") + scalar_text(static_cast<bool>(e));
          return "[" + t + "]";
        } else if constexpr (std::is_same_v<T, std::vector<std::int64_t>> || std::is_same_v<T, std::vector<double>> ||
                             std::is_same_v<T, std::vector<std::string>>) {
          std::string t;
          for (const auto& e : x) t += (t.empty() ? "" : ", ") + scalar_text(e);
          return "[" + t + "]";
        } else {
          return scalar_text(x);
        }
      },
      v);
}

std::vector<std::string> rule_violations(const Rule& r, const Value& v) {
  std::vector<std::string> out;
  const std::string head = r.name + " = " + to_string(v) + ": ";
  for (double x : numbers(v)) {
    if (std::isnan(x)) {
      out.push_back(head + "must be a number, not NaN");
      break;
    }
    const bool below = r.min && (r.min_exclusive ? x <= *r.min : x < *r.min);
    const bool above = r.max && x > *r.max;
    if (below || above) {
      out.push_back(head + "must be " + rule_text(r));
      break;
    }
  }
  if (!r.choices.empty()) {
    for (const auto& s : strings(v)) {
      bool known = false;
      for (const auto& c : r.choices) known = known || c == s;
      if (!known) {
        std::string list;
        for (const auto& c : r.choices) list += (list.empty() ? "" : ", ") + c;
        out.push_back(head + "must be one of " + list);
        break;
      }
    }
  }
  return out;
}

void throw_if_any(const std::string& source, const std::vector<std::string>& violations) {
  if (violations.empty()) return;
  std::string text = source.empty() ? "invalid settings:" : source + ": invalid settings:";
  for (const auto& v : violations) text += "\n  " + v;
  throw std::invalid_argument(text);
}

namespace detail {
void throw_not_representable(const std::string& what) { throw std::invalid_argument(what); }
}  // namespace detail

std::string markdown_table(const std::vector<Row>& rows) {
  std::string t = "| Parameter | Type | Default | Unit | Allowed | Run-time change | Description |\n";
  t += "|---|---|---|---|---|---|---|\n";
  for (const auto& row : rows) {
    const Rule& r = row.rule;
    std::string doc = r.doc;
    for (std::size_t p = doc.find('|'); p != std::string::npos; p = doc.find('|', p + 2)) doc.replace(p, 1, "\\|");
    t += "| `" + r.name + "` | " + type_name(row.default_value) + " | `" + to_string(row.default_value) + "` | " +
         r.unit + " | " + rule_text(r) + " | " + (r.change == Change::live ? "live" : "restart") + " | " + doc + " |\n";
  }
  return t;
}

namespace {
std::string begin_marker(const std::string& id) { return "<!-- parameters:" + id + " begin -->\n"; }
std::string end_marker(const std::string& id) { return "<!-- parameters:" + id + " end -->"; }
}  // namespace

std::optional<std::string> readme_block(const std::string& readme, const std::string& id) {
  const auto b = readme.find(begin_marker(id));
  if (b == std::string::npos) return std::nullopt;
  const auto start = b + begin_marker(id).size();
  const auto e = readme.find(end_marker(id), start);
  if (e == std::string::npos) return std::nullopt;
  return readme.substr(start, e - start);
}

std::string replace_readme_block(const std::string& readme, const std::string& id, const std::string& content) {
  const auto b = readme.find(begin_marker(id));
  const auto start = b == std::string::npos ? b : b + begin_marker(id).size();
  const auto e = b == std::string::npos ? b : readme.find(end_marker(id), start);
  if (e == std::string::npos) {
    throw std::invalid_argument("README has no block '" + begin_marker(id).substr(0, begin_marker(id).size() - 1) +
                                " ... " + end_marker(id) + "'");
  }
  return readme.substr(0, start) + content + readme.substr(e);
}

}  // namespace mpar::params
