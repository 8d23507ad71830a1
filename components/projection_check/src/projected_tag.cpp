// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_check/projected_tag.hpp"

#include "grey_float.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <opencv2/imgproc.hpp>

#include <mpar/apriltag_detector/tag_image.hpp>

namespace mpar::projection_check {

namespace {

// Families whose detected square is a black border inside a white ring: the projected lit quiet
// zone plays the ring. Reversed-border families (tagStandard41h12) carry data outside their border.
const std::vector<std::string>& dark_border_families() {
  static const std::vector<std::string> families = {"tag36h11", "tag25h9", "tag16h5"};
  return families;
}

}  // namespace

const params::Table<ProjectedTagSettings>& projected_tag_parameters() {
  using S = ProjectedTagSettings;
  static const params::Table<S> table = {
      params::field("enabled", &S::enabled, "", "project and measure the tag (the dots do not depend on it)"),
      params::field("family", &S::family, "", "tag family, one with a dark border").one_of(dark_border_families()),
      params::field("id", &S::id, "", "tag id: not one of the physical tag maps' ids").at_least(0),
      params::field("centre_x_m", &S::centre_x_m, "m", "centre of the tag, surface frame"),
      params::field("centre_y_m", &S::centre_y_m, "m", "centre of the tag, surface frame"),
      params::field("edge_m", &S::edge_m, "m",
                    "edge of the black border square: steadier decode and edge fit, more content hidden")
          .above(0.0)
          .at_most(10.0),
      params::field("quiet_zone_cells", &S::quiet_zone_cells, "",
                    "lit margin around the black border (tag cells): the border's contrast and the corner refinement")
          .range(1, 10),
      params::field("intensity", &S::intensity, "", "grey level of the lit cells in the projector image").range(1, 255),
      params::field("search_radius_px", &S::search_radius_px, "px",
                    "largest distance of a detected corner from its prediction: tolerates worse poses")
          .range(1.0, 500.0),
      params::field("min_contrast", &S::min_contrast, "",
                    "lit level of the difference (grey levels) below which no tag is taken to be there")
          .above(0.0)
          .at_most(255.0),
      params::field("saturation_level", &S::saturation_level, "", "grey level at which a camera pixel is clipped")
          .range(1.0, 255.0),
      params::field("max_saturated_fraction", &S::max_saturated_fraction, "",
                    "share of the lit square that may be clipped before the tag is washed out")
          .range(0.0, 1.0),
      params::field(
          "refine_corners", &S::refine_corners, "",
          "re-fit the corners from the quiet zone's two edges (libapriltag's sit ~0.5 px inside under gamma)"),
      params::field("max_refine_shift_px", &S::max_refine_shift_px, "px",
                    "a refined corner farther from libapriltag's keeps libapriltag's (degraded)")
          .above(0.0)
          .at_most(20.0),
  };
  return table;
}

void ProjectedTagSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(projected_tag_parameters(), *this);
  if (std::find(dark_border_families().begin(), dark_border_families().end(), family) != dark_border_families().end()) {
    const int codes = apriltag::tag_layout(family).code_count;
    if (id >= codes) {
      errors.push_back("id = " + std::to_string(id) + ": " + family + " has ids 0.." + std::to_string(codes - 1));
    }
  }
  params::throw_if_any(source.empty() ? "projected tag settings" : source, errors);
}

std::array<Eigen::Vector2d, 4> planned_tag_corners(const ProjectedTagSettings& settings) {
  settings.validate();
  const double h = 0.5 * settings.edge_m;
  const double x = settings.centre_x_m, y = settings.centre_y_m;
  return {Eigen::Vector2d(x - h, y - h), Eigen::Vector2d(x + h, y - h), Eigen::Vector2d(x + h, y + h),
          Eigen::Vector2d(x - h, y + h)};
}

namespace {

// The tag's cells on the surface. Cell coordinates (u right, v down as printed, in cells) have the
// black border square at [0, W]^2 with (0, 0) its top-left; the lit square is [-q, W + q]^2.
struct TagGeometry {
  cv::Mat cells;         // tag_cells: one pixel per cell, with its own 1-cell white ring
  int border_start = 0;  // first cell of the border square in `cells`
  int width_cells = 0;   // W
  int quiet_cells = 0;   // q
  double cell_m = 0.0;
  double left_m = 0.0;  // surface x of u = 0
  double top_m = 0.0;   // surface y of v = 0

  explicit TagGeometry(const ProjectedTagSettings& s) {
    const apriltag::TagLayout layout = apriltag::tag_layout(s.family);
    cells = apriltag::tag_cells(s.family, s.id);
    border_start = layout.border_start_cells;
    width_cells = layout.width_at_border_cells;
    quiet_cells = s.quiet_zone_cells;
    cell_m = s.edge_m / width_cells;
    left_m = s.centre_x_m - 0.5 * s.edge_m;
    top_m = s.centre_y_m + 0.5 * s.edge_m;
  }

  Eigen::Vector2d surface_of_cells(double u, double v) const { return {left_m + u * cell_m, top_m - v * cell_m}; }

