// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_check/marks.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace mpar::projection_check {

const params::Table<MarkSettings>& mark_parameters() {
  using S = MarkSettings;
  static const params::Table<S> table = {
      params::field("rows", &S::rows, "", "rows of dots (edge to edge): finer error field, smaller search windows")
          .range(2, 100),
      params::field("cols", &S::cols, "", "columns of dots (edge to edge)").range(2, 100),
      params::field("origin_x_m", &S::origin_x_m, "m", "content rectangle corner with the smallest x (surface frame)"),
      params::field("origin_y_m", &S::origin_y_m, "m", "content rectangle corner with the smallest y (surface frame)"),
      params::field("width_m", &S::width_m, "m", "content rectangle extent in x").above(0.0).at_most(100.0),
      params::field("height_m", &S::height_m, "m", "content rectangle extent in y").above(0.0).at_most(100.0),
      params::field("mark_radius_mm", &S::mark_radius_mm, "mm",
                    "dot radius: more pixels (less noise), more perspective bias and hidden content")
          .above(0.0)
          .at_most(500.0),
      params::field("intensity", &S::intensity, "", "grey level of a dot in the projector image (background 0)")
          .range(1, 255),
  };
  return table;
}

void MarkSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(mark_parameters(), *this);
  // Neighbouring dots must not touch, or neither centroid is the dot's own.
  if (errors.empty()) {
    const double spacing_mm = 1000.0 * std::min(width_m / (cols - 1), height_m / (rows - 1));
    if (spacing_mm < 4.0 * mark_radius_mm) {
      errors.push_back("mark_radius_mm = " + std::to_string(mark_radius_mm) + ": the dot spacing (" +
                       std::to_string(spacing_mm) + " mm) must be at least 4 radii");
    }
  }
  params::throw_if_any(source.empty() ? "mark settings" : source, errors);
}

MarkLayout::MarkLayout(const MarkSettings& settings) : settings_(settings) {
  settings_.validate();
  for (int r = 0; r < settings_.rows; ++r) {
    for (int c = 0; c < settings_.cols; ++c) {
      PlannedMark m;
      m.index = r * settings_.cols + c;
      m.row = r;
      m.col = c;
      m.surface_m = {settings_.origin_x_m + settings_.width_m * c / (settings_.cols - 1),
                     settings_.origin_y_m + settings_.height_m * r / (settings_.rows - 1)};
      marks_.push_back(m);
    }
  }
}

namespace {

bool project(const Eigen::Matrix3d& H, const Eigen::Vector2d& p, Eigen::Vector2d& out) {
  const Eigen::Vector3d q = H * p.homogeneous();
  if (!(q.z() > 1e-12) || !q.allFinite()) return false;
  out = q.hnormalized();
  return out.allFinite();
}

}  // namespace

MarkImage render_marks(const MarkLayout& layout, const Eigen::Matrix3d& H_projector_surface,
                       cv::Size projector_size_px) {
  if (projector_size_px.width <= 0 || projector_size_px.height <= 0) {
    throw std::invalid_argument("render_marks: empty projector size");
  }
  if (!H_projector_surface.allFinite() || std::abs(H_projector_surface.determinant()) < 1e-300) {
    throw std::invalid_argument("render_marks: the homography is not finite or singular");
  }
  // The homography's overall sign is free; make the content centre have positive w.
  Eigen::Matrix3d H = H_projector_surface;
  const auto& s = layout.settings();
  const Eigen::Vector2d centre{s.origin_x_m + 0.5 * s.width_m, s.origin_y_m + 0.5 * s.height_m};
  if ((H * centre.homogeneous()).z() < 0) H = -H;
  const Eigen::Matrix3d H_surface_projector = H.inverse();
  const double r_m = 1e-3 * s.mark_radius_mm;

  MarkImage out;
  out.image = cv::Mat::zeros(projector_size_px, CV_8UC1);
  constexpr int kSub = 4;
  for (const PlannedMark& m : layout.marks()) {
    RenderedMark rm;
    if (!project(H, m.surface_m, rm.projector_px)) {
      rm.outcome = Outcome::failure(
          Code::invalid_input, "mark " + std::to_string(m.index) + ": the homography puts it at infinity or behind");
      out.marks.push_back(rm);
      continue;
    }
    // Bounding box of the disc's image from its rim.
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    bool finite = true;
    for (int k = 0; k < 64; ++k) {
      const double a = 2.0 * M_PI * k / 64.0;
      Eigen::Vector2d p;
      if (!project(H, m.surface_m + r_m * Eigen::Vector2d(std::cos(a), std::sin(a)), p)) {
        finite = false;
        break;
      }
      x0 = std::min(x0, p.x());
      y0 = std::min(y0, p.y());
      x1 = std::max(x1, p.x());
      y1 = std::max(y1, p.y());
    }
    if (!finite) {
      rm.outcome = Outcome::failure(Code::invalid_input,
                                    "mark " + std::to_string(m.index) + ": the dot's rim crosses the horizon");
      out.marks.push_back(rm);
      continue;
    }
    // One pixel of margin: the rim samples are a polygon inside the true ellipse-like outline.
    const int px0 = static_cast<int>(std::floor(x0)) - 1, py0 = static_cast<int>(std::floor(y0)) - 1;
    const int px1 = static_cast<int>(std::ceil(x1)) + 1, py1 = static_cast<int>(std::ceil(y1)) + 1;
    if (px0 < 0 || py0 < 0 || px1 >= projector_size_px.width || py1 >= projector_size_px.height) {
      rm.outcome =
          Outcome::failure(Code::insufficient_data,
                           "mark " + std::to_string(m.index) + ": not wholly inside the projector image (unreachable)");
      out.marks.push_back(rm);
      continue;
    }
    for (int y = py0; y <= py1; ++y) {
      auto* row = out.image.ptr<std::uint8_t>(y);
      for (int x = px0; x <= px1; ++x) {
        int inside = 0;
        for (int sy = 0; sy < kSub; ++sy) {
          for (int sx = 0; sx < kSub; ++sx) {
            // Sub-sample centres of the pixel's footprint [x-0.5, x+0.5).
            const Eigen::Vector3d q =
                H_surface_projector * Eigen::Vector3d(x - 0.5 + (sx + 0.5) / kSub, y - 0.5 + (sy + 0.5) / kSub, 1.0);
            if ((q.hnormalized() - m.surface_m).squaredNorm() <= r_m * r_m) ++inside;
          }
        }
        const int v = static_cast<int>(std::lround(s.intensity * static_cast<double>(inside) / (kSub * kSub)));
        row[x] = static_cast<std::uint8_t>(std::max<int>(row[x], v));
      }
    }
    out.marks.push_back(rm);
  }
  return out;
}

}  // namespace mpar::projection_check
