// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_render/line_pattern.hpp"

#include <cmath>
#include <stdexcept>

namespace mpar::projection_render {

std::size_t LinePattern::segment_count() const {
  std::size_t n = 0;
  for (const auto& line : polylines_world_m) n += line.size() > 1 ? line.size() - 1 : 0;
  return n;
}

std::vector<std::string> LinePattern::violations(const std::string& p) const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < points_world_m.size(); ++i) {
    if (!points_world_m[i].allFinite()) {
      out.push_back(p + "points_world_m[" + std::to_string(i) + "]: must be finite");
    }
  }
  for (std::size_t i = 0; i < polylines_world_m.size(); ++i) {
    const auto& line = polylines_world_m[i];
    const std::string key = p + "polylines_world_m[" + std::to_string(i) + "]";
    if (line.size() < 2) out.push_back(key + ": needs at least 2 points, has " + std::to_string(line.size()));
    for (std::size_t j = 0; j < line.size(); ++j) {
      if (!line[j].allFinite()) out.push_back(key + "[" + std::to_string(j) + "]: must be finite");
    }
  }
  return out;
}

LinePattern make_grid_pattern(const Eigen::Vector3d& centre_world_m, const Eigen::Vector3d& x_axis,
                              const Eigen::Vector3d& y_axis, const Eigen::Vector2d& size_m, double spacing_m) {
  std::vector<std::string> bad;
  if (!centre_world_m.allFinite()) bad.push_back("centre_world_m: must be finite");
  if (!x_axis.allFinite() || std::abs(x_axis.norm() - 1.0) > 1e-6) bad.push_back("x_axis: must be a unit vector");
  if (!y_axis.allFinite() || std::abs(y_axis.norm() - 1.0) > 1e-6) bad.push_back("y_axis: must be a unit vector");
  if (x_axis.allFinite() && y_axis.allFinite() && std::abs(x_axis.dot(y_axis)) > 1e-6) {
    bad.push_back("x_axis, y_axis: must be orthogonal");
  }
  if (!size_m.allFinite() || size_m.x() <= 0.0 || size_m.y() <= 0.0) bad.push_back("size_m: must be finite and > 0");
  if (!std::isfinite(spacing_m) || spacing_m <= 0.0) bad.push_back("spacing_m: must be finite and > 0");
  if (bad.empty()) {
    const double lines = std::floor(size_m.x() / spacing_m) + std::floor(size_m.y() / spacing_m) + 2.0;
    if (lines > 10000.0) bad.push_back("spacing_m: gives more than 10000 grid lines");
  }
  if (!bad.empty()) {
    std::string text = "make_grid_pattern:";
    for (const auto& b : bad) text += " " + b + ";";
    throw std::invalid_argument(text);
  }
  // Lines at whole multiples of the spacing, the unused remainder split evenly on both sides.
  const double eps = 1e-9;
  const int nx = static_cast<int>(std::floor(size_m.x() / spacing_m + eps));
  const int ny = static_cast<int>(std::floor(size_m.y() / spacing_m + eps));
  const double x0 = -0.5 * nx * spacing_m;
  const double y0 = -0.5 * ny * spacing_m;
  const double hx = 0.5 * size_m.x();
  const double hy = 0.5 * size_m.y();
  auto at = [&](double x, double y) -> Eigen::Vector3d { return centre_world_m + x * x_axis + y * y_axis; };
  LinePattern grid;
  for (int i = 0; i <= nx; ++i) {
    const double x = x0 + i * spacing_m;
    grid.polylines_world_m.push_back({at(x, -hy), at(x, hy)});
  }
  for (int j = 0; j <= ny; ++j) {
    const double y = y0 + j * spacing_m;
    grid.polylines_world_m.push_back({at(-hx, y), at(hx, y)});
  }
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) grid.points_world_m.push_back(at(x0 + i * spacing_m, y0 + j * spacing_m));
  }
  return grid;
}

void append(LinePattern& pattern, const LinePattern& more) {
  pattern.points_world_m.insert(pattern.points_world_m.end(), more.points_world_m.begin(), more.points_world_m.end());
  pattern.polylines_world_m.insert(pattern.polylines_world_m.end(), more.polylines_world_m.begin(),
                                   more.polylines_world_m.end());
}

}  // namespace mpar::projection_render