  Eigen::Vector2d cells_of(const Eigen::Vector2d& p) const {
    return {(p.x() - left_m) / cell_m, (top_m - p.y()) / cell_m};
  }
  bool in_lit_square(const Eigen::Vector2d& uv) const {
    return uv.x() >= -quiet_cells && uv.y() >= -quiet_cells && uv.x() < width_cells + quiet_cells &&
           uv.y() < width_cells + quiet_cells;
  }
  // Of the cell (floor u, floor v) inside the lit square: 1 dark, 2 lit.
  int cell_value(int cu, int cv) const {
    if (cu < 0 || cv < 0 || cu >= width_cells || cv >= width_cells) return 2;  // quiet zone
    return cells.at<std::uint8_t>(border_start + cv, border_start + cu) > 127 ? 2 : 1;
  }
  // 0: outside the lit square, 1: inside and dark, 2: inside and lit.
  int sample(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d uv = cells_of(p);
    if (!in_lit_square(uv)) return 0;
    return cell_value(static_cast<int>(std::floor(uv.x())), static_cast<int>(std::floor(uv.y())));
  }
};

}  // namespace

ProjectedTagImage render_projected_tag(const ProjectedTagSettings& settings, const Eigen::Matrix3d& H_projector_surface,
                                       cv::Mat& projector_mono8) {
  settings.validate();
  if (projector_mono8.empty() || projector_mono8.type() != CV_8UC1) {
    throw std::invalid_argument("render_projected_tag: the projector image is not a non-empty CV_8UC1 image");
  }
  if (!H_projector_surface.allFinite() || std::abs(H_projector_surface.determinant()) < 1e-300) {
    throw std::invalid_argument("render_projected_tag: the homography is not finite or singular");
  }
  ProjectedTagImage out;
  const TagGeometry g(settings);
  // The homography's overall sign is free; make the tag centre have positive w.
  Eigen::Matrix3d H = H_projector_surface;
  if ((H * Eigen::Vector3d(settings.centre_x_m, settings.centre_y_m, 1.0)).z() < 0) H = -H;

  const auto planned = planned_tag_corners(settings);
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d q = H * planned[k].homogeneous();
    out.projector_px[k] = q.hnormalized();
  }
  if (!settings.enabled) {
    out.outcome = Outcome::failure(Code::insufficient_data, "projected tag: disabled (not drawn)");
    return out;
  }
  // w is affine on the plane, so positive at the lit square's corners means positive inside it.
  const double q0 = -g.quiet_cells, q1 = g.width_cells + g.quiet_cells;
  const std::array<Eigen::Vector2d, 4> lit = {g.surface_of_cells(q0, q1), g.surface_of_cells(q1, q1),
                                              g.surface_of_cells(q1, q0), g.surface_of_cells(q0, q0)};
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& p : lit) {
    const Eigen::Vector3d q = H * p.homogeneous();
    if (!(q.z() > 1e-12) || !q.allFinite()) {
      out.outcome = Outcome::failure(Code::invalid_input,
                                     "projected tag: the homography puts its lit square at infinity or behind");
      return out;
    }
    const Eigen::Vector2d px = q.hnormalized();
    x0 = std::min(x0, px.x());
    y0 = std::min(y0, px.y());
    x1 = std::max(x1, px.x());
    y1 = std::max(y1, px.y());
  }
  // The image of a square is a convex quad: its corners' box holds it; one pixel of margin for the
  // footprints of the edge pixels.
  const int px0 = static_cast<int>(std::floor(x0)) - 1, py0 = static_cast<int>(std::floor(y0)) - 1;
  const int px1 = static_cast<int>(std::ceil(x1)) + 1, py1 = static_cast<int>(std::ceil(y1)) + 1;
  if (px0 < 0 || py0 < 0 || px1 >= projector_mono8.cols || py1 >= projector_mono8.rows) {
    out.outcome =
        Outcome::failure(Code::insufficient_data, "projected tag: not wholly inside the projector image (unreachable)");
    return out;
  }
  const Eigen::Matrix3d H_surface_projector = H.inverse();
  constexpr int kSub = 4;
  constexpr int kSamples = kSub * kSub;
  for (int y = py0; y <= py1; ++y) {
    auto* row = projector_mono8.ptr<std::uint8_t>(y);
    for (int x = px0; x <= px1; ++x) {
      // The footprint's image on the surface is a convex quad: with its four corners in one cell
      // it lies in that cell, with all four beyond one side of the lit square it misses it. Only
      // the pixels across an edge need the sub-samples (same values, a fifth of the time).
      std::array<Eigen::Vector2d, 4> uv;
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector3d q = H_surface_projector * Eigen::Vector3d(x - 0.5 + (k & 1), y - 0.5 + (k >> 1), 1.0);
        uv[k] = g.cells_of(q.hnormalized());
      }
      double u_min = uv[0].x(), u_max = u_min, v_min = uv[0].y(), v_max = v_min;
      for (const auto& c : uv) {
        u_min = std::min(u_min, c.x());
        u_max = std::max(u_max, c.x());
        v_min = std::min(v_min, c.y());
        v_max = std::max(v_max, c.y());
      }
      const double q_lo = -g.quiet_cells, q_hi = g.width_cells + g.quiet_cells;
      if (u_max < q_lo || v_max < q_lo || u_min >= q_hi || v_min >= q_hi) continue;
      if (std::floor(u_min) == std::floor(u_max) && std::floor(v_min) == std::floor(v_max) && u_min >= q_lo &&
          v_min >= q_lo && u_max < q_hi && v_max < q_hi) {
        const int v = g.cell_value(static_cast<int>(std::floor(u_min)), static_cast<int>(std::floor(v_min)));
        row[x] = static_cast<std::uint8_t>(v == 2 ? settings.intensity : 0);
        continue;
      }
      int inside = 0, lit_samples = 0;
      for (int sy = 0; sy < kSub; ++sy) {
        for (int sx = 0; sx < kSub; ++sx) {
          // Sub-sample centres of the pixel's footprint [x-0.5, x+0.5).
          const Eigen::Vector3d q =
              H_surface_projector * Eigen::Vector3d(x - 0.5 + (sx + 0.5) / kSub, y - 0.5 + (sy + 0.5) / kSub, 1.0);
          const int v = g.sample(q.hnormalized());
          inside += v > 0 ? 1 : 0;
          lit_samples += v == 2 ? 1 : 0;
        }
      }
      if (inside == 0) continue;
      // Draw over: the covered share of the pixel is the tag's, the rest keeps what was there.
      const double value = (row[x] * static_cast<double>(kSamples - inside) + settings.intensity * lit_samples) /
                           static_cast<double>(kSamples);
      row[x] = static_cast<std::uint8_t>(std::clamp<long>(std::lround(value), 0L, 255L));
    }
  }
  return out;
}

