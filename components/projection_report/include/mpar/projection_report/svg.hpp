// SPDX-License-Identifier: Apache-2.0
#pragma once

// A small SVG writer and a linear axis scale: enough for the report's box plots and scatters,
// with every shown number carried as a data attribute.

#include <string>
#include <utility>
#include <vector>

namespace mpar::projection_report {

/// Attribute list, written in order.
using Attributes = std::vector<std::pair<std::string, std::string>>;

/// Escapes &, <, >, " and ' for XML text and attribute values.
std::string xml_escape(const std::string& text);
/// A pixel coordinate: two decimals.
std::string px(double v);
/// A data value: up to 9 significant digits (round-trips the figures a test compares).
std::string num(double v);

/// Builds one SVG document element by element; elements opened with open() are closed by close().
class SvgWriter {
 public:
  SvgWriter(double width_px, double height_px, const Attributes& root_attributes = {});
  void open(const std::string& tag, const Attributes& attributes = {});
  void close();
  void element(const std::string& tag, const Attributes& attributes);
  /// <text> with escaped content.
  void text(double x_px, double y_px, const std::string& content, const Attributes& attributes = {});
  /// The document; closes whatever is still open.
  std::string str();

 private:
  std::string out_;
  std::vector<std::string> open_;
};

/// A linear map between a value range and a pixel range (pixels may run backwards, as y does).
class LinearAxis {
 public:
  LinearAxis(double value_lo, double value_hi, double px_lo, double px_hi);
  double to_px(double value) const;
  double to_value(double pixel) const;
  double value_lo() const { return value_lo_; }
  double value_hi() const { return value_hi_; }
  double px_lo() const { return px_lo_; }
  double px_hi() const { return px_hi_; }

 private:
  double value_lo_, value_hi_, px_lo_, px_hi_;
};

/// "Nice" tick values (1, 2, 5 x 10^k steps) covering [lo, hi], about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
/// [lo, hi] widened to the nice tick step around them (lo < hi even for a single value).
std::pair<double, double> nice_range(double lo, double hi, int target = 6);

}  // namespace mpar::projection_report
