// SPDX-License-Identifier: Apache-2.0
#pragma once

// The check CSV of issue 14 (one row per mark per check, written by the projection_check node):
// a strict reader. Anything that is not exactly the documented format is refused with the file,
// the line and the rule it broke, so a report is never drawn from a misread file.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <mpar/outcome/outcome.hpp>

namespace mpar::projection_report {

/// The header line, exactly (23 columns).
extern const char* const kCheckCsvHeader;
/// Its number of columns.
constexpr std::size_t kCheckCsvColumns = 23;

/// One mark of one check, as read. Measured and truth values are absent when the CSV cell is empty.
struct CheckRow {
  std::string run;
  std::int64_t check = 0;
  std::int64_t stamp_ns = 0;
  std::string surface;
  std::string mapping;  ///< "homography" or "ray_cast"
  /// From the tracked pose; absent when the writer had none (an empty cell): such a row is in
  /// its run's "all" and surface groups but in no distance or angle bin.
  std::optional<double> distance_m;
  std::optional<double> angle_deg;
  std::int64_t mark = 0;
  std::string kind;  ///< "dot" or "tag_corner"
  double planned_x_m = 0.0;
  double planned_y_m = 0.0;
  Outcome outcome;  ///< code from the "outcome" column, detail from "reason"
  std::optional<double> measured_x_m, measured_y_m;
  std::optional<double> error_x_mm, error_y_mm, error_mm;
  std::optional<double> truth_error_x_mm, truth_error_y_mm, truth_error_mm;
  std::string correction_state;  ///< "off", "collecting", "verifying", "accepted", "rolled_back"
  std::int64_t corrections_applied = 0;

  std::string source;    ///< file (or name given to parse_check_csv) the row came from
  std::size_t line = 0;  ///< 1-based line where the row starts

  /// The mark was measured (ok or degraded): the error columns are present.
  bool usable() const { return outcome.usable(); }
  /// The simulator's truth is present.
  bool has_truth() const { return truth_error_mm.has_value(); }
};

/// Which rule a refused CSV broke (stable: tests assert on it).
enum class CsvRule {
  cannot_open,         ///< the file cannot be read
  no_header,           ///< the file is empty
  bad_header,          ///< the first line is not kCheckCsvHeader exactly
  column_count,        ///< a row has another number of fields than the header
  bad_quote,           ///< a quote inside an unquoted field, or text after a closing quote
  unterminated_quote,  ///< a quoted field runs to the end of the file
  empty_line,          ///< a blank line between rows
  not_a_number,        ///< a numeric cell that is not a finite number (or not an integer where one is due)
  empty_required,      ///< a cell that must not be empty is
  unknown_value,       ///< a cell outside its set of names (outcome, kind, mapping, correction_state)
  inconsistent,        ///< cells that contradict each other (measured cells of a missing mark, ...)
};

/// "bad_header", "column_count", ... (the enumerator's name).
const char* rule_name(CsvRule rule);

/// A refused CSV: what() is "<source>:<line>: <rule name>: <detail>".
class CsvError : public std::runtime_error {
 public:
  CsvError(std::string source, std::size_t line, CsvRule rule, const std::string& detail);
  const std::string& source() const { return source_; }
  /// 1-based line (0 when the file could not be opened).
  std::size_t line() const { return line_; }
  CsvRule rule() const { return rule_; }

 private:
  std::string source_;
  std::size_t line_;
  CsvRule rule_;
};

/// Parses the text of one check CSV; `source` names it in errors and in CheckRow::source.
/// Throws CsvError on the first broken rule. CRLF line ends are accepted; the last line may lack one.
std::vector<CheckRow> parse_check_csv(const std::string& text, const std::string& source);

/// Reads and parses one file (CsvError cannot_open when it cannot be read).
std::vector<CheckRow> read_check_csv(const std::string& path);

/// Reads several files and concatenates their rows in the given order.
std::vector<CheckRow> read_check_csvs(const std::vector<std::string>& paths);

/// The one-cell CSV encoding the node uses: quoted with "" when the text holds a comma, quote, CR or LF.
std::string csv_quote(const std::string& cell);

}  // namespace mpar::projection_report
