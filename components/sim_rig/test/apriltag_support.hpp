// SPDX-License-Identifier: Apache-2.0
#pragma once

// libapriltag on a simulated camera image, for the sim_rig tests.

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Core>
#include <vector>

namespace mpar::sim_rig::test {

struct Detection {
  int id;
  Eigen::Vector2d corners[4];  ///< apriltag's convention: pixel centres at +0.5 from OpenCV's
};

/// tag36h11 detections in a BGR image. quad_decimate 1 and quad_sigma 0 (the defaults) give the
/// most accurate corners; decimate 2 with sigma 0.8 is what the pipelines run on the simulator.
inline std::vector<Detection> detect_tag36h11(const cv::Mat& bgr, float quad_decimate = 1.0F, float quad_sigma = 0.0F) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  apriltag_family_t* family = tag36h11_create();
  apriltag_detector_t* detector = apriltag_detector_create();
  apriltag_detector_add_family(detector, family);
  detector->quad_decimate = quad_decimate;
  detector->quad_sigma = quad_sigma;
  detector->nthreads = 2;
  detector->refine_edges = 1;
  image_u8_t image{grey.cols, grey.rows, static_cast<int32_t>(grey.step), grey.data};
  zarray_t* found = apriltag_detector_detect(detector, &image);
  std::vector<Detection> out;
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(found, i, &det);
    Detection d{det->id, {}};
    for (int k = 0; k < 4; ++k) d.corners[k] = Eigen::Vector2d(det->p[k][0], det->p[k][1]);
    out.push_back(d);
  }
  apriltag_detections_destroy(found);
  apriltag_detector_destroy(detector);
  tag36h11_destroy(family);
  return out;
}

}  // namespace mpar::sim_rig::test
