// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include <mpar/testing/synthetic_tag.hpp>

#include "mpar/apriltag_detector/detector.hpp"
#include "mpar/apriltag_detector/overlay.hpp"

namespace mpar::apriltag {
namespace {

using testing::SyntheticTag;

// A mildly perspective quad (~150 px) in a 640x480 image, apriltag corner order.
std::array<cv::Point2d, 4> quad_at(double cx, double cy, double half, double skew) {
  return {cv::Point2d(cx - half + skew, cy + half), cv::Point2d(cx + half + 0.37, cy + half - skew),
          cv::Point2d(cx + half - skew, cy - half + 0.21), cv::Point2d(cx - half - 0.43, cy - half + skew)};
}

SyntheticTag make_tag(const std::string& family, int id, const std::array<cv::Point2d, 4>& quad) {
  SyntheticTag tag;
  tag.family = family;
  tag.id = id;
  tag.H_px_cells = testing::homography_for_corners(family, quad);
  return tag;
}

double max_corner_error(const Detection& det, const std::array<cv::Point2d, 4>& truth) {
  double worst = 0.0;
  for (int k = 0; k < 4; ++k) worst = std::max(worst, cv::norm(det.corners_px[k] - truth[k]));
  return worst;
}

DetectorSettings precise_settings(const std::string& family = "tag36h11") {
  DetectorSettings s;
  s.family = family;
  s.quad_decimate = 1.0;
  s.quad_sigma_px = 0.0;
  s.adaptive_decimation = false;  // the same detector sees several images
  return s;
}

}  // namespace

TEST(Detector, SyntheticTagCornersWithin0p3PxOfTruth) {
  Detector detector(precise_settings());
  for (int trial = 0; trial < 4; ++trial) {
    const auto quad = quad_at(300.0 + 13.3 * trial, 240.0 - 7.7 * trial, 70.0 + 5 * trial, 6.0 * trial);
    const SyntheticTag tag = make_tag("tag36h11", 3 + trial, quad);
    const cv::Mat image = testing::render_tags({640, 480}, {tag});
    const DetectResult result = detector.detect(image, "mono8");
    ASSERT_TRUE(result.outcome.ok()) << result.outcome.detail;
    ASSERT_EQ(result.detections.size(), 1u);
    const Detection& det = result.detections[0];
    EXPECT_EQ(det.id, 3 + trial);
    EXPECT_EQ(det.family, "tag36h11");
    EXPECT_EQ(det.hamming, 0);
    EXPECT_GT(det.decision_margin, 50.0);
    EXPECT_LT(max_corner_error(det, testing::expected_corners(tag)), 0.3) << "trial " << trial;
  }
}

TEST(Detector, HalfPixelOffsetIsRemoved) {
  // libapriltag reports corners +0.5 px from OpenCV's pixel-centre convention (docs/frames.md).
  Detector detector(precise_settings());
  double sum_dx = 0.0, sum_dy = 0.0;
  int n = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const auto quad = quad_at(320.0 + 11.1 * trial, 230.0 + 3.3 * trial, 90.0, 3.0 * trial);
    const SyntheticTag tag = make_tag("tag36h11", trial, quad);
    const DetectResult result = detector.detect(testing::render_tags({640, 480}, {tag}), "mono8");
    ASSERT_TRUE(result.outcome.ok() && result.detections.size() == 1u);
    const auto truth = testing::expected_corners(tag);
    for (int k = 0; k < 4; ++k) {
      sum_dx += result.detections[0].corners_px[k].x - truth[k].x;
      sum_dy += result.detections[0].corners_px[k].y - truth[k].y;
      ++n;
    }
  }
  // With the correction the mean bias is near zero; without it, it would be +0.5 px.
  EXPECT_NEAR(sum_dx / n, 0.0, 0.1);
  EXPECT_NEAR(sum_dy / n, 0.0, 0.1);
}

