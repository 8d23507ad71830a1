// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_report/check_csv.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace mpar::projection_report {

const char* const kCheckCsvHeader =
    "run,check,stamp_ns,surface,mapping,distance_m,angle_deg,mark,kind,planned_x_m,planned_y_m,outcome,reason,"
    "measured_x_m,measured_y_m,error_x_mm,error_y_mm,error_mm,truth_error_x_mm,truth_error_y_mm,truth_error_mm,"
    "correction_state,corrections_applied";

namespace {

// Column indices, in header order.
enum Col : std::size_t {
  c_run,
  c_check,
  c_stamp,
  c_surface,
  c_mapping,
  c_distance,
  c_angle,
  c_mark,
  c_kind,
  c_px,
  c_py,
  c_outcome,
  c_reason,
  c_mx,
  c_my,
  c_ex,
  c_ey,
  c_e,
  c_tx,
  c_ty,
  c_t,
  c_state,
  c_applied
};

const std::array<const char*, kCheckCsvColumns> kNames = {"run",
                                                          "check",
                                                          "stamp_ns",
                                                          "surface",
                                                          "mapping",
                                                          "distance_m",
                                                          "angle_deg",
                                                          "mark",
                                                          "kind",
                                                          "planned_x_m",
                                                          "planned_y_m",
                                                          "outcome",
                                                          "reason",
                                                          "measured_x_m",
                                                          "measured_y_m",
                                                          "error_x_mm",
                                                          "error_y_mm",
                                                          "error_mm",
                                                          "truth_error_x_mm",
                                                          "truth_error_y_mm",
                                                          "truth_error_mm",
                                                          "correction_state",
                                                          "corrections_applied"};

constexpr Code kCodes[] = {Code::ok,
                           Code::degraded,
                           Code::invalid_input,
                           Code::insufficient_data,
                           Code::not_initialised,
                           Code::not_converged,
                           Code::diverged,
                           Code::degenerate,
                           Code::quality_gate,
                           Code::stale,
                           Code::not_calibrated,
                           Code::internal_error};

// One record split into fields; `end` is the offset after its line end.
struct Record {
  std::vector<std::string> fields;
  std::size_t lines = 1;  // physical lines the record spans (quoted newlines)
};

class Splitter {
 public:
  Splitter(const std::string& text, const std::string& source) : text_(text), source_(source) {}
  bool done() const { return pos_ >= text_.size(); }
  std::size_t line() const { return line_; }

  // Splits the record starting at pos_; advances past its line end.
  Record next() {
    Record r;
    const std::size_t start_line = line_;
    std::string field;
    bool quoted = false;
    bool after_quote = false;  // a quoted field has been closed: only a separator may follow
    bool field_start = true;
    while (true) {
      if (pos_ >= text_.size()) {
        if (quoted)
          fail(start_line, CsvRule::unterminated_quote, "a quoted field is not closed before the end of the file");
        r.fields.push_back(field);
        break;
      }
      const char c = text_[pos_];
      if (quoted) {
        ++pos_;
        if (c == '"') {
          if (pos_ < text_.size() && text_[pos_] == '"') {
            field += '"';
            ++pos_;
          } else {
            quoted = false;
            after_quote = true;
          }
        } else {
          if (c == '\n') {
            ++line_;
            ++r.lines;
          }
          field += c;
        }
        continue;
      }
      if (c == ',') {
        r.fields.push_back(field);
        field.clear();
        after_quote = false;
        field_start = true;
        ++pos_;
        continue;
      }
      if (c == '\n' || (c == '\r' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n')) {
        pos_ += c == '\r' ? 2 : 1;
        ++line_;
        r.fields.push_back(field);
        break;
      }
      if (after_quote) {
        fail(start_line, CsvRule::bad_quote,
             "text after the closing quote of field " + std::to_string(r.fields.size() + 1));
      }
      if (c == '"') {
        if (!field_start) {
          fail(start_line, CsvRule::bad_quote, "a quote inside unquoted field " + std::to_string(r.fields.size() + 1));
        }
        quoted = true;
        field_start = false;
        ++pos_;
        continue;
      }
      field += c;
      field_start = false;
      ++pos_;
    }
    return r;
  }

  [[noreturn]] void fail(std::size_t line, CsvRule rule, const std::string& detail) const {
    throw CsvError(source_, line, rule, detail);
  }

 private:
  const std::string& text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

class RowParser {
 public:
  RowParser(const std::vector<std::string>& f, const std::string& source, std::size_t line)
      : f_(f), source_(source), line_(line) {}

  [[noreturn]] void fail(CsvRule rule, const std::string& detail) const {
    throw CsvError(source_, line_, rule, detail);
  }

  const std::string& required(Col c) const {
    if (f_[c].empty()) fail(CsvRule::empty_required, std::string(kNames[c]) + " is empty");
    return f_[c];
  }

  double number(Col c) const {
    const std::string& s = required(c);
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v) ||
        std::isspace(static_cast<unsigned char>(s[0]))) {
      fail(CsvRule::not_a_number, std::string(kNames[c]) + " = \"" + s + "\" is not a finite number");
    }
    return v;
  }

