// SPDX-License-Identifier: Apache-2.0
#pragma once

// One table per settings struct: each parameter's name, member, unit, range or choices, one-line
// doc and whether it may change while the component runs. The struct's member initialisers are the
// only defaults; the table is the only place a rule is written. From it come the node's parameter
// declarations (components/node_common/settings_parameters.hpp), the struct's validate(), and the
// parameter table in the component README (markdown_table(), checked by each component's tests).
// Middleware-free: a core includes this.

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace mpar::params {

/// The value types a parameter can have; the alternatives and their order are those of ROS 2
/// parameters (and of rt::ParameterValue), integers are 64-bit.
using Value = std::variant<bool, std::int64_t, double, std::string, std::vector<bool>, std::vector<std::int64_t>,
                           std::vector<double>, std::vector<std::string>>;

/// "bool", "integer", "double", "string", "bool array", "integer array", ...
std::string type_name(const Value& v);
/// The value as it would be written in a YAML parameter file.
std::string to_string(const Value& v);

/// Whether a running component applies a new value.
enum class Change {
  at_start,  ///< read at construction only: a run-time set is refused (read-only)
  live,      ///< a run-time set takes effect on the next frame or period
};

/// Everything about a parameter but how to reach it in the struct.
struct Rule {
  std::string name;
  std::string unit;                  ///< "m", "px", "s", "deg", "Hz", ... ; empty for counts, flags and names
  std::string doc;                   ///< one line: what the setting trades
  std::optional<double> min;         ///< inclusive, applies to numbers and to every element of number lists
  std::optional<double> max;         ///< inclusive
  bool min_exclusive = false;        ///< min is a strict bound (a value must be > min)
  std::vector<std::string> choices;  ///< allowed strings; empty = any
  Change change = Change::at_start;
};

/// Every way `v` breaks `rule`, each as "<name> = <value>: <rule>" (NaN, range, choices).
std::vector<std::string> rule_violations(const Rule& rule, const Value& v);

/// One parameter of settings struct S.
template <class S>
struct Field : Rule {
  std::function<Value(const S&)> get;
  /// Stores a value of get()'s type; throws std::invalid_argument if it cannot be represented
  /// (e.g. a list of the wrong length, an integer outside the member's type).
  std::function<void(S&, const Value&)> set;

  /// Fluent rule setters: field("x", &S::x, "m", "doc").at_least(0).live().
  Field& range(double lo, double hi) {
    min = lo;
    max = hi;
    return *this;
  }
  Field& at_least(double lo) {
    min = lo;
    return *this;
  }
  Field& above(double lo) {
    min = lo;
    min_exclusive = true;
    return *this;
  }
  Field& at_most(double hi) {
    max = hi;
    return *this;
  }
  Field& one_of(std::vector<std::string> values) {
    choices = std::move(values);
    return *this;
  }
  Field& live() {
    change = Change::live;
    return *this;
  }
};

template <class S>
using Table = std::vector<Field<S>>;

namespace detail {

/// How a member type is stored as a parameter.
template <class T, class = void>
struct Storage;
template <>
struct Storage<bool> {
  using type = bool;
};
template <class T>
struct Storage<T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>>> {
  using type = std::int64_t;
};
template <class T>
struct Storage<T, std::enable_if_t<std::is_floating_point_v<T>>> {
  using type = double;
};
template <>
struct Storage<std::string> {
  using type = std::string;
};
template <class T>
struct Storage<std::vector<T>> {
  using type = std::vector<typename Storage<T>::type>;
};

[[noreturn]] void throw_not_representable(const std::string& what);

template <class T>
T from_storage(const typename Storage<T>::type& v) {
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    // Compared as long double: the bounds of uint64_t do not fit an int64_t.
    if (static_cast<long double>(v) < static_cast<long double>(std::numeric_limits<T>::min()) ||
        static_cast<long double>(v) > static_cast<long double>(std::numeric_limits<T>::max())) {
      throw_not_representable("integer " + std::to_string(v) + " does not fit the setting's type");
    }
    return static_cast<T>(v);
  } else if constexpr (std::is_floating_point_v<T> || std::is_same_v<T, bool> || std::is_same_v<T, std::string>) {
    return static_cast<T>(v);
  } else {
    T out;
    for (const auto& e : v) out.push_back(from_storage<typename T::value_type>(e));
    return out;
  }
}

template <class T>
typename Storage<T>::type to_storage(const T& v) {
  if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
    return static_cast<typename Storage<T>::type>(v);
  } else {
    typename Storage<T>::type out;
    for (const auto& e : v) out.push_back(to_storage(e));
    return out;
  }
}

template <class S, class T>
Field<S> make_field(std::string name, std::string unit, std::string doc, std::function<const T&(const S&)> read,
                    std::function<T&(S&)> write) {
  using Stored = typename Storage<T>::type;
  Field<S> f;
  f.name = std::move(name);
  f.unit = std::move(unit);
  f.doc = std::move(doc);
  if constexpr (std::is_unsigned_v<T> && !std::is_same_v<T, bool>) f.min = 0.0;
  f.get = [read](const S& s) { return Value(to_storage(read(s))); };
  f.set = [write](S& s, const Value& v) { write(s) = from_storage<T>(std::get<Stored>(v)); };
  return f;
}

}  // namespace detail

