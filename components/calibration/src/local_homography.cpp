// SPDX-License-Identifier: Apache-2.0
#include "mpar/calibration/local_homography.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>

namespace mpar::calibration {

namespace {

// Rejection converges in one or two rounds on real decodes; the cap only bounds the cost.
constexpr int kMaxRefits = 5;
// Fewer points than this cannot be called a fit of an 8-parameter homography, whatever the window.
constexpr int kMinPoints = 8;

struct Correspondence {
  cv::Point2d camera;     // relative to the query point, camera px
  cv::Point2d projector;  // projector px
};

// Hartley's normalisation of a point set: translate to the centroid, scale the mean distance to
// sqrt(2). False when the points do not spread (all in one spot).
bool normalisation(const std::vector<cv::Point2d>& points, cv::Matx33d& t) {
  cv::Point2d mean(0.0, 0.0);
  for (const auto& p : points) mean += p;
  mean *= 1.0 / static_cast<double>(points.size());
  double distance = 0.0;
  for (const auto& p : points) distance += std::hypot(p.x - mean.x, p.y - mean.y);
  distance /= static_cast<double>(points.size());
  if (!(distance > 1e-9)) return false;
  const double s = std::sqrt(2.0) / distance;
  t = cv::Matx33d(s, 0.0, -s * mean.x, 0.0, s, -s * mean.y, 0.0, 0.0, 1.0);
  return true;
}

cv::Point2d apply(const cv::Matx33d& h, const cv::Point2d& p) {
  const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}

// Least-squares homography camera -> projector over the used correspondences (normalised DLT). The
// outcome is degenerate when the points leave the homography undetermined.
Outcome fit(const std::vector<Correspondence>& all, const std::vector<char>& use, double min_singular_ratio,
            cv::Matx33d& h) {
  std::vector<cv::Point2d> camera, projector;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (!use[i]) continue;
    camera.push_back(all[i].camera);
    projector.push_back(all[i].projector);
  }
  cv::Matx33d tc, tp;
  if (!normalisation(camera, tc) || !normalisation(projector, tp)) {
    return Outcome::failure(Code::degenerate, "the window's decodes all lie on one camera or projector point");
  }
  // Normal equations A^T A of the DLT rows: eigenvalues are the squared singular values of A.
  cv::Matx<double, 9, 9> ata = cv::Matx<double, 9, 9>::zeros();
  for (std::size_t i = 0; i < camera.size(); ++i) {
    const cv::Vec3d x = tc * cv::Vec3d(camera[i].x, camera[i].y, 1.0);
    const cv::Vec3d u = tp * cv::Vec3d(projector[i].x, projector[i].y, 1.0);
    const double r1[9] = {0.0, 0.0, 0.0, -x[0], -x[1], -x[2], u[1] * x[0], u[1] * x[1], u[1] * x[2]};
    const double r2[9] = {x[0], x[1], x[2], 0.0, 0.0, 0.0, -u[0] * x[0], -u[0] * x[1], -u[0] * x[2]};
    for (int a = 0; a < 9; ++a) {
      for (int b = 0; b < 9; ++b) ata(a, b) += r1[a] * r1[b] + r2[a] * r2[b];
    }
  }
  cv::Mat values, vectors;
  if (!cv::eigen(cv::Mat(ata), values, vectors)) {
    return Outcome::failure(Code::internal_error, "eigen decomposition of the homography fit failed");
  }
  // Descending order: index 7 is the second-smallest, index 8 the solution.
  const double largest = std::sqrt(std::max(values.at<double>(0), 0.0));
  const double second_smallest = std::sqrt(std::max(values.at<double>(7), 0.0));
  const double ratio = largest > 0.0 ? second_smallest / largest : 0.0;
  if (!(ratio >= min_singular_ratio)) {
    return Outcome::failure(Code::degenerate, "the window's decodes do not determine a homography (singular ratio " +
                                                  std::to_string(ratio) + " < min_singular_ratio)");
  }
  cv::Matx33d hn;
  for (int k = 0; k < 9; ++k) hn(k / 3, k % 3) = vectors.at<double>(8, k);
  // A homography onto a line or a point (one projector column seen by the whole window) solves the
  // equations exactly but cannot be inverted: its own conditioning must be checked too.
  cv::Mat singular;
  cv::SVD::compute(cv::Mat(hn), singular, cv::SVD::NO_UV);
  const double h_ratio = singular.at<double>(0) > 0.0 ? singular.at<double>(2) / singular.at<double>(0) : 0.0;
  if (!(h_ratio >= min_singular_ratio)) {
    return Outcome::failure(Code::degenerate, "the window's decodes fit a singular homography (singular ratio " +
                                                  std::to_string(h_ratio) + " < min_singular_ratio)");
  }
  h = tp.inv() * hn * tc;
  if (!(std::abs(h(2, 2)) > 0.0) || !std::isfinite(h(2, 2))) {
    return Outcome::failure(Code::degenerate, "the fitted homography maps the point to infinity");
  }
  h *= 1.0 / h(2, 2);
  return Outcome::success();
}

// The largest consensus set of a RANSAC homography (all false when RANSAC finds none).
std::vector<char> ransac_inliers(const std::vector<Correspondence>& points, double threshold_px) {
  std::vector<cv::Point2f> camera, projector;
  for (const auto& p : points) {
    camera.emplace_back(static_cast<float>(p.camera.x), static_cast<float>(p.camera.y));
    projector.emplace_back(static_cast<float>(p.projector.x), static_cast<float>(p.projector.y));
  }
  cv::Mat mask;
  const cv::Mat h = cv::findHomography(camera, projector, cv::RANSAC, threshold_px, mask, 2000, 0.999);
  std::vector<char> out(points.size(), 0);
  if (h.empty() || mask.empty()) return out;
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = mask.at<std::uint8_t>(static_cast<int>(i)) ? 1 : 0;
  return out;
}

}  // namespace

