// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_check/mark_detection.hpp"

#include "grey_float.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

namespace mpar::projection_check {

const params::Table<DetectionSettings>& detection_parameters() {
  using S = DetectionSettings;
  static const params::Table<S> table = {
      params::field("search_radius_px", &S::search_radius_px, "px",
                    "half side of the search window: tolerates worse predictions, must stay under half the spacing")
          .range(2, 500),
      params::field("centroid_radius_px", &S::centroid_radius_px, "px",
                    "radius of the centroid circle: must hold the blurred dot; larger adds noise")
          .range(1.0, 200.0),
      params::field("peak_sigma_px", &S::peak_sigma_px, "px", "smoothing used only to find the peak").range(0.3, 20.0),
      params::field("min_contrast", &S::min_contrast, "", "smallest smoothed peak contrast (grey levels) to be found")
          .above(0.0),
      params::field("min_contrast_to_noise", &S::min_contrast_to_noise, "",
                    "smallest peak contrast over the window's robust noise sigma to be found")
          .above(0.0),
      params::field("weight_threshold", &S::weight_threshold, "",
                    "share of the peak contrast subtracted from each centroid weight: less tail noise, more edge "
                    "discretisation")
          .range(0.0, 0.9),
      params::field("weight_cap", &S::weight_cap, "",
                    "share of the peak contrast at which a centroid weight stops growing: 1 plain, lower flattens the "
                    "dot's inside against content under it")
          .range(0.0, 1.0),
      params::field("saturation_level", &S::saturation_level, "", "grey level at which a camera pixel is clipped")
          .range(1.0, 255.0),
      params::field("max_saturated_fraction", &S::max_saturated_fraction, "",
                    "share of the dot (or window) that may be clipped before it is washed out")
          .range(0.0, 1.0),
      params::field("min_mass_ratio", &S::min_mass_ratio, "",
                    "integrated contrast below this share of the frame's median dot is refused as occluded")
          .range(0.0, 1.0),
      params::field("min_roundness", &S::min_roundness, "",
                    "minor/major axis of the dot's second moments below which it is refused as occluded")
          .range(0.0, 1.0),
      params::field("min_roundness_ratio", &S::min_roundness_ratio, "",
                    "roundness below this share of the frame's median dot is refused as occluded (partly hidden)")
          .range(0.0, 1.0),
      params::field("converge_px", &S::converge_px, "px", "centroid step below which the iteration has settled")
          .above(0.0)
          .at_most(1.0),
  };
  return table;
}

void DetectionSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(detection_parameters(), *this);
  if (weight_cap <= weight_threshold) {
    errors.push_back("weight_cap = " + std::to_string(weight_cap) + ": must be above weight_threshold (" +
                     std::to_string(weight_threshold) + ")");
  }
  params::throw_if_any(source.empty() ? "mark detection settings" : source, errors);
}

