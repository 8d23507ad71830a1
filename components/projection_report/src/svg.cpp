// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_report/svg.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mpar::projection_report {

std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v == 0.0 ? 0.0 : v);  // no "-0"
  return buf;
}

namespace {

std::string attributes(const Attributes& a) {
  std::string out;
  for (const auto& [k, v] : a) out += " " + k + "=\"" + xml_escape(v) + "\"";
  return out;
}

}  // namespace

SvgWriter::SvgWriter(double width_px, double height_px, const Attributes& root_attributes) {
  out_ = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  Attributes a = {{"xmlns", "http://www.w3.org/2000/svg"},
                  {"width", px(width_px)},
                  {"height", px(height_px)},
                  {"viewBox", "0 0 " + px(width_px) + " " + px(height_px)},
                  {"font-family", "DejaVu Sans, Arial, sans-serif"},
                  {"font-size", "12"}};
  a.insert(a.end(), root_attributes.begin(), root_attributes.end());
  out_ += "<svg" + attributes(a) + ">\n";
  open_.push_back("svg");
  element("rect", {{"x", "0"}, {"y", "0"}, {"width", px(width_px)}, {"height", px(height_px)}, {"fill", "white"}});
}

void SvgWriter::open(const std::string& tag, const Attributes& a) {
  out_ += "<" + tag + attributes(a) + ">\n";
  open_.push_back(tag);
}

void SvgWriter::close() {
  if (open_.empty()) throw std::logic_error("SvgWriter::close with nothing open");
  out_ += "</" + open_.back() + ">\n";
  open_.pop_back();
}

void SvgWriter::element(const std::string& tag, const Attributes& a) { out_ += "<" + tag + attributes(a) + "/>\n"; }

void SvgWriter::text(double x_px, double y_px, const std::string& content, const Attributes& a) {
  Attributes all = {{"x", px(x_px)}, {"y", px(y_px)}};
  all.insert(all.end(), a.begin(), a.end());
  out_ += "<text" + attributes(all) + ">" + xml_escape(content) + "</text>\n";
}

std::string SvgWriter::str() {
  while (!open_.empty()) close();
  return out_;
}

LinearAxis::LinearAxis(double value_lo, double value_hi, double px_lo, double px_hi)
    : value_lo_(value_lo), value_hi_(value_hi), px_lo_(px_lo), px_hi_(px_hi) {
  if (!(value_hi > value_lo)) throw std::invalid_argument("LinearAxis: empty value range");
}

double LinearAxis::to_px(double value) const {
  return px_lo_ + (value - value_lo_) / (value_hi_ - value_lo_) * (px_hi_ - px_lo_);
}

double LinearAxis::to_value(double pixel) const {
  return value_lo_ + (pixel - px_lo_) / (px_hi_ - px_lo_) * (value_hi_ - value_lo_);
}

namespace {

double nice_step(double lo, double hi, int target) {
  const double span = hi - lo;
  const double raw = span / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double nice = f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0;
  return nice * mag;
}

}  // namespace

std::pair<double, double> nice_range(double lo, double hi, int target) {
  if (!(hi > lo)) {
    const double pad = std::max(std::abs(lo) * 0.1, 1.0);
    lo -= pad;
    hi += pad;
  }
  const double step = nice_step(lo, hi, target);
  return {std::floor(lo / step) * step, std::ceil(hi / step) * step};
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo)) return ticks;
  const double step = nice_step(lo, hi, target);
  // Each tick is k * step (not a running sum): no drift, and 0 is exactly 0.
  const auto first = static_cast<long long>(std::ceil(lo / step - 1e-9));
  const auto last = static_cast<long long>(std::floor(hi / step + 1e-9));
  for (long long k = first; k <= last; ++k) ticks.push_back(static_cast<double>(k) * step);
  return ticks;
}

}  // namespace mpar::projection_report