/// A parameter backed by member `m` of S.
template <class S, class T>
Field<S> field(std::string name, T S::*m, std::string unit, std::string doc) {
  return detail::make_field<S, T>(
      std::move(name), std::move(unit), std::move(doc), [m](const S& s) -> const T& { return s.*m; },
      [m](S& s) -> T& { return s.*m; });
}

/// A parameter backed by member `inner` of the nested struct `outer` of S
/// (e.g. field("tracking.huber_delta_m", &IcpSettings::tracking, &RegistrationSettings::huber_delta_m, ...)).
template <class S, class M, class T>
Field<S> field(std::string name, M S::*outer, T M::*inner, std::string unit, std::string doc) {
  return detail::make_field<S, T>(
      std::move(name), std::move(unit), std::move(doc),
      [outer, inner](const S& s) -> const T& { return (s.*outer).*inner; },
      [outer, inner](S& s) -> T& { return (s.*outer).*inner; });
}

/// An enum member exposed as a string parameter with the given names (the choices).
template <class S, class E>
Field<S> choice(std::string name, E S::*m, std::vector<std::pair<std::string, E>> names, std::string doc) {
  Field<S> f;
  f.name = std::move(name);
  f.doc = std::move(doc);
  for (const auto& n : names) f.choices.push_back(n.first);
  f.get = [m, names](const S& s) {
    for (const auto& n : names) {
      if (n.second == s.*m) return Value(n.first);
    }
    return Value(std::string("?"));
  };
  f.set = [m, names](S& s, const Value& v) {
    const auto& text = std::get<std::string>(v);
    for (const auto& n : names) {
      if (n.first == text) {
        s.*m = n.second;
        return;
      }
    }
    detail::throw_not_representable("\"" + text + "\" is not a known name");
  };
  return f;
}

/// A parameter with its own accessors, for values that are not one member (a column of a list
/// of structs, an enum inside a nested struct). `get` returns, and `set` receives, type T (a
/// storage type: bool, std::int64_t, double, std::string or a std::vector of those).
template <class S, class T>
Field<S> computed(std::string name, std::string unit, std::string doc, std::function<T(const S&)> get,
                  std::function<void(S&, const T&)> set) {
  Field<S> f;
  f.name = std::move(name);
  f.unit = std::move(unit);
  f.doc = std::move(doc);
  f.get = [get](const S& s) { return Value(get(s)); };
  f.set = [set](S& s, const Value& v) { set(s, std::get<T>(v)); };
  return f;
}

/// The rows of another struct's table as rows of S, for its nested member `outer`, each named
/// "<prefix>.<name>" with the inner row's unit, doc, rules and run-time change: a settings struct
/// that holds a component's settings struct reuses that table instead of restating it.
template <class S, class M>
Table<S> nested(const std::string& prefix, M S::*outer, const Table<M>& inner) {
  Table<S> out;
  for (const Field<M>& f : inner) {
    Field<S> g;
    static_cast<Rule&>(g) = static_cast<const Rule&>(f);
    g.name = prefix + "." + f.name;
    g.get = [outer, get = f.get](const S& s) { return get(s.*outer); };
    g.set = [outer, set = f.set](S& s, const Value& v) { set(s.*outer, v); };
    out.push_back(std::move(g));
  }
  return out;
}

/// Every rule of `table` that `s` breaks, each prefixed with `prefix` (e.g. "tracking.").
template <class S>
std::vector<std::string> violations(const Table<S>& table, const S& s, const std::string& prefix = "") {
  std::vector<std::string> out;
  for (const auto& f : table) {
    for (auto& v : rule_violations(f, f.get(s))) out.push_back(prefix + v);
  }
  return out;
}

/// Throws one std::invalid_argument listing every violation, one per line, after `source` (a file
/// or a node) — or does nothing when there are none.
void throw_if_any(const std::string& source, const std::vector<std::string>& violations);

/// The lookup a run-time set needs: the field named `name`, or null.
template <class S>
const Field<S>* find(const Table<S>& table, const std::string& name) {
  for (const auto& f : table) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

/// One row of a generated parameter table.
struct Row {
  Rule rule;
  Value default_value;
};

/// The markdown table of a component README: name, type, default, unit, rule, change, doc.
std::string markdown_table(const std::vector<Row>& rows);

template <class S>
std::string markdown_table(const Table<S>& table, const S& defaults = S{}) {
  std::vector<Row> rows;
  for (const auto& f : table) rows.push_back(Row{f, f.get(defaults)});
  return markdown_table(rows);
}

/// The text between `<!-- parameters:<id> begin -->` and `<!-- parameters:<id> end -->` in a
/// README, or nullopt if the markers are missing.
std::optional<std::string> readme_block(const std::string& readme, const std::string& id);
/// `readme` with that block replaced by `content`; throws std::invalid_argument without markers.
std::string replace_readme_block(const std::string& readme, const std::string& id, const std::string& content);

}  // namespace mpar::params