const params::Table<LocalHomographySettings>& local_homography_parameters() {
  using S = LocalHomographySettings;
  static const params::Table<S> table = {
      params::field("window_px", &S::window_px, "px",
                    "side of the camera window fitted (odd): less quantisation noise, more distortion and border loss")
          .range(5, 501),
      params::field("min_valid_fraction", &S::min_valid_fraction, "",
                    "share of the window that must have decoded: refuses points at borders and shadows")
          .above(0.0)
          .at_most(1.0),
      params::field("outlier_threshold_px", &S::outlier_threshold_px, "px",
                    "projector residual above which a decode is dropped before the refit")
          .above(0.0),
      params::field(
          "min_singular_ratio", &S::min_singular_ratio, "",
          "conditioning of the normalised fit and homography (singular value ratio) below which it is degenerate")
          .above(0.0)
          .at_most(1.0),
  };
  return table;
}

void LocalHomographySettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(local_homography_parameters(), *this);
  // The window is centred on the point's pixel: an even side has no centre.
  if (window_px % 2 == 0) {
    errors.push_back("window_px = " + std::to_string(window_px) + ": must be odd (a window centred on the point)");
  }
  params::throw_if_any(source.empty() ? "local homography settings" : source, errors);
}

ProjectorPoint projector_point_at(const GrayCodeDecode& decode, cv::Point2d camera_px,
                                  const LocalHomographySettings& settings) {
  settings.validate();
  ProjectorPoint out;
  const int half = settings.window_px / 2;
  out.window_pixels = (2 * half + 1) * (2 * half + 1);
  if (!std::isfinite(camera_px.x) || !std::isfinite(camera_px.y)) {
    out.outcome = Outcome::failure(Code::invalid_input, "camera point is not finite");
    return out;
  }
  if (decode.valid.empty() || decode.valid.type() != CV_8U || decode.projector_x_px.type() != CV_32F ||
      decode.projector_y_px.type() != CV_32F || decode.projector_x_px.size() != decode.valid.size() ||
      decode.projector_y_px.size() != decode.valid.size()) {
    out.outcome = Outcome::failure(Code::invalid_input,
                                   "the decode has no CV_8U valid mask with CV_32F projector x/y of its size");
    return out;
  }
  // Pixels far outside the image would overflow the window arithmetic; none of them decode anyway.
  const cv::Size size = decode.valid.size();
  if (std::abs(camera_px.x) > 1e6 || std::abs(camera_px.y) > 1e6) {
    out.outcome = Outcome::failure(Code::insufficient_data, "camera point far outside the image");
    return out;
  }
  const int cx = static_cast<int>(std::lround(camera_px.x));
  const int cy = static_cast<int>(std::lround(camera_px.y));
  std::vector<Correspondence> points;
  for (int r = std::max(cy - half, 0); r <= std::min(cy + half, size.height - 1); ++r) {
    const auto* valid = decode.valid.ptr<std::uint8_t>(r);
    const auto* x = decode.projector_x_px.ptr<float>(r);
    const auto* y = decode.projector_y_px.ptr<float>(r);
    for (int c = std::max(cx - half, 0); c <= std::min(cx + half, size.width - 1); ++c) {
      if (!valid[c] || !std::isfinite(x[c]) || !std::isfinite(y[c])) continue;
      points.push_back({cv::Point2d(c - camera_px.x, r - camera_px.y), cv::Point2d(x[c], y[c])});
    }
  }
  out.valid_pixels = static_cast<int>(points.size());
  const int needed =
      std::max(kMinPoints, static_cast<int>(std::ceil(settings.min_valid_fraction * out.window_pixels - 1e-9)));
  if (out.valid_pixels < needed) {
    out.outcome =
        Outcome::failure(Code::insufficient_data, std::to_string(out.valid_pixels) + " of " +
                                                      std::to_string(out.window_pixels) + " window pixels decoded, " +
                                                      std::to_string(needed) + " needed (near a border or a shadow?)");
    return out;
  }

  // Least squares over the window, then reject residuals above the threshold and refit until the
  // inliers stop changing. Gross outliers (a wrong high bit is tens of pixels off) can pull the
  // first fit so far that almost nothing is within the threshold: then the start is a RANSAC
  // consensus set instead (OpenCV's RANSAC is seeded, so the result is repeatable).
  std::vector<char> use(points.size(), 1);
  cv::Matx33d h;
  bool restarted = false;
  for (int round = 0;; ++round) {
    const Outcome fitted = fit(points, use, settings.min_singular_ratio, h);
    if (!fitted.ok()) {
      out.outcome = fitted;
      return out;
    }
    std::vector<char> next(points.size(), 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const cv::Point2d d = apply(h, points[i].camera) - points[i].projector;
      next[i] = std::hypot(d.x, d.y) <= settings.outlier_threshold_px ? 1 : 0;
    }
    if (next == use || round == kMaxRefits) break;
    int kept = static_cast<int>(std::count(next.begin(), next.end(), 1));
    if (kept < needed && !restarted) {
      restarted = true;
      next = ransac_inliers(points, settings.outlier_threshold_px);
      kept = static_cast<int>(std::count(next.begin(), next.end(), 1));
    }
    if (kept < needed) {
      out.outcome =
          Outcome::failure(Code::insufficient_data, std::to_string(kept) + " of " + std::to_string(out.valid_pixels) +
                                                        " decodes within outlier_threshold_px of the fit, " +
                                                        std::to_string(needed) + " needed");
      return out;
    }
    use = std::move(next);
  }
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!use[i]) continue;
    const cv::Point2d d = apply(h, points[i].camera) - points[i].projector;
    sum_sq += d.dot(d);
    ++out.inliers;
  }
  out.rms_px = std::sqrt(sum_sq / out.inliers);
  // The camera points are relative to the query point, which is therefore the origin.
  out.projector_px = cv::Point2d(h(0, 2), h(1, 2));
  out.outcome = Outcome::success();
  return out;
}

}  // namespace mpar::calibration