namespace {

double median_of(std::vector<float>& v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

std::vector<DetectedMark> detect_marks(const cv::Mat& frame, const cv::Mat& reference,
                                       const std::vector<Eigen::Vector2d>& predicted_camera_px,
                                       const DetectionSettings& settings) {
  settings.validate();
  std::vector<DetectedMark> out(predicted_camera_px.size());
  const bool frame_ok = !frame.empty() && frame.depth() == CV_8U && (frame.channels() == 1 || frame.channels() == 3);
  const bool reference_ok = reference.empty() || (reference.size() == frame.size() && reference.type() == frame.type());
  if (!frame_ok || !reference_ok) {
    for (auto& m : out) {
      m.outcome = Outcome::failure(Code::invalid_input,
                                   !frame_ok ? "the frame is not a non-empty mono8 or bgr8 image"
                                             : "the reference frame differs from the frame in size or type");
    }
    return out;
  }
  const cv::Mat F = detail::grey_float(frame);
  cv::Mat D = F.clone();
  if (!reference.empty()) D -= detail::grey_float(reference);
  const cv::Rect image_rect(0, 0, F.cols, F.rows);
  const int sr = settings.search_radius_px;
  const double rc = settings.centroid_radius_px;
  const int rc_i = static_cast<int>(std::ceil(rc));

  for (std::size_t i = 0; i < predicted_camera_px.size(); ++i) {
    DetectedMark& m = out[i];
    const Eigen::Vector2d& p = predicted_camera_px[i];
    const std::string name = "mark " + std::to_string(i);
    if (!p.allFinite()) {
      m.outcome = Outcome::failure(Code::invalid_input, name + ": the prediction is not finite");
      continue;
    }
    if (std::abs(p.x()) > 1e6 || std::abs(p.y()) > 1e6) {
      m.outcome = Outcome::failure(Code::insufficient_data, name + ": not found (predicted outside the frame)");
      continue;
    }
    const int cx = static_cast<int>(std::lround(p.x())), cy = static_cast<int>(std::lround(p.y()));
    const cv::Rect window = cv::Rect(cx - sr, cy - sr, 2 * sr + 1, 2 * sr + 1) & image_rect;
    if (window.width < sr + 1 || window.height < sr + 1) {
      m.outcome =
          Outcome::failure(Code::insufficient_data, name + ": not found (the search window is outside the frame)");
      continue;
    }
    // Background and noise from the window's border: the dot is in the middle.
    std::vector<float> border;
    for (int x = window.x; x < window.x + window.width; ++x) {
      border.push_back(D.at<float>(window.y, x));
      border.push_back(D.at<float>(window.y + window.height - 1, x));
    }
    for (int y = window.y + 1; y < window.y + window.height - 1; ++y) {
      border.push_back(D.at<float>(y, window.x));
      border.push_back(D.at<float>(y, window.x + window.width - 1));
    }
    const double background = median_of(border);
    std::vector<float> deviation;
    deviation.reserve(border.size());
    for (float v : border) deviation.push_back(static_cast<float>(std::abs(v - background)));
    // Robust sigma (MAD); at least the quantisation step's sigma.
    const double noise = std::max(1.4826 * median_of(deviation), 1.0 / std::sqrt(12.0));

    // The peak of the smoothed difference, with a margin so the blur sees real pixels.
    const int margin = static_cast<int>(std::ceil(3.0 * settings.peak_sigma_px));
    const cv::Rect padded =
        cv::Rect(window.x - margin, window.y - margin, window.width + 2 * margin, window.height + 2 * margin) &
        image_rect;
    cv::Mat smooth;
    cv::GaussianBlur(D(padded), smooth, cv::Size(0, 0), settings.peak_sigma_px, settings.peak_sigma_px,
                     cv::BORDER_REPLICATE);
    double peak = -1e300;
    cv::Point peak_at(cx, cy);
    for (int y = window.y; y < window.y + window.height; ++y) {
      for (int x = window.x; x < window.x + window.width; ++x) {
        const float v = smooth.at<float>(y - padded.y, x - padded.x);
        if (v > peak) {
          peak = v;
          peak_at = {x, y};
        }
      }
    }
    m.peak_contrast = peak - background;
    m.contrast_to_noise = m.peak_contrast / noise;
    const bool found =
        m.peak_contrast >= settings.min_contrast && m.contrast_to_noise >= settings.min_contrast_to_noise;

    // Clipping: in the dot's circle when found, else anywhere in the window (a washed-out frame
    // shows no difference at all).
    int clipped = 0, counted = 0;
    const cv::Rect clip_area =
        found ? (cv::Rect(peak_at.x - rc_i, peak_at.y - rc_i, 2 * rc_i + 1, 2 * rc_i + 1) & image_rect) : window;
    for (int y = clip_area.y; y < clip_area.y + clip_area.height; ++y) {
      for (int x = clip_area.x; x < clip_area.x + clip_area.width; ++x) {
        if (found && std::hypot(x - peak_at.x, y - peak_at.y) > rc) continue;
        ++counted;
        if (F.at<float>(y, x) >= settings.saturation_level) ++clipped;
      }
    }
    m.saturated_fraction = counted > 0 ? static_cast<double>(clipped) / counted : 0.0;
    if (m.saturated_fraction > settings.max_saturated_fraction) {
      m.outcome = Outcome::failure(
          Code::quality_gate, name + ": washed out (" + std::to_string(static_cast<int>(100 * m.saturated_fraction)) +
                                  " % of the pixels clipped)");
      continue;
    }
    if (!found) {
      m.outcome = Outcome::failure(Code::insufficient_data, name + ": not found (peak contrast " +
                                                                std::to_string(m.peak_contrast) + ", " +
                                                                std::to_string(m.contrast_to_noise) + " x noise)");
      continue;
    }

    // Thresholded centroid in a circle, re-centred until it settles.
    const double threshold = settings.weight_threshold * m.peak_contrast;
    const double cap = settings.weight_cap >= 1.0 ? std::numeric_limits<double>::infinity()
                                                  : (settings.weight_cap - settings.weight_threshold) * m.peak_contrast;
    Eigen::Vector2d c(peak_at.x, peak_at.y);
    bool settled = false, inside = true;
    double mass = 0.0;
    Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
    for (int iteration = 0; iteration < 30 && !settled; ++iteration) {
      const int x0 = static_cast<int>(std::floor(c.x() - rc)), x1 = static_cast<int>(std::ceil(c.x() + rc));
      const int y0 = static_cast<int>(std::floor(c.y() - rc)), y1 = static_cast<int>(std::ceil(c.y() + rc));
      if (x0 < 0 || y0 < 0 || x1 >= F.cols || y1 >= F.rows) {
        inside = false;
        break;
      }
      double sw = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
      for (int y = y0; y <= y1; ++y) {
        const float* row = D.ptr<float>(y);
        for (int x = x0; x <= x1; ++x) {
          const double dx = x - c.x(), dy = y - c.y();
          if (dx * dx + dy * dy > rc * rc) continue;
          const double w = std::min<double>(row[x] - background - threshold, cap);
          if (w <= 0) continue;
          sw += w;
          sx += w * dx;
          sy += w * dy;
          sxx += w * dx * dx;
          syy += w * dy * dy;
          sxy += w * dx * dy;
        }
      }
      if (sw <= 0) break;
      const Eigen::Vector2d step(sx / sw, sy / sw);
      c += step;
      mass = sw;
      second << sxx / sw - step.x() * step.x(), sxy / sw - step.x() * step.y(), sxy / sw - step.x() * step.y(),
          syy / sw - step.y() * step.y();
      settled = step.norm() < settings.converge_px;
    }
    if (!inside) {
      m.outcome = Outcome::failure(Code::insufficient_data, name + ": not found (the dot touches the frame border)");
      continue;
    }
    m.camera_px = c;
    m.mass = mass;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(second);
    const double lo = std::max(eig.eigenvalues()(0), 0.0), hi = eig.eigenvalues()(1);
    m.roundness = hi > 0 ? std::sqrt(lo / hi) : 0.0;
    if (!settled) {
      m.outcome = Outcome::failure(Code::quality_gate, name + ": the centroid did not settle");
    } else if (m.roundness < settings.min_roundness) {
      m.outcome = Outcome::failure(Code::quality_gate,
                                   name + ": occluded (not round: axis ratio " + std::to_string(m.roundness) + ")");
    }
  }

  // Partly hidden dots have less integrated contrast, and are less round, than the frame's others.
  std::vector<float> masses, roundnesses;
  for (const auto& m : out) {
    if (!m.outcome.ok()) continue;
    masses.push_back(static_cast<float>(m.mass));
    roundnesses.push_back(static_cast<float>(m.roundness));
  }
  if (masses.size() >= 3) {
    const double median_mass = median_of(masses);
    const double median_roundness = median_of(roundnesses);
    for (std::size_t i = 0; i < out.size(); ++i) {
      auto& m = out[i];
      if (!m.outcome.ok()) continue;
      if (m.mass < settings.min_mass_ratio * median_mass) {
        m.outcome = Outcome::failure(Code::quality_gate,
                                     "mark " + std::to_string(i) + ": occluded (integrated contrast " +
                                         std::to_string(m.mass / median_mass) + " of the frame's median dot)");
      } else if (m.roundness < settings.min_roundness_ratio * median_roundness) {
        m.outcome = Outcome::failure(Code::quality_gate, "mark " + std::to_string(i) + ": occluded (roundness " +
                                                             std::to_string(m.roundness / median_roundness) +
                                                             " of the frame's median dot)");
      }
    }
  }
  return out;
}

}  // namespace mpar::projection_check
