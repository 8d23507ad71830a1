// SPDX-License-Identifier: Apache-2.0
#include <cmath>
#include <stdexcept>

#include "mpar/planar_pose/pose_estimator.hpp"

namespace mpar::planar_pose {

std::optional<PoseMethod> parse_pose_method(const std::string& name) {
  if (name == "homography") return PoseMethod::homography;
  if (name == "refined") return PoseMethod::refined;
  return std::nullopt;
}

const char* to_string(PoseMethod method) { return method == PoseMethod::homography ? "homography" : "refined"; }

const params::Table<PoseSettings>& pose_parameters() {
  using S = PoseSettings;
  // Upper bounds are far beyond any useful value: they keep infinities out.
  static const params::Table<S> table = {
      params::field("method", &S::method, "",
                    "refined: IPPE + robust LM on all corners; homography: the paper's DLT and decomposition")
          .one_of({"refined", "homography"}),
      params::field("min_tags", &S::min_tags, "", "fewer usable tags: no pose (insufficient_data)")
          .range(1, 1000)
          .live(),
      params::field("min_tags_ok", &S::min_tags_ok, "", "fewer usable tags: degraded (>= min_tags)")
          .range(1, 1000)
          .live(),
      params::field("max_rms_px", &S::max_rms_px, "px", "reprojection RMS above this: no pose (quality_gate)")
          .above(0.0)
          .at_most(1000.0)
          .live(),
      params::field("warn_rms_px", &S::warn_rms_px, "px", "reprojection RMS above this: degraded (<= max_rms_px)")
          .above(0.0)
          .at_most(1000.0)
          .live(),
      params::field("max_jump_m", &S::max_jump_m, "m", "a camera move larger than this within jump_window_s: degraded")
          .above(0.0)
          .at_most(100.0)
          .live(),
      params::field("max_jump_rad", &S::max_jump_rad, "rad",
                    "a camera turn larger than this within jump_window_s: degraded")
          .above(0.0)
          .at_most(7.0)
          .live(),
      params::field("jump_window_s", &S::jump_window_s, "s", "poses further apart in time are not compared for a jump")
          .range(0.0, 100.0)
          .live(),
      params::field("covariance_min_sigma_px", &S::covariance_min_sigma_px, "px",
                    "floor of the corner sigma in the covariance: a near-perfect fit does not claim certainty")
          .above(0.0)
          .at_most(1000.0)
          .live(),
      params::field("border_margin_px", &S::border_margin_px, "px",
                    "tags with a corner this close to the image border are rejected (cut tags; 0 = off)")
          .range(0.0, 1000.0)
          .live(),
      params::field("huber_delta_px", &S::huber_delta_px, "px",
                    "refined: Huber threshold on a corner's residual (0 = least squares)")
          .range(0.0, 1000.0)
          .live(),
      params::field("outlier_factor", &S::outlier_factor, "",
                    "refined: corners above outlier_factor x the median residual are dropped and the pose solved "
                    "again (>= 1, 0 = off)")
          .range(0.0, 1000.0)
          .live(),
      params::field("outlier_min_px", &S::outlier_min_px, "px",
                    "refined: the outlier test never drops a corner below this")
          .range(0.0, 1000.0)
          .live(),
  };
  return table;
}

void PoseSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(pose_parameters(), *this);
  if (min_tags_ok < min_tags) {
    errors.push_back("min_tags_ok = " + std::to_string(min_tags_ok) + ": must be >= min_tags (" +
                     std::to_string(min_tags) + ")");
  }
  if (std::isfinite(warn_rms_px) && std::isfinite(max_rms_px) && warn_rms_px > max_rms_px) {
    errors.push_back("warn_rms_px = " + params::to_string(warn_rms_px) + ": must be <= max_rms_px (" +
                     params::to_string(max_rms_px) + ")");
  }
  if (std::isfinite(outlier_factor) && outlier_factor > 0.0 && outlier_factor < 1.0) {
    errors.push_back("outlier_factor = " + params::to_string(outlier_factor) +
                     ": must be >= 1 (times the median residual) or 0 (off)");
  }
  params::throw_if_any(source, errors);
}

}  // namespace mpar::planar_pose