namespace {

double quantile_of(std::vector<float>& v, double q) {
  if (v.empty()) return 0.0;
  const auto at = v.begin() + static_cast<std::ptrdiff_t>(std::min<double>(q * v.size(), v.size() - 1));
  std::nth_element(v.begin(), at, v.end());
  return *at;
}

// Bilinear sample of a CV_32F image at OpenCV pixel coordinates; false outside.
bool bilinear(const cv::Mat& img, const Eigen::Vector2d& p, double& value) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y());
  const int x = static_cast<int>(fx), y = static_cast<int>(fy);
  if (x < 0 || y < 0 || x + 1 >= img.cols || y + 1 >= img.rows) return false;
  const double ax = p.x() - fx, ay = p.y() - fy;
  const float* r0 = img.ptr<float>(y);
  const float* r1 = img.ptr<float>(y + 1);
  value = (1 - ay) * ((1 - ax) * r0[x] + ax * r0[x + 1]) + ay * ((1 - ax) * r1[x] + ax * r1[x + 1]);
  return true;
}

struct Line {
  Eigen::Vector2d point{0, 0};
  Eigen::Vector2d normal{0, 0};  // unit
};

// Total least squares through points, with outliers (beyond 3 robust sigmas, at least 0.15 px)
// dropped once and the line refitted. Returns the inliers' squared residuals.
bool fit_line(const std::vector<Eigen::Vector2d>& pts, Line& line, std::vector<double>& residuals_sq) {
  std::vector<Eigen::Vector2d> use = pts;
  for (int pass = 0; pass < 2; ++pass) {
    if (use.size() < 4) return false;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : use) mean += p;
    mean /= static_cast<double>(use.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const auto& p : use) cov += (p - mean) * (p - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    line.point = mean;
    line.normal = eig.eigenvectors().col(0);  // smallest eigenvalue: across the line
    std::vector<double> abs_res;
    for (const auto& p : use) abs_res.push_back(std::abs((p - mean).dot(line.normal)));
    if (pass == 1) {
      residuals_sq.clear();
      for (double r : abs_res) residuals_sq.push_back(r * r);
      return true;
    }
    std::vector<double> sorted = abs_res;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double gate = std::max(3.0 * 1.4826 * sorted[sorted.size() / 2], 0.15);
    std::vector<Eigen::Vector2d> kept;
    for (std::size_t i = 0; i < use.size(); ++i) {
      if (abs_res[i] <= gate) kept.push_back(use[i]);
    }
    if (kept.size() * 2 < pts.size()) return false;  // more outliers than edge: not this edge
    use = std::move(kept);
  }
  return false;
}

bool intersect(const Line& a, const Line& b, Eigen::Vector2d& out) {
  Eigen::Matrix2d A;
  A.row(0) = a.normal.transpose();
  A.row(1) = b.normal.transpose();
  if (std::abs(A.determinant()) < 1e-6) return false;
  out = A.inverse() * Eigen::Vector2d(a.normal.dot(a.point), b.normal.dot(b.point));
  return out.allFinite();
}

// The homography taking four points `from` to `to` exactly (h33 = 1), in double.
bool homography_of_four(const std::array<Eigen::Vector2d, 4>& from, const std::array<Eigen::Vector2d, 4>& to,
                        Eigen::Matrix3d& H) {
  Eigen::Matrix<double, 8, 8> A;
  Eigen::Matrix<double, 8, 1> rhs;
  for (int k = 0; k < 4; ++k) {
    const double x = from[k].x(), y = from[k].y(), u = to[k].x(), v = to[k].y();
    A.row(2 * k) << x, y, 1, 0, 0, 0, -u * x, -u * y;
    A.row(2 * k + 1) << 0, 0, 0, x, y, 1, -v * x, -v * y;
    rhs(2 * k) = u;
    rhs(2 * k + 1) = v;
  }
  const Eigen::FullPivLU<Eigen::Matrix<double, 8, 8>> lu(A);
  if (!lu.isInvertible()) return false;
  const Eigen::Matrix<double, 8, 1> h = lu.solve(rhs);
  H << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  return H.allFinite();
}

