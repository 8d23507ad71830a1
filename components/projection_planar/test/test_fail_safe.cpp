// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>

#include "mpar/projection_planar/generator.hpp"
#include "pose_fixture.hpp"

namespace mpar::projection_planar {
namespace {

const std::string kParams = MPAR_PARAMS_DIR;

int lit_pixels(const cv::Mat& frame) { return cv::countNonZero(frame.reshape(1)); }

int red_pixels(const cv::Mat& frame) {
  int n = 0;
  for (int y = 0; y < frame.rows; ++y)
    for (int x = 0; x < frame.cols; ++x) {
      const auto& p = frame.at<cv::Vec3b>(y, x);
      n += (p[2] > 200 && p[0] == 0 && p[1] == 0) ? 1 : 0;
    }
  return n;
}

struct Generator : ::testing::Test {
  FailSafeSettings settings;
  PlanarProjectionGenerator make(const FailSafeSettings& s) {
    return PlanarProjectionGenerator(load_content(kParams + "/content_planar.yaml"),
                                     planar_pose::load_camera_info(kParams + "/calibration/projector.yaml"),
                                     WarpSettings{}, s);
  }
};

}  // namespace

TEST_F(Generator, FreshPoseShowsContentStalePoseGoesDarkAndRecovers) {
  auto gen = make(settings);
  cv::Mat frame;
  GeneratedFrame out = gen.generate(test::pose_facing_wall(10.0), 10.03, frame);
  EXPECT_EQ(out.outcome.code, Code::ok) << out.outcome.to_string();
  EXPECT_EQ(out.stats.items_drawn, 4);
  EXPECT_GT(lit_pixels(frame), 10000);

  // Pose older than max_pose_age_s (0.15 s): completely dark, with the reason.
  out = gen.generate(test::pose_facing_wall(10.0), 10.0 + settings.max_pose_age_s + 0.01, frame);
  EXPECT_EQ(out.outcome.code, Code::stale) << out.outcome.to_string();
  EXPECT_FALSE(out.content_shown());
  EXPECT_EQ(frame.size(), cv::Size(1920, 1080));
  EXPECT_EQ(lit_pixels(frame), 0);

  // A new pose brings the content back.
  out = gen.generate(test::pose_facing_wall(11.0), 11.01, frame);
  EXPECT_EQ(out.outcome.code, Code::ok) << out.outcome.to_string();
  EXPECT_GT(lit_pixels(frame), 10000);
}

TEST_F(Generator, LostDegradedMissingAndInvalidPoses) {
  auto gen = make(settings);
  cv::Mat frame;
  PoseInput lost = test::pose_facing_wall(5.0);
  // The tracker's own code comes through.
  lost.outcome = Outcome::failure(Code::insufficient_data, "no tags of the map visible");
  GeneratedFrame out = gen.generate(lost, 5.0, frame);
  EXPECT_EQ(out.outcome.code, Code::insufficient_data) << out.outcome.to_string();
  EXPECT_FALSE(out.content_shown());
  EXPECT_EQ(lit_pixels(frame), 0);

  EXPECT_EQ(gen.generate(PoseInput{}, 5.0, frame).outcome.code, Code::not_initialised);
  EXPECT_EQ(lit_pixels(frame), 0);

  // A degraded pose is shown, as degraded; with allow_degraded off it is withheld.
  PoseInput degraded = test::pose_facing_wall(5.0);
  degraded.outcome = Outcome::failure(Code::degraded, "pose jump");
  out = gen.generate(degraded, 5.0, frame);
  EXPECT_EQ(out.outcome.code, Code::degraded) << out.outcome.to_string();
  EXPECT_TRUE(out.content_shown());
  EXPECT_GT(lit_pixels(frame), 10000);
  FailSafeSettings strict = settings;
  strict.allow_degraded = false;
  auto strict_gen = make(strict);
  out = strict_gen.generate(degraded, 5.0, frame);
  EXPECT_EQ(out.outcome.code, Code::quality_gate) << out.outcome.to_string();
  EXPECT_EQ(lit_pixels(frame), 0);

  PoseInput future = test::pose_facing_wall(6.0);
  EXPECT_EQ(gen.generate(future, 5.0, frame).outcome.code, Code::stale);

  PoseInput nan = test::pose_facing_wall(5.0);
  nan.T_world_projector.translation().x() = std::nan("");
  EXPECT_EQ(gen.generate(nan, 5.0, frame).outcome.code, Code::invalid_input);

  PoseInput nan_stamp = test::pose_facing_wall(std::nan(""));
  EXPECT_EQ(gen.generate(nan_stamp, 5.0, frame).outcome.code, Code::invalid_input);

  PoseInput skewed = test::pose_facing_wall(5.0);
  skewed.T_world_projector.linear()(0, 1) = 0.2;
  EXPECT_EQ(gen.generate(skewed, 5.0, frame).outcome.code, Code::invalid_input);

  PoseInput too_far = test::pose_facing_wall(5.0);
  too_far.T_world_projector.translation().z() = 9.0;
  out = gen.generate(too_far, 5.0, frame);
  EXPECT_EQ(out.outcome.code, Code::quality_gate) << out.outcome.to_string();
  EXPECT_GT(out.stats.max_depth_m, settings.max_content_depth_m);

  PoseInput behind = test::pose_facing_wall(5.0);
  behind.T_world_projector.translation().z() = -1.2;  // behind the wall, facing away from it
  out = gen.generate(behind, 5.0, frame);
  EXPECT_FALSE(out.content_shown()) << out.outcome.to_string();
  EXPECT_EQ(lit_pixels(frame), 0);
}

TEST_F(Generator, MarkerFallbackShowsRedTrackingLostOnly) {
  FailSafeSettings marker = settings;
  marker.fallback = "marker";
  auto gen = make(marker);
  cv::Mat frame;
  const GeneratedFrame out = gen.generate(test::pose_facing_wall(1.0), 3.0, frame);
  EXPECT_EQ(out.outcome.code, Code::stale);
  const int red = red_pixels(frame);
  EXPECT_GT(red, 20000);            // border and text
  EXPECT_LT(red, 1920 * 1080 / 5);  // mostly dark
  // Nothing but red: no content colours leak.
  std::vector<cv::Mat> ch;
  cv::split(frame, ch);
  EXPECT_EQ(cv::countNonZero(ch[0]), 0);
  EXPECT_EQ(cv::countNonZero(ch[1]), 0);
}

TEST(FailSafeSettings, ValidateCollectsEveryViolation) {
  FailSafeSettings s;
  s.max_pose_age_s = 0;
  s.min_content_depth_m = -1;
  s.fallback = "blink";
  try {
    s.validate("projection.yaml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    for (const char* k :
         {"projection.yaml", "max_pose_age_s = 0.0", "min_content_depth_m = -1.0", "fallback = \"blink\""}) {
      EXPECT_NE(msg.find(k), std::string::npos) << k << " in " << msg;
    }
  }
  EXPECT_THROW(FailSafePolicy{s}, std::invalid_argument);
}

}  // namespace mpar::projection_planar