TEST(Detector, HomographyMapsTagSquareToCorners) {
  Detector detector(precise_settings());
  const SyntheticTag tag = make_tag("tag36h11", 7, quad_at(320, 240, 80, 5));
  const DetectResult result = detector.detect(testing::render_tags({640, 480}, {tag}), "mono8");
  ASSERT_TRUE(result.outcome.ok() && result.detections.size() == 1u);
  const Detection& det = result.detections[0];
  // Tag square coordinates are y down as printed, so bottom-left is (-1, +1).
  const cv::Point2d square[4] = {{-1, 1}, {1, 1}, {1, -1}, {-1, -1}};
  for (int k = 0; k < 4; ++k) {
    const cv::Vec3d q = det.homography * cv::Vec3d(square[k].x, square[k].y, 1.0);
    EXPECT_NEAR(q[0] / q[2], det.corners_px[k].x, 0.05) << k;
    EXPECT_NEAR(q[1] / q[2], det.corners_px[k].y, 0.05) << k;
  }
  const cv::Vec3d c = det.homography * cv::Vec3d(0, 0, 1);
  EXPECT_NEAR(c[0] / c[2], det.centre_px.x, 1e-6);
  EXPECT_NEAR(c[1] / c[2], det.centre_px.y, 1e-6);
}

TEST(Detector, ManyTagsDecimatedWithNoise) {
  DetectorSettings s;  // defaults (first frame: decimate 1, sigma 0)
  Detector detector(s);
  std::vector<SyntheticTag> tags;
  for (int id = 0; id < 14; ++id) {
    const double cx = 120.0 + 170.0 * (id % 7), cy = 250.0 + 220.0 * (id / 7);
    tags.push_back(make_tag("tag36h11", id, quad_at(cx, cy, 60.0, 2.0)));
  }
  cv::Mat image = testing::render_tags({1280, 720}, tags);
  cv::Mat noise(image.size(), CV_16SC1);
  cv::RNG rng(42);
  rng.fill(noise, cv::RNG::NORMAL, 0, 4);
  cv::Mat noisy;
  image.convertTo(noisy, CV_16SC1);
  noisy += noise;
  noisy.convertTo(image, CV_8UC1);
  const DetectResult result = detector.detect(image, "mono8");
  ASSERT_TRUE(result.outcome.ok()) << result.outcome.detail;
  ASSERT_EQ(result.detections.size(), 14u);
  for (const auto& det : result.detections) {
    ASSERT_GE(det.id, 0);
    ASSERT_LT(det.id, 14);
    EXPECT_LT(max_corner_error(det, testing::expected_corners(tags[det.id])), 0.5) << det.id;
  }
}

TEST(Detector, OtherFamiliesAreDetected) {
  for (const std::string family : {"tag25h9", "tag16h5", "tagStandard41h12"}) {
    Detector detector(precise_settings(family));
    const SyntheticTag tag = make_tag(family, 2, quad_at(320, 240, 90, 4));
    const DetectResult result = detector.detect(testing::render_tags({640, 480}, {tag}), "mono8");
    ASSERT_TRUE(result.outcome.ok()) << result.outcome.detail;
    ASSERT_EQ(result.detections.size(), 1u) << family;
    EXPECT_EQ(result.detections[0].id, 2) << family;
    EXPECT_EQ(result.detections[0].family, family);
    EXPECT_LT(max_corner_error(result.detections[0], testing::expected_corners(tag)), 0.3) << family;
  }
}

TEST(Detector, ColourEncodingsGiveSameCorners) {
  Detector detector(precise_settings());
  const SyntheticTag tag = make_tag("tag36h11", 11, quad_at(330, 250, 75, 3));
  const cv::Mat mono = testing::render_tags({640, 480}, {tag});
  cv::Mat bgr;
  cv::cvtColor(mono, bgr, cv::COLOR_GRAY2BGR);
  const DetectResult a = detector.detect(mono, "mono8");
  const DetectResult b = detector.detect(bgr, "bgr8");
  const DetectResult c = detector.detect(bgr, "rgb8");
  ASSERT_TRUE(a.outcome.ok() && b.outcome.ok() && c.outcome.ok());
  ASSERT_EQ(a.detections.size(), 1u);
  ASSERT_EQ(b.detections.size(), 1u);
  ASSERT_EQ(c.detections.size(), 1u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(cv::norm(a.detections[0].corners_px[k] - b.detections[0].corners_px[k]), 0.0, 1e-9);
    EXPECT_NEAR(cv::norm(a.detections[0].corners_px[k] - c.detections[0].corners_px[k]), 0.0, 1e-9);
  }
}