  std::optional<double> optional_number(Col c) const {
    if (f_[c].empty()) return std::nullopt;
    return number(c);
  }

  std::int64_t integer(Col c, bool non_negative) const {
    const std::string& s = required(c);
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (end != s.c_str() + s.size() || errno == ERANGE || std::isspace(static_cast<unsigned char>(s[0])) ||
        (non_negative && v < 0)) {
      fail(CsvRule::not_a_number, std::string(kNames[c]) + " = \"" + s + "\" is not " +
                                      (non_negative ? "a non-negative integer" : "an integer"));
    }
    return static_cast<std::int64_t>(v);
  }

  const std::string& one_of(Col c, std::initializer_list<const char*> names) const {
    const std::string& s = required(c);
    std::string list;
    for (const char* n : names) {
      if (s == n) return s;
      list += list.empty() ? n : std::string(", ") + n;
    }
    fail(CsvRule::unknown_value, std::string(kNames[c]) + " = \"" + s + "\" is not one of " + list);
  }

  Code code() const {
    const std::string& s = required(c_outcome);
    for (const Code k : kCodes) {
      if (s == code_name(k)) return k;
    }
    fail(CsvRule::unknown_value, "outcome = \"" + s + "\" is not an mpar::Code name");
  }

 private:
  const std::vector<std::string>& f_;
  const std::string& source_;
  std::size_t line_;
};

CheckRow parse_row(const std::vector<std::string>& f, const std::string& source, std::size_t line) {
  const RowParser p(f, source, line);
  CheckRow r;
  r.source = source;
  r.line = line;
  r.run = p.required(c_run);
  r.check = p.integer(c_check, true);
  r.stamp_ns = p.integer(c_stamp, false);
  r.surface = p.required(c_surface);
  r.mapping = p.one_of(c_mapping, {"homography", "ray_cast"});
  r.distance_m = p.optional_number(c_distance);
  r.angle_deg = p.optional_number(c_angle);
  r.mark = p.integer(c_mark, true);
  r.kind = p.one_of(c_kind, {"dot", "tag_corner"});
  r.planned_x_m = p.number(c_px);
  r.planned_y_m = p.number(c_py);
  r.outcome.code = p.code();
  r.outcome.detail = f[c_reason];
  r.measured_x_m = p.optional_number(c_mx);
  r.measured_y_m = p.optional_number(c_my);
  r.error_x_mm = p.optional_number(c_ex);
  r.error_y_mm = p.optional_number(c_ey);
  r.error_mm = p.optional_number(c_e);
  r.truth_error_x_mm = p.optional_number(c_tx);
  r.truth_error_y_mm = p.optional_number(c_ty);
  r.truth_error_mm = p.optional_number(c_t);
  r.correction_state = p.one_of(c_state, {"off", "collecting", "verifying", "accepted", "rolled_back"});
  r.corrections_applied = p.integer(c_applied, true);

  if (r.outcome.ok() && !r.outcome.detail.empty()) {
    p.fail(CsvRule::inconsistent, "reason must be empty when outcome is ok");
  }
  const int measured = r.measured_x_m.has_value() + r.measured_y_m.has_value() + r.error_x_mm.has_value() +
                       r.error_y_mm.has_value() + r.error_mm.has_value();
  if (r.usable() && measured != 5) {
    p.fail(CsvRule::inconsistent, std::string("outcome ") + code_name(r.outcome.code) +
                                      " is usable: measured_x_m .. error_mm must all be present");
  }
  if (!r.usable() && measured != 0) {
    // A missing mark carries no error: a number here would be counted (as the zero it often is).
    p.fail(CsvRule::inconsistent, std::string("outcome ") + code_name(r.outcome.code) +
                                      " is not usable: measured_x_m .. error_mm must all be empty");
  }
  const int truth = r.truth_error_x_mm.has_value() + r.truth_error_y_mm.has_value() + r.truth_error_mm.has_value();
  if (truth != 0 && truth != 3) {
    p.fail(CsvRule::inconsistent,
           "truth_error_x_mm, truth_error_y_mm, truth_error_mm must be all present or all empty");
  }
  return r;
}

}  // namespace

