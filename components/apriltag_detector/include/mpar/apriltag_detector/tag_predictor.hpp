// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <vector>

#include "mpar/apriltag_detector/detector.hpp"

namespace mpar::apriltag {

/// Predicts where the tags of the last frame are in the next one, for Detector::detect's
/// windows: each corner moves on at its image velocity over the last two frames that saw the tag
/// (a moving rig keeps its tags inside the windows), and the padding grows with the predicted
/// displacement. Only the tags of the last observed frame are predicted (a tag that a full frame
/// did not find is gone, predicting it would force a fallback on every frame). Not thread-safe.
class TagPredictor {
 public:
  /// Records the detections of the frame stamped `stamp_s` (the camera stamp, any mode). A stamp
  /// before the last one (a restarted clock or bag) forgets the history first.
  void observe(double stamp_s, const std::vector<Detection>& detections);

  /// The tags expected at `stamp_s`; empty when nothing was observed, the last observation is
  /// older than settings.max_prediction_age_s, or `stamp_s` is before it.
  std::vector<PredictedTag> predict(double stamp_s, const WindowSettings& settings) const;

  /// Forgets every observation.
  void reset();

 private:
  struct Track {
    double stamp_s = 0.0;
    std::array<cv::Point2d, 4> corners_px;
    bool has_velocity = false;
    std::array<cv::Point2d, 4> velocity_px_per_s;
  };
  std::map<int, Track> tracks_;  // by id: the tags of the last observed frame
  double last_stamp_s_ = 0.0;
  bool observed_ = false;
};

}  // namespace mpar::apriltag
