// SPDX-License-Identifier: Apache-2.0
// Machine-readable benchmark output: every bench fills one JsonReport (settings, tables, targets)
// and writes it with `--json FILE`; tests/benchmarks/run_all.py turns the files into BENCHMARK.md.
// Header-only and free of the runtime, so core-only benches can use it.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace mpar::bench {

/// Quotes and escapes `s` as a JSON string.
inline std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

/// One JSON scalar: a number, a string, a bool, or null (a NaN or infinite number: "not measured").
class Cell {
 public:
  template <typename T, std::enable_if_t<std::is_floating_point_v<T>, int> = 0>
  Cell(T v) {  // NOLINT: implicit on purpose, rows are written as {name, 1.5, 3}
    if (!std::isfinite(static_cast<double>(v))) {
      json_ = "null";
      return;
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", static_cast<double>(v));  // 6 digits: more than any bench resolves
    json_ = buf;
  }
  template <typename T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  Cell(T v) : json_(std::to_string(v)) {}                // NOLINT
  Cell(bool v) : json_(v ? "true" : "false") {}          // NOLINT
  Cell(const char* s) : json_(json_string(s)) {}         // NOLINT
  Cell(const std::string& s) : json_(json_string(s)) {}  // NOLINT

  /// The serialised value.
  const std::string& json() const { return json_; }

 private:
  std::string json_;
};

/// A table of one bench: column names (with their units) and rows of cells.
class Table {
 public:
  Table(std::string title, std::vector<std::string> columns) : title_(std::move(title)), columns_(std::move(columns)) {}

  /// Appends a row; a row whose length differs from the columns' is a programming error of the
  /// bench and aborts with the table's name, so a malformed file is never written.
  Table& row(std::vector<Cell> cells) {
    if (cells.size() != columns_.size()) {
      std::fprintf(stderr, "bench table \"%s\": row of %zu cells for %zu columns\n", title_.c_str(), cells.size(),
                   columns_.size());
      std::abort();
    }
    rows_.push_back(std::move(cells));
    return *this;
  }

  std::string to_json() const {
    std::string out = "{\"title\": " + json_string(title_) + ", \"columns\": [";
    for (std::size_t i = 0; i < columns_.size(); ++i) out += (i ? ", " : "") + json_string(columns_[i]);
    out += "], \"rows\": [";
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      out += r ? ",\n    [" : "\n    [";
      for (std::size_t c = 0; c < rows_[r].size(); ++c) out += (c ? ", " : "") + rows_[r][c].json();
      out += "]";
    }
    return out + "]}";
  }

 private:
  std::string title_;
  std::vector<std::string> columns_;
  std::vector<std::vector<Cell>> rows_;
};

/// The whole output of one bench run.
class JsonReport {
 public:
  /// `bench`: the executable's name; `description`: one line on what is measured.
  JsonReport(std::string bench, std::string description)
      : bench_(std::move(bench)), description_(std::move(description)) {}

  /// A parameter of this run (frames, rate, scene, ...), so the figures can be reproduced.
  void setting(const std::string& key, Cell value) { settings_.emplace_back(key, std::move(value)); }

  /// A new table; the reference stays valid for the report's lifetime.
  Table& table(std::string title, std::vector<std::string> columns) {
    tables_.emplace_back(std::move(title), std::move(columns));
    return tables_.back();
  }

  /// A target of the bench ("measured op limit", op one of "<=", ">=", "=="); returns whether it
  /// is met. A NaN measurement (nothing measured) does not meet any target.
  bool target(const std::string& name, double measured, const std::string& op, double limit, const std::string& unit) {
    bool met = false;
    if (op == "<=")
      met = measured <= limit;
    else if (op == ">=")
      met = measured >= limit;
    else if (op == "==")
      met = measured == limit;
    else {
      std::fprintf(stderr, "bench target \"%s\": unknown comparison \"%s\" (use <=, >= or ==)\n", name.c_str(),
                   op.c_str());
      std::abort();
    }
    targets_.push_back("{\"name\": " + json_string(name) + ", \"measured\": " + Cell(measured).json() +
                       ", \"op\": " + json_string(op) + ", \"limit\": " + Cell(limit).json() +
                       ", \"unit\": " + json_string(unit) + ", \"met\": " + (met ? "true" : "false") + "}");
    return met;
  }

  /// A free-text remark (e.g. frames lost and where).
  void note(const std::string& text) { notes_.push_back(text); }

  std::string to_json() const {
    std::string out = "{\n\"bench\": " + json_string(bench_) + ",\n\"description\": " + json_string(description_) +
                      ",\n\"settings\": {";
    for (std::size_t i = 0; i < settings_.size(); ++i)
      out += (i ? ", " : "") + json_string(settings_[i].first) + ": " + settings_[i].second.json();
    out += "},\n\"tables\": [";
    for (std::size_t i = 0; i < tables_.size(); ++i) out += (i ? ",\n  " : "\n  ") + tables_[i].to_json();
    out += "],\n\"targets\": [";
    for (std::size_t i = 0; i < targets_.size(); ++i) out += (i ? ",\n  " : "\n  ") + targets_[i];
    out += "],\n\"notes\": [";
    for (std::size_t i = 0; i < notes_.size(); ++i) out += (i ? ",\n  " : "\n  ") + json_string(notes_[i]);
    return out + "]\n}\n";
  }

  /// Writes the report to `path` ("" writes nothing); false, with the file named on stderr, when
  /// it cannot be written.
  bool write(const std::string& path) const {
    if (path.empty()) return true;
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) {
      std::fprintf(stderr, "%s: cannot write the JSON report %s: %s\n", bench_.c_str(), path.c_str(),
                   std::strerror(errno));
      return false;
    }
    const std::string text = to_json();
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    return std::fclose(f) == 0 && ok;
  }

 private:
  std::string bench_, description_;
  std::vector<std::pair<std::string, Cell>> settings_;
  std::deque<Table> tables_;  // deque: table() hands out references that must stay valid
  std::vector<std::string> targets_;
  std::vector<std::string> notes_;
};

/// Removes `--json FILE` from the arguments (wherever it is, so positional arguments keep their
/// places) and returns FILE, or "" when absent. `--json` without a file exits with code 2.
inline std::string take_json_flag(int& argc, char** argv) {
  std::string path;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s: --json needs a file name\n", argv[0]);
        std::exit(2);
      }
      path = argv[++i];
    } else {
      argv[out++] = argv[i];
    }
  }
  argc = out;
  argv[argc] = nullptr;
  return path;
}

}  // namespace mpar::bench