const char* rule_name(CsvRule rule) {
  switch (rule) {
    case CsvRule::cannot_open: return "cannot_open";
    case CsvRule::no_header: return "no_header";
    case CsvRule::bad_header: return "bad_header";
    case CsvRule::column_count: return "column_count";
    case CsvRule::bad_quote: return "bad_quote";
    case CsvRule::unterminated_quote: return "unterminated_quote";
    case CsvRule::empty_line: return "empty_line";
    case CsvRule::not_a_number: return "not_a_number";
    case CsvRule::empty_required: return "empty_required";
    case CsvRule::unknown_value: return "unknown_value";
    case CsvRule::inconsistent: return "inconsistent";
  }
  return "unknown";
}

CsvError::CsvError(std::string source, std::size_t line, CsvRule rule, const std::string& detail)
    : std::runtime_error(source + ":" + std::to_string(line) + ": " + rule_name(rule) + ": " + detail),
      source_(std::move(source)),
      line_(line),
      rule_(rule) {}

std::vector<CheckRow> parse_check_csv(const std::string& text, const std::string& source) {
  if (text.empty()) throw CsvError(source, 1, CsvRule::no_header, "the file is empty (expected the header line)");
  Splitter split(text, source);
  // The header is compared as a line, before any quote handling: it must be the exact text.
  const std::size_t eol = text.find('\n');
  std::string header = text.substr(0, eol);
  if (!header.empty() && header.back() == '\r') header.pop_back();
  if (header != kCheckCsvHeader) {
    std::string detail = "the first line must be exactly the check CSV header (23 columns: run,check,...)";
    const Record got = Splitter(header, source).next();
    for (std::size_t i = 0; i < kCheckCsvColumns; ++i) {
      const std::string have = i < got.fields.size() ? got.fields[i] : std::string("<none>");
      if (have != kNames[i]) {
        detail += "; column " + std::to_string(i + 1) + " is \"" + have + "\", expected \"" + kNames[i] + "\"";
        break;
      }
    }
    if (got.fields.size() > kCheckCsvColumns) detail += "; it has " + std::to_string(got.fields.size()) + " columns";
    throw CsvError(source, 1, CsvRule::bad_header, detail);
  }
  split.next();  // the header
  std::vector<CheckRow> rows;
  rows.reserve(text.size() / 120);
  while (!split.done()) {
    const std::size_t line = split.line();
    const Record rec = split.next();
    if (rec.fields.size() == 1 && (rec.fields[0].empty() || rec.fields[0] == "\r")) {
      throw CsvError(source, line, CsvRule::empty_line, "a blank line between rows");
    }
    if (rec.fields.size() != kCheckCsvColumns) {
      throw CsvError(source, line, CsvRule::column_count,
                     std::to_string(rec.fields.size()) + " fields, the header has " + std::to_string(kCheckCsvColumns));
    }
    rows.push_back(parse_row(rec.fields, source, line));
  }
  return rows;
}

std::vector<CheckRow> read_check_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CsvError(path, 0, CsvRule::cannot_open, "cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw CsvError(path, 0, CsvRule::cannot_open, "read error");
  return parse_check_csv(ss.str(), path);
}

std::vector<CheckRow> read_check_csvs(const std::vector<std::string>& paths) {
  std::vector<CheckRow> all;
  for (const auto& p : paths) {
    auto rows = read_check_csv(p);
    all.insert(all.end(), std::make_move_iterator(rows.begin()), std::make_move_iterator(rows.end()));
  }
  return all;
}

std::string csv_quote(const std::string& cell) {
  if (cell.find_first_of(",\"\r\n") == std::string::npos) return cell;
  std::string out = "\"";
  for (const char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace mpar::projection_report