// Sub-pixel corners from the lit quiet zone. Along each side of the quad `c` (libapriltag's
// corners) the profile of the difference image `D` on the outward normal rises at the border's
// outer edge and falls at the quiet zone's outer edge; each crossing of the 50 % level between the
// lit ring and the dark on that side. The camera's response curve (gamma) and the blur move both
// crossings towards the dark by the same amount, so their midpoint, on the ring's centre line, does
// not move: one line per side through the midpoints, the ring's centre-line square as the lines'
// intersections, and the border corners from it through the homography of the tag's cells.
struct Refinement {
  std::array<Eigen::Vector2d, 4> corners;
  double rms_px = 0.0;   // midpoints about their lines
  double bias_px = 0.0;  // mean shift of a crossing towards the dark: what the midpoints cancel
};

bool refine_edges(const cv::Mat& D, const std::array<Eigen::Vector2d, 4>& c, int width_cells, int quiet_cells,
                  double dark_level, double lit_level, Refinement& out, std::string& why) {
  const Eigen::Vector2d centre = 0.25 * (c[0] + c[1] + c[2] + c[3]);
  std::array<Line, 4> lines;
  std::array<std::vector<Eigen::Vector2d>, 4> side_mids;
  double sum_sq = 0.0, bias_sum = 0.0;
  std::size_t count = 0, bias_count = 0;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d a = c[k], b = c[(k + 1) % 4];
    const double length = (b - a).norm();
    const Eigen::Vector2d dir = (b - a) / length;
    Eigen::Vector2d n(-dir.y(), dir.x());
    if (n.dot(0.5 * (a + b) - centre) < 0) n = -n;
    // Cells along the side and across it (to the opposite side): they differ in an oblique view.
    const double cell_px = length / width_cells;
    const double across_px = std::abs((0.5 * (a + b) - 0.5 * (c[(k + 2) % 4] + c[(k + 3) % 4])).dot(n)) / width_cells;
    if (!(std::min(cell_px, across_px) > 1.5)) {
      why = "side " + std::to_string(k) + " has cells under 1.5 px";
      return false;
    }
    const double ring_px = quiet_cells * across_px;
    // From 0.6 cell inside the border (its inner edge is a cell in) to 0.6 cell past the ring.
    const double s0 = -std::max(0.6 * across_px, 1.5), s1 = ring_px + std::max(0.6 * across_px, 1.5);
    constexpr double kStep = 0.25;
    const int n_steps = static_cast<int>(std::ceil((s1 - s0) / kStep));
    std::vector<double> f(n_steps + 1);
    std::vector<Eigen::Vector2d> mids;
    int samples = 0;
    // Clear of the corners by a cell: there the other side's edges join.
    for (double t = cell_px; t <= length - cell_px; t += 1.0) {
      ++samples;
      const Eigen::Vector2d base = a + t * dir;
      bool inside = true;
      for (int i = 0; i <= n_steps && inside; ++i) inside = bilinear(D, base + (s0 + i * kStep) * n, f[i]);
      if (!inside) continue;
      // The dark on both sides is the unlit surroundings' level (0 in a difference image): the
      // profile's ends may catch the blur of lit data bits a cell inside.
      const double dark_in = dark_level, dark_out = dark_level;
      double lit = 0.0;
      int lit_n = 0;
      for (int i = 0; i <= n_steps; ++i) {
        const double s = s0 + i * kStep;
        if (s >= 0.3 * ring_px && s <= 0.7 * ring_px) {
          lit += f[i];
          ++lit_n;
        }
      }
      if (lit_n == 0) continue;
      lit /= lit_n;
      // Both steps must be there: less than a third of the tag's lit level is texture or noise.
      if (lit - std::max(dark_in, dark_out) < lit_level / 3.0) continue;
      // Two passes: the crossings of the ring's mean level, then of each edge's own lit level (the
      // wall's albedo under the ring varies: a poster), taken a quarter of the ring inside it.
      double s_rise = 0.0, s_fall = ring_px, lit_rise = lit, lit_fall = lit;
      bool crossed = true;
      for (int pass = 0; pass < 2 && crossed; ++pass) {
        if (pass == 1) {
          auto mean_over = [&](double from, double to) {
            double sum = 0.0;
            int m = 0;
            for (int i = 0; i <= n_steps; ++i) {
              const double si = s0 + i * kStep;
              if (si >= from && si <= to) {
                sum += f[i];
                ++m;
              }
            }
            return m > 0 ? sum / m : lit;
          };
          lit_rise = mean_over(s_rise + 0.25 * ring_px, s_rise + 0.5 * ring_px);
          lit_fall = mean_over(s_fall - 0.5 * ring_px, s_fall - 0.25 * ring_px);
        }
        const double rise = 0.5 * (dark_in + lit_rise), fall = 0.5 * (dark_out + lit_fall);
        double best_rise = 1e300, best_fall = 1e300;
        for (int i = 0; i < n_steps; ++i) {
          const double si = s0 + i * kStep;
          if (f[i] < rise && f[i + 1] >= rise) {
            const double at = si + (rise - f[i]) / (f[i + 1] - f[i]) * kStep;
            if (std::abs(at - s_rise) < std::abs(best_rise - s_rise)) best_rise = at;
          }
          if (f[i] >= fall && f[i + 1] < fall) {
            const double at = si + (f[i] - fall) / (f[i] - f[i + 1]) * kStep;
            if (std::abs(at - s_fall) < std::abs(best_fall - s_fall)) best_fall = at;
          }
        }
        crossed = best_rise < 1e299 && best_fall < 1e299;
        s_rise = best_rise;
        s_fall = best_fall;
      }
      if (!crossed) continue;
      if (s_fall <= s_rise) continue;
      mids.push_back(base + 0.5 * (s_rise + s_fall) * n);
      bias_sum += 0.5 * ((s_fall - s_rise) - ring_px);
      ++bias_count;
    }
    if (samples < 4 || static_cast<int>(mids.size()) * 2 < samples) {
      why = "side " + std::to_string(k) + ": too few edge points (" + std::to_string(mids.size()) + " of " +
            std::to_string(samples) + ")";
      return false;
    }
    side_mids[k] = std::move(mids);
  }
  // The ring's centre-line square in cell coordinates (u right, v down, border square [0, W]^2),
  // corner k between sides k-1 and k, in the planned order.
  const double h = 0.5 * quiet_cells, w = width_cells;
  const std::array<Eigen::Vector2d, 4> ring_cells = {Eigen::Vector2d(-h, w + h), Eigen::Vector2d(w + h, w + h),
                                                     Eigen::Vector2d(w + h, -h), Eigen::Vector2d(-h, -h)};
  const std::array<Eigen::Vector2d, 4> border_cells = {Eigen::Vector2d(0, w), Eigen::Vector2d(w, w),
                                                       Eigen::Vector2d(w, 0), Eigen::Vector2d(0, 0)};
  // Per side, the unit step in cells from the border outwards (side 0 bottom, 1 right, 2 top, 3 left).
  const std::array<Eigen::Vector2d, 4> outwards = {Eigen::Vector2d(0, 1), Eigen::Vector2d(1, 0), Eigen::Vector2d(0, -1),
                                                   Eigen::Vector2d(-1, 0)};
  Eigen::Matrix3d H;
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      // Perspective does not keep midpoints: the midpoint of the two edges' images is off the
      // image of the ring's centre line by up to ~0.03 px (30 deg, 1 m). Move each midpoint by that
      // offset as the first pass's homography predicts it, and fit again.
      const Eigen::Matrix3d H_inv = H.inverse();
      for (int k = 0; k < 4; ++k) {
        for (auto& m : side_mids[k]) {
          const Eigen::Vector2d at_cells = (H_inv * m.homogeneous()).hnormalized();
          const Eigen::Vector2d inner = at_cells - h * outwards[k], outer = at_cells + h * outwards[k];
          const Eigen::Vector2d mid_of_images =
              0.5 * ((H * inner.homogeneous()).hnormalized() + (H * outer.homogeneous()).hnormalized());
          m -= mid_of_images - (H * at_cells.homogeneous()).hnormalized();
        }
      }
    }
    sum_sq = 0.0;
    count = 0;
    for (int k = 0; k < 4; ++k) {
      std::vector<double> res_sq;
      if (!fit_line(side_mids[k], lines[k], res_sq)) {
        why = "side " + std::to_string(k) + ": its edge points are not on a line";
        return false;
      }
      for (double r : res_sq) sum_sq += r;
      count += res_sq.size();
    }
    std::array<Eigen::Vector2d, 4> ring_px;
    for (int k = 0; k < 4; ++k) {
      if (!intersect(lines[(k + 3) % 4], lines[k], ring_px[k])) {
        why = "sides " + std::to_string((k + 3) % 4) + " and " + std::to_string(k) + " are parallel";
        return false;
      }
    }
    if (!homography_of_four(ring_cells, ring_px, H)) {
      why = "the ring's corners give no homography";
      return false;
    }
  }
  for (int k = 0; k < 4; ++k) out.corners[k] = (H * border_cells[k].homogeneous()).hnormalized();
  out.rms_px = count > 0 ? std::sqrt(sum_sq / count) : 0.0;
  out.bias_px = bias_count > 0 ? bias_sum / bias_count : 0.0;
  return true;
}