TEST(Detector, WrongEncodingIsAnErrorResultNotACrash) {
  Detector detector(DetectorSettings{});
  const cv::Mat mono(480, 640, CV_8UC1, cv::Scalar(255));
  const cv::Mat bgr(480, 640, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Mat mono16(480, 640, CV_16UC1, cv::Scalar(1000));

  // Each bad frame is invalid_input; the detail names the rule (e.g. "unsupported encoding 'mono16'").
  for (const auto& [image, encoding] : std::vector<std::pair<cv::Mat, std::string>>{{mono, "mono16"},
                                                                                    {mono, "yuv422"},
                                                                                    {bgr, "mono8"},
                                                                                    {mono, "bgr8"},
                                                                                    {mono16, "mono8"},
                                                                                    {cv::Mat(), "mono8"}}) {
    const DetectResult bad = detector.detect(image, encoding);
    EXPECT_EQ(bad.outcome.code, Code::invalid_input) << encoding << ": " << bad.outcome.to_string();
    EXPECT_FALSE(bad.outcome.detail.empty());
    EXPECT_TRUE(bad.detections.empty());
  }

  DetectResult r;
  // Still works after bad frames.
  r = detector.detect(mono, "mono8");
  EXPECT_TRUE(r.outcome.ok());
  EXPECT_TRUE(r.detections.empty());
}

TEST(Detector, NonContinuousRoiIsHandled) {
  Detector detector(precise_settings());
  const SyntheticTag tag = make_tag("tag36h11", 4, quad_at(320, 240, 80, 2));
  const cv::Mat full = testing::render_tags({640, 480}, {tag});
  const cv::Mat roi = full(cv::Rect(100, 50, 440, 380));
  ASSERT_FALSE(roi.isContinuous());
  const DetectResult r = detector.detect(roi, "mono8");
  ASSERT_TRUE(r.outcome.ok());
  ASSERT_EQ(r.detections.size(), 1u);
  auto truth = testing::expected_corners(tag);
  for (auto& p : truth) p -= cv::Point2d(100, 50);
  EXPECT_LT(max_corner_error(r.detections[0], truth), 0.3);
}

TEST(DetectorSettings, ValidateCollectsEveryViolation) {
  DetectorSettings s;
  s.family = "tag99h1";
  s.quad_decimate = 0.5;
  s.nthreads = 0;
  s.quad_sigma_px = std::nan("");
  s.max_hamming = 4;
  s.decode_sharpening = -1;
  try {
    s.validate("params/apriltag.yaml");
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    for (const char* key : {"params/apriltag.yaml", "family", "quad_decimate", "nthreads", "quad_sigma_px",
                            "max_hamming", "decode_sharpening"}) {
      EXPECT_NE(msg.find(key), std::string::npos) << key << " missing in: " << msg;
    }
  }
  EXPECT_THROW(Detector{s}, std::invalid_argument);
  EXPECT_NO_THROW(DetectorSettings{}.validate());
}

TEST(Overlay, DrawsOnCopyOfInput) {
  Detector detector(precise_settings());
  const SyntheticTag tag = make_tag("tag36h11", 1, quad_at(320, 240, 80, 0));
  const cv::Mat mono = testing::render_tags({640, 480}, {tag});
  const DetectResult r = detector.detect(mono, "mono8");
  ASSERT_TRUE(r.outcome.ok() && r.detections.size() == 1u);
  const cv::Mat overlay = make_overlay(mono, "mono8", r.detections);
  ASSERT_EQ(overlay.type(), CV_8UC3);
  ASSERT_EQ(overlay.size(), mono.size());
  const cv::Point corner(cvRound(r.detections[0].corners_px[0].x), cvRound(r.detections[0].corners_px[0].y));
  const cv::Vec3b px = overlay.at<cv::Vec3b>(corner);
  EXPECT_NE(px[0], px[1]);  // coloured, so drawn
  EXPECT_TRUE(make_overlay(mono, "mono16", r.detections).empty());
}

}  // namespace mpar::apriltag
