// SPDX-License-Identifier: Apache-2.0
#include "mpar/apriltag_detector/tag_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace mpar::apriltag {

void TagPredictor::reset() {
  tracks_.clear();
  observed_ = false;
  last_stamp_s_ = 0.0;
}

void TagPredictor::observe(double stamp_s, const std::vector<Detection>& detections) {
  if (observed_ && stamp_s < last_stamp_s_) reset();
  std::map<int, Track> next;
  for (const auto& d : detections) {
    // Two tags of one id in a frame (a duplicate print): a velocity between them means nothing;
    // the first is kept without one, the other is left to the full frames.
    Track t;
    t.stamp_s = stamp_s;
    t.corners_px = d.corners_px;
    if (const auto it = tracks_.find(d.id); it != tracks_.end() && next.count(d.id) == 0) {
      const double dt_s = stamp_s - it->second.stamp_s;
      if (dt_s > 0.0) {
        t.has_velocity = true;
        for (int k = 0; k < 4; ++k) t.velocity_px_per_s[k] = (d.corners_px[k] - it->second.corners_px[k]) / dt_s;
      } else if (dt_s == 0.0) {  // the same frame again: keep what was known
        t.has_velocity = it->second.has_velocity;
        t.velocity_px_per_s = it->second.velocity_px_per_s;
      }
    }
    if (!next.emplace(d.id, t).second) next[d.id].has_velocity = false;
  }
  tracks_ = std::move(next);
  last_stamp_s_ = stamp_s;
  observed_ = true;
}

std::vector<PredictedTag> TagPredictor::predict(double stamp_s, const WindowSettings& settings) const {
  std::vector<PredictedTag> out;
  if (!observed_ || stamp_s < last_stamp_s_ || stamp_s - last_stamp_s_ > settings.max_prediction_age_s) return out;
  for (const auto& [id, t] : tracks_) {
    PredictedTag p;
    p.id = id;
    p.corners_px = t.corners_px;
    if (t.has_velocity) {
      const double dt_s = stamp_s - t.stamp_s;
      double moved_px = 0.0;
      for (int k = 0; k < 4; ++k) {
        const cv::Point2d step = t.velocity_px_per_s[k] * dt_s;
        p.corners_px[k] += step;
        moved_px = std::max(moved_px, std::hypot(step.x, step.y));
      }
      p.extra_margin_px = settings.speed_margin_gain * moved_px;
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace mpar::apriltag