std::string fmt(double v, int decimals = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

ProjectedTagDetector::ProjectedTagDetector(const ProjectedTagSettings& settings,
                                           const apriltag::DetectorSettings& detector_settings)
    : settings_(settings) {
  settings_.validate();
  apriltag::DetectorSettings d = detector_settings;
  d.family = settings_.family;
  d.adaptive_decimation = false;
  detector_ = std::make_unique<apriltag::Detector>(d);
}

ProjectedTagDetector::~ProjectedTagDetector() = default;

ProjectedTagDetection ProjectedTagDetector::detect(const cv::Mat& frame, const cv::Mat& reference,
                                                   const std::vector<Eigen::Vector2d>& predicted) {
  try {
    return detect_checked(frame, reference, predicted);
  } catch (const cv::Exception& e) {
    ProjectedTagDetection r;
    r.corners.resize(4);
    for (auto& m : r.corners) m.outcome = Outcome::failure(Code::internal_error, std::string("OpenCV: ") + e.what());
    return r;
  }
}

ProjectedTagDetection ProjectedTagDetector::detect_checked(const cv::Mat& frame, const cv::Mat& reference,
                                                           const std::vector<Eigen::Vector2d>& predicted) {
  ProjectedTagDetection r;
  r.corners.resize(4);
  auto fail_all = [&r](Code code, const std::string& detail) {
    for (auto& m : r.corners) {
      m.outcome = Outcome::failure(code, "projected tag: " + detail);
      m.camera_px.setZero();
    }
    return r;
  };
  if (!settings_.enabled) return fail_all(Code::insufficient_data, "disabled");
  const bool frame_ok = !frame.empty() && frame.depth() == CV_8U && (frame.channels() == 1 || frame.channels() == 3);
  if (!frame_ok) return fail_all(Code::invalid_input, "the frame is not a non-empty mono8 or bgr8 image");
  if (!reference.empty() && (reference.size() != frame.size() || reference.type() != frame.type())) {
    return fail_all(Code::invalid_input, "the reference frame differs from the frame in size or type");
  }
  if (predicted.size() != 4) {
    return fail_all(Code::invalid_input, std::to_string(predicted.size()) + " predicted corners, not 4");
  }
  for (const auto& p : predicted) {
    if (!p.allFinite()) return fail_all(Code::invalid_input, "a predicted corner is not finite");
  }
  // A tag seen from its front or back is a convex quad; anything else is not a pose's prediction.
  double turn_sign = 0.0;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d e0 = predicted[(k + 1) % 4] - predicted[k],
                          e1 = predicted[(k + 2) % 4] - predicted[(k + 1) % 4];
    const double cross = e0.x() * e1.y() - e0.y() * e1.x();
    if (std::abs(cross) < 1.0 || (turn_sign != 0.0 && cross * turn_sign < 0)) {
      return fail_all(Code::invalid_input, "the predicted corners are not a convex quad");
    }
    turn_sign = cross;
  }
  const cv::Rect image_rect(0, 0, frame.cols, frame.rows);
  for (int k = 0; k < 4; ++k) {
    const auto& p = predicted[k];
    if (p.x() < 0 || p.y() < 0 || p.x() > frame.cols - 1 || p.y() > frame.rows - 1) {
      return fail_all(Code::insufficient_data,
                      "not found (corner " + std::to_string(k) + " predicted outside the frame)");
    }
  }

  // The predicted lit square (tag + quiet zone) through the homography of the predicted corners.
  const TagGeometry g(settings_);
  const double w = g.width_cells, q = g.quiet_cells;
  // Cell coordinates of the planned corners: bottom-left, bottom-right, top-right, top-left.
  const std::vector<cv::Point2f> cells_pts = {{0.0f, static_cast<float>(w)},
                                              {static_cast<float>(w), static_cast<float>(w)},
                                              {static_cast<float>(w), 0.0f},
                                              {0.0f, 0.0f}};
  std::vector<cv::Point2f> pred_pts;
  for (const auto& p : predicted) pred_pts.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  const cv::Mat H_camera_cells = cv::getPerspectiveTransform(cells_pts, pred_pts);
  std::vector<cv::Point2f> lit_cells = {{static_cast<float>(-q), static_cast<float>(w + q)},
                                        {static_cast<float>(w + q), static_cast<float>(w + q)},
                                        {static_cast<float>(w + q), static_cast<float>(-q)},
                                        {static_cast<float>(-q), static_cast<float>(-q)}};
  std::vector<cv::Point2f> lit_px;
  cv::perspectiveTransform(lit_cells, lit_px, H_camera_cells);
  const cv::Rect lit_box = cv::boundingRect(lit_px);
  const int margin = static_cast<int>(std::ceil(settings_.search_radius_px)) + 3;
  const cv::Rect roi =
      cv::Rect(lit_box.x - margin, lit_box.y - margin, lit_box.width + 2 * margin, lit_box.height + 2 * margin) &
      image_rect;
  if (roi.width < 8 || roi.height < 8) return fail_all(Code::insufficient_data, "not found (region outside the frame)");

  const cv::Mat F = detail::grey_float(frame(roi));
  const cv::Mat R = reference.empty() ? cv::Mat() : detail::grey_float(reference(roi));
  cv::Mat D = F.clone();
  if (!R.empty()) D -= R;
  const Eigen::Vector2d offset(roi.x, roi.y);

  // Pixels of the lit square (sub-pixel polygon, 4 fractional bits) and of the unlit surroundings.
  cv::Mat lit_mask = cv::Mat::zeros(roi.size(), CV_8U);
  std::vector<cv::Point> poly;
  for (const auto& p : lit_px) {
    poly.emplace_back(static_cast<int>(std::lround((p.x - roi.x) * 16.0)),
                      static_cast<int>(std::lround((p.y - roi.y) * 16.0)));
  }
  cv::fillConvexPoly(lit_mask, poly, cv::Scalar(255), cv::LINE_8, 4);
  cv::Mat near_mask;
  cv::dilate(lit_mask, near_mask, cv::Mat(), cv::Point(-1, -1), 3);
  std::vector<float> lit_values, unlit_values;
  int saturated = 0, lit_count = 0;
  for (int y = 0; y < roi.height; ++y) {
    const float* f = F.ptr<float>(y);
    const float* d = D.ptr<float>(y);
    const std::uint8_t* m = lit_mask.ptr<std::uint8_t>(y);
    const std::uint8_t* nm = near_mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < roi.width; ++x) {
      if (m[x]) {
        ++lit_count;
        lit_values.push_back(d[x]);
        if (f[x] >= settings_.saturation_level) ++saturated;
      } else if (!nm[x]) {
        unlit_values.push_back(d[x]);
      }
    }
  }
  if (lit_count == 0) return fail_all(Code::insufficient_data, "not found (the predicted tag covers no pixel)");
  const double saturated_fraction = static_cast<double>(saturated) / lit_count;
  for (auto& m : r.corners) m.saturated_fraction = saturated_fraction;
  if (saturated_fraction > settings_.max_saturated_fraction) {
    return fail_all(Code::quality_gate, "washed out (" + fmt(100.0 * saturated_fraction, 1) +
                                            " % of the lit square clipped, at most " +
                                            fmt(100.0 * settings_.max_saturated_fraction, 1) + " %)");
  }
  const double lit_level = quantile_of(lit_values, 0.95);
  double noise = 1.0 / std::sqrt(12.0);  // at least the quantisation step's
  double dark_level = 0.0;
  if (unlit_values.size() >= 16) {
    const double med = quantile_of(unlit_values, 0.5);
    dark_level = med;
    for (auto& v : unlit_values) v = static_cast<float>(std::abs(v - med));
    noise = std::max(noise, 1.4826 * quantile_of(unlit_values, 0.5));
  }
  for (auto& m : r.corners) {
    m.peak_contrast = lit_level;
    m.contrast_to_noise = lit_level / noise;
  }
  if (lit_level < settings_.min_contrast) {
    return fail_all(Code::insufficient_data, "not found (lit level " + fmt(lit_level, 1) + " below min_contrast " +
                                                 fmt(settings_.min_contrast, 1) + ")");
  }

  // The detector sees a dark-bordered tag in a lit ring on black; stretched so its lit level is
  // ~200 whatever the exposure (min_white_black_diff then means the same share of it).
  const double gain = std::min(200.0 / lit_level, 4.0);
  cv::Mat stretched;
  D.convertTo(stretched, CV_8U, gain);  // saturates the negative differences to 0
  apriltag::DetectResult found = detector_->detect(stretched, "mono8");
  if (!found.outcome.ok()) return fail_all(found.outcome.code, "detector: " + found.outcome.detail);
  const bool has_id = std::any_of(found.detections.begin(), found.detections.end(),
                                  [this](const apriltag::Detection& d) { return d.id == settings_.id; });
  if (!has_id && !R.empty()) {
    // The wall's albedo scales the difference: a dark patch of a poster under a thin quiet zone
    // cuts it, and the quad search loses the border. The difference over the reference does not
    // depend on the albedo (for a camera with any power-law response); the reference's own median
    // in the denominator keeps a dark, noisy reference from blowing it up. A second search only
    // when the first missed: it costs another detection.
    std::vector<float> ref_lit;
    for (int y = 0; y < roi.height; ++y) {
      const std::uint8_t* m = lit_mask.ptr<std::uint8_t>(y);
      const float* rr = R.ptr<float>(y);
      for (int x = 0; x < roi.width; ++x) {
        if (m[x]) ref_lit.push_back(rr[x]);
      }
    }
    const double floor_level = 0.5 * quantile_of(ref_lit, 0.5) + 1.0;
    cv::Mat ratio;
    cv::divide(D, R + floor_level, ratio);
    std::vector<float> ratio_lit;
    for (int y = 0; y < roi.height; ++y) {
      const std::uint8_t* m = lit_mask.ptr<std::uint8_t>(y);
      const float* q = ratio.ptr<float>(y);
      for (int x = 0; x < roi.width; ++x) {
        if (m[x]) ratio_lit.push_back(q[x]);
      }
    }
    const double ratio_level = quantile_of(ratio_lit, 0.95);
    if (ratio_level > 0) {
      ratio.convertTo(stretched, CV_8U, 200.0 / ratio_level);
      apriltag::DetectResult again = detector_->detect(stretched, "mono8");
      if (again.outcome.ok()) {
        for (auto& d : again.detections) found.detections.push_back(std::move(d));
      }
    }
  }

  auto corner_px = [&offset](const apriltag::Detection& d, int k) -> Eigen::Vector2d {
    return Eigen::Vector2d(d.corners_px[k].x, d.corners_px[k].y) + offset;
  };
  auto max_distance = [&](const apriltag::Detection& d, int shift, bool mirrored) {
    double worst = 0.0;
    for (int k = 0; k < 4; ++k) {
      const int j = mirrored ? (shift - k + 4) % 4 : (k + shift) % 4;
      worst = std::max(worst, (corner_px(d, j) - predicted[k]).norm());
    }
    return worst;
  };
  const apriltag::Detection* best = nullptr;
  const apriltag::Detection* other = nullptr;
  double best_d = 1e300, other_d = 1e300;
  const Eigen::Vector2d predicted_centre = 0.25 * (predicted[0] + predicted[1] + predicted[2] + predicted[3]);
  for (const auto& d : found.detections) {
    if (d.id == settings_.id) {
      const double dist = max_distance(d, 0, false);
      if (dist < best_d) {
        best_d = dist;
        best = &d;
      }
    } else {
      const double dist = (Eigen::Vector2d(d.centre_px.x, d.centre_px.y) + offset - predicted_centre).norm();
      if (dist < other_d) {
        other_d = dist;
        other = &d;
      }
    }
  }
  if (best == nullptr) {
    if (other != nullptr) {
      r.id = other->id;
      r.hamming = other->hamming;
      r.decision_margin = other->decision_margin;
      return fail_all(Code::quality_gate,
                      "wrong id " + std::to_string(other->id) + " (expected " + std::to_string(settings_.id) + ")");
    }
    return fail_all(Code::insufficient_data,
                    "not found (no tag decoded in the region, lit level " + fmt(lit_level, 1) + ")");
  }
  r.id = best->id;
  r.hamming = best->hamming;
  r.decision_margin = best->decision_margin;
  if (best_d > settings_.search_radius_px) {
    // Name the likely cause: the corners match the plan in another order. Detected corner
    // (k + shift) at planned corner k: the tag is turned by -90 deg x shift (y up, seen from the front).
    for (int mirrored = 0; mirrored < 2; ++mirrored) {
      for (int shift = 0; shift < 4; ++shift) {
        if ((shift != 0 || mirrored) && max_distance(*best, shift, mirrored != 0) <= settings_.search_radius_px) {
          return fail_all(Code::quality_gate, std::string("corners in another order than planned (") +
                                                  (mirrored ? "mirrored"
                                                            : "turned " + std::to_string(90 * ((4 - shift) % 4)) +
                                                                  " deg counter-clockwise as seen from the front") +
                                                  ")");
        }
      }
    }
    return fail_all(Code::quality_gate, "a corner is " + fmt(best_d, 1) + " px from its prediction (search radius " +
                                            fmt(settings_.search_radius_px, 1) + " px)");
  }

  std::array<Eigen::Vector2d, 4> corners;
  for (int k = 0; k < 4; ++k) corners[k] = corner_px(*best, k);
  Outcome outcome;
  if (settings_.refine_corners) {
    std::array<Eigen::Vector2d, 4> local;
    for (int k = 0; k < 4; ++k) local[k] = corners[k] - offset;
    std::string why;
    Refinement refined;
    if (!refine_edges(D, local, g.width_cells, g.quiet_cells, dark_level, lit_level, refined, why)) {
      outcome = Outcome::failure(Code::degraded, "projected tag: libapriltag's corners (edge refinement: " + why + ")");
    } else {
      double shift = 0.0;
      for (int k = 0; k < 4; ++k) shift = std::max(shift, (refined.corners[k] - local[k]).norm());
      r.edge_fit_rms_px = refined.rms_px;
      r.edge_bias_px = refined.bias_px;
      r.refine_shift_px = shift;
      if (shift > settings_.max_refine_shift_px) {
        outcome = Outcome::failure(Code::degraded, "projected tag: libapriltag's corners (refinement moved one " +
                                                       fmt(shift) + " px, more than max_refine_shift_px)");
      } else {
        for (int k = 0; k < 4; ++k) corners[k] = refined.corners[k] + offset;
      }
    }
  }
  for (int k = 0; k < 4; ++k) {
    r.corners[k].outcome = outcome;
    r.corners[k].camera_px = corners[k];
  }
  return r;
}

std::vector<DetectedMark> detect_projected_tag(const cv::Mat& frame, const cv::Mat& reference,
                                               const ProjectedTagSettings& settings,
                                               const std::vector<Eigen::Vector2d>& predicted_corner_camera_px,
                                               const apriltag::DetectorSettings& detector_settings) {
  // Building a detector costs ~100 ms (the decode table), a detection under 1 ms: keep the last
  // one per thread and build anew only when a setting differs.
  struct Cached {
    ProjectedTagSettings settings;
    apriltag::DetectorSettings detector_settings;
    std::unique_ptr<ProjectedTagDetector> detector;
  };
  thread_local Cached cached;
  auto same = [](const auto& table, const auto& a, const auto& b) {
    for (const auto& f : table) {
      if (f.get(a) != f.get(b)) return false;
    }
    return true;
  };
  if (!cached.detector || !same(projected_tag_parameters(), cached.settings, settings) ||
      !same(apriltag::detector_parameters(), cached.detector_settings, detector_settings)) {
    cached.detector.reset();
    cached.detector = std::make_unique<ProjectedTagDetector>(settings, detector_settings);
    cached.settings = settings;
    cached.detector_settings = detector_settings;
  }
  return cached.detector->detect(frame, reference, predicted_corner_camera_px).corners;
}

std::vector<MarkError> tag_corner_errors(const ProjectedTagSettings& settings,
                                         const std::vector<DetectedMark>& detected, const SurfaceHomography& homography,
                                         const planar_pose::CameraInfo& camera) {
  if (detected.size() != 4) {
    throw std::invalid_argument("tag_corner_errors: " + std::to_string(detected.size()) + " corners, not 4");
  }
  const auto planned = planned_tag_corners(settings);
  std::vector<Eigen::Vector2d> pixels;
  for (const auto& d : detected) pixels.push_back(d.outcome.usable() ? d.camera_px : Eigen::Vector2d::Zero());
  const std::vector<Eigen::Vector2d> ideal =
      homography.outcome.usable() ? planar_pose::undistort_pixels(camera, pixels) : pixels;
  std::vector<MarkError> out;
  for (int k = 0; k < 4; ++k) {
    MarkError e;
    e.index = k;
    e.planned_m = planned[k];
    if (!detected[k].outcome.usable()) {
      e.outcome = detected[k].outcome;
    } else if (!homography.outcome.usable()) {
      e.outcome = Outcome::failure(Code::not_initialised, "no usable H_w^c: " + homography.outcome.to_string());
    } else {
      e.measured_m = camera_to_surface(homography.H_surface_camera, ideal[k]);
      if (!e.measured_m.allFinite()) {
        e.outcome = Outcome::failure(Code::invalid_input, "tag corner " + std::to_string(k) + " maps to infinity");
      } else {
        e.outcome = detected[k].outcome;
        e.error_x_mm = 1000.0 * (e.measured_m.x() - e.planned_m.x());
        e.error_y_mm = 1000.0 * (e.measured_m.y() - e.planned_m.y());
        e.error_mm = std::hypot(e.error_x_mm, e.error_y_mm);
      }
    }
    out.push_back(e);
  }
  return out;
}

}  // namespace mpar::projection_check
