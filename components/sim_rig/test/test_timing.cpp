// SPDX-License-Identifier: Apache-2.0
// The sim's time model: exposure sample times, the projector timeline (refresh quantisation, lag,
// replacement, the boundary float case, order, bounds), and the SimRig's exposure: a blurred frame
// is the mean of its sub-frames, exposure 0 is the instantaneous render, and a projector change
// inside an exposure lights the wall by the fraction of the exposure after it.
#include <mpar/sim_rig/sim_rig.hpp>
#include <mpar/sim_rig/timing.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace mpar::sim_rig {
namespace {

TEST(ExposureSampleTimes, MidpointsOfEqualSubIntervals) {
  CameraTiming c;
  c.exposure_s = 0.01;
  c.exposure_samples = 5;
  const auto t = exposure_sample_times_s(1.0, c);
  ASSERT_EQ(t.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(t[static_cast<std::size_t>(i)], 0.996 + 0.002 * i, 1e-12) << i;
  c.exposure_samples = 1;
  EXPECT_EQ(exposure_sample_times_s(1.0, c), std::vector<double>{1.0});
  c.exposure_samples = 5;
  c.exposure_s = 0.0;  // instantaneous: one render at the stamp
  EXPECT_EQ(exposure_sample_times_s(2.5, c), std::vector<double>{2.5});
}

TEST(ProjectorTimeline, LatchesAtTheNextRefreshAndAddsTheLag) {
  ProjectorTimeline tl(ProjectorTiming{60.0, 0.0});
  const SubmitResult a = tl.submit(1, 0.010);
  EXPECT_DOUBLE_EQ(a.latched_s, 1.0 / 60.0);
  EXPECT_DOUBLE_EQ(a.shown_from_s, 1.0 / 60.0);
  EXPECT_FALSE(a.replaced_key.has_value());
  EXPECT_FALSE(tl.shown_at(0.016).has_value());
  EXPECT_EQ(tl.shown_at(1.0 / 60.0), std::optional<std::uint64_t>(1));
  tl.submit(2, 0.020);
  EXPECT_EQ(tl.shown_at(0.030), std::optional<std::uint64_t>(1));
  EXPECT_EQ(tl.shown_at(2.0 / 60.0), std::optional<std::uint64_t>(2));
  EXPECT_EQ(tl.shown_at(10.0), std::optional<std::uint64_t>(2));  // stays until replaced

  ProjectorTimeline lagged(ProjectorTiming{120.0, 0.025});
  const SubmitResult b = lagged.submit(7, 0.001);
  EXPECT_DOUBLE_EQ(b.latched_s, 1.0 / 120.0);
  EXPECT_DOUBLE_EQ(b.shown_from_s, 1.0 / 120.0 + 0.025);
  EXPECT_FALSE(lagged.shown_at(0.030).has_value());
  EXPECT_EQ(lagged.shown_at(0.034), std::optional<std::uint64_t>(7));
}

TEST(ProjectorTimeline, TwoFramesInOneRefreshDropTheFirst) {
  ProjectorTimeline tl(ProjectorTiming{60.0, 0.005});
  tl.submit(1, 0.001);
  const SubmitResult r = tl.submit(2, 0.010);  // same boundary 1/60
  ASSERT_TRUE(r.replaced_key.has_value());
  EXPECT_EQ(*r.replaced_key, 1u);
  EXPECT_EQ(tl.dropped(), 1u);
  EXPECT_FALSE(tl.holds(1));
  tl.submit(3, 0.020);  // next boundary: 2 is shown for one refresh
  EXPECT_EQ(tl.shown_at(1.0 / 60.0 + 0.006), std::optional<std::uint64_t>(2));
  tl.submit(4, 0.05);
  const auto done = tl.take_finished(1.0);
  ASSERT_EQ(done.size(), 2u);  // 2 and 3; 1 was never shown, 4 is still on the wall
  EXPECT_EQ(done[0].key, 2u);
  EXPECT_DOUBLE_EQ(done[0].published_s, 0.010);
  EXPECT_DOUBLE_EQ(done[0].shown_from_s, 1.0 / 60.0 + 0.005);
  EXPECT_DOUBLE_EQ(done[0].shown_until_s, 2.0 / 60.0 + 0.005);
  EXPECT_EQ(done[1].key, 3u);
  EXPECT_DOUBLE_EQ(done[1].shown_until_s, 3.0 / 60.0 + 0.005);  // 0.05 s is on the boundary 3 / 60
  EXPECT_TRUE(tl.take_finished(1.0).empty());                   // each interval once
  EXPECT_EQ(tl.dropped(), 1u);
}

TEST(ProjectorTimeline, IntervalsFinishOnlyWhenTheSuccessorIsOnTheWall) {
  ProjectorTimeline tl(ProjectorTiming{60.0, 0.010});
  tl.submit(1, 0.0);
  tl.submit(2, 0.030);  // latched 2/60, shown from 2/60 + 0.010 = 0.04333
  EXPECT_TRUE(tl.take_finished(0.043).empty());
  const auto done = tl.take_finished(0.044);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].key, 1u);
  EXPECT_DOUBLE_EQ(done[0].shown_from_s, 0.010);
}

TEST(ProjectorTimeline, AFramePublishedOnABoundaryIsLatchedThere) {
  // 31 / 30 * 60 is 62.00000000000001 in double: without the tolerance it would wait a refresh.
  ProjectorTimeline tl(ProjectorTiming{60.0, 0.0});
  const double t = 31.0 / 30.0;
  ASSERT_GT(t * 60.0, 62.0);
  EXPECT_DOUBLE_EQ(tl.submit(1, t).latched_s, 62.0 / 60.0);
  EXPECT_EQ(tl.shown_at(t), std::optional<std::uint64_t>(1));
  EXPECT_DOUBLE_EQ(tl.submit(2, 63.0 / 60.0 + 5e-10).latched_s, 63.0 / 60.0);  // within 1e-9 s
  EXPECT_DOUBLE_EQ(tl.submit(3, 64.0 / 60.0 + 2e-9).latched_s, 65.0 / 60.0);   // beyond it
}

TEST(ProjectorTimeline, OutOfOrderFramesAreRefusedNamingBothTimes) {
  ProjectorTimeline tl;
  tl.submit(1, 0.5);
  tl.submit(2, 0.5);  // the same time is in order
  try {
    tl.submit(3, 0.4);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("0.400000000 s"), std::string::npos) << what;
    EXPECT_NE(what.find("0.500000000 s"), std::string::npos) << what;
  }
  EXPECT_THROW(tl.submit(4, std::nan("")), std::invalid_argument);
  EXPECT_THROW(ProjectorTimeline(ProjectorTiming{0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(ProjectorTimeline(ProjectorTiming{60.0, -0.001}), std::invalid_argument);
}

// Defaults reproduce lock-step: the answer to camera step k (published at t_k, no delays) is what
// step k + 1 sees, at 30 Hz (stamps on refresh boundaries) and at 7 Hz (between them).
TEST(ProjectorTimeline, ZeroDelaysGiveLockStep) {
  for (const double rate_hz : {30.0, 7.0, 60.0}) {
    ProjectorTimeline tl;
    for (std::uint64_t k = 0; k < 2000; ++k) {
      const double t_k = static_cast<double>(k) / rate_hz;
      if (k > 0) {
        ASSERT_EQ(tl.shown_at(t_k), std::optional<std::uint64_t>(k - 1)) << rate_hz << " Hz step " << k;
      }
      tl.submit(k, t_k);
      tl.take_finished(t_k);
    }
    EXPECT_EQ(tl.dropped(), 0u) << rate_hz;
  }
}

TEST(ProjectorTimeline, HistoryIsBounded) {
  ProjectorTimeline tl(ProjectorTiming{60.0, 0.0}, 1.0);
  for (std::uint64_t k = 0; k < 6000; ++k) tl.submit(k, static_cast<double>(k) / 60.0);
  // 1 s of 60 Hz frames plus the one on the wall; nothing was taken, so the forgotten ones count.
  EXPECT_LE(tl.size(), 62u);
  EXPECT_GE(tl.unreported(), 5900u);
  EXPECT_THROW(tl.shown_at(10.0), std::out_of_range);
  EXPECT_EQ(tl.shown_at(99.5), std::optional<std::uint64_t>(5970));
  tl.clear();
  EXPECT_EQ(tl.size(), 0u);
  EXPECT_FALSE(tl.shown_at(0.0).has_value());
}

// ---- SimRig exposure ----

SceneDescription planar_scene() { return load_scene(test::params_file("scene_planar_wall.yaml")); }

bool bit_identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

cv::Mat projector_pattern(const RigDescription& rig) {
  const auto& kp = rig.truth.projector;
  cv::Mat f(kp.height, kp.width, CV_8UC3, cv::Scalar::all(20));
  for (int i = 0; i < 8; ++i) {
    cv::rectangle(f, cv::Rect(150 + 210 * i, 150 + 90 * i, 120, 300), cv::Scalar(60 + 20 * i, 230, 255 - 25 * i),
                  cv::FILLED);
  }
  return f;
}

// A camera moving along the wall at 0.5 m/s (a lateral motion segment, cruising from 0.5 s to 0.8 s).
RigDescription moving_rig() {
  RigDescription rig = test::noise_free_rig();
  rig.trajectory.type = TrajectoryType::motion;
  rig.trajectory.anchor = TrajectoryAnchor::camera;
  rig.trajectory.motion.T_world_start = render::look_at({0.0, 0.0, 1.2}, {0.0, 0.0, 0.0}, {0, 1, 0});
  MotionSegment lateral;
  lateral.kind = MotionKind::lateral;
  lateral.name = "lateral_0.5";
  lateral.speed_mps = 0.5;
  lateral.accel_mps2 = 1.0;
  lateral.travel_m = 0.8;
  lateral.repetitions = 1;
  rig.trajectory.motion.segments = {lateral};
  return rig;
}

TEST(SimRigExposure, BlurredFrameIsTheMeanOfItsSubFrames) {
  const RigDescription rig = moving_rig();
  SimRigOptions blurred;
  blurred.render_depth = false;
  blurred.camera.exposure_s = 0.02;
  blurred.camera.exposure_samples = 4;
  SimRigOptions sharp;
  sharp.render_depth = false;
  SimRig a(planar_scene(), rig, blurred);
  SimRig b(planar_scene(), rig, sharp);
  const cv::Mat pattern = projector_pattern(rig);
  a.set_projector_image(pattern);
  b.set_projector_image(pattern);
  const double stamp_s = 0.65;
  const SimFrame fa = a.step(stamp_s);
  ASSERT_EQ(fa.sample_times_s.size(), 4u);
  cv::Mat sum;
  for (const double ts : fa.sample_times_s) {
    cv::Mat sub;
    b.step(ts).image_bgr.convertTo(sub, CV_32FC3);
    if (sum.empty())
      sum = sub;
    else
      sum += sub;
  }
  cv::Mat mean;
  sum.convertTo(mean, CV_8UC3, 0.25);
  cv::Mat diff;
  cv::absdiff(fa.image_bgr, mean, diff);
  double max_diff = 0.0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &max_diff);
  // The same renders averaged the same way: identical up to the float sum's order.
  EXPECT_LE(max_diff, 1.0);
  // Ground truth is that of the mid-exposure time; the blur is real (the rig moves).
  Eigen::Isometry3d T_wc, T_wd, T_wp;
  a.true_poses(stamp_s, T_wc, T_wd, T_wp);
  EXPECT_TRUE(fa.T_world_camera.isApprox(T_wc, 1e-12));
  Eigen::Isometry3d T_first, T_last;
  a.true_poses(fa.sample_times_s.front(), T_first, T_wd, T_wp);
  a.true_poses(fa.sample_times_s.back(), T_last, T_wd, T_wp);
  std::printf("camera moves %.2f mm during the exposure\n",
              1e3 * (T_last.translation() - T_first.translation()).norm());
  EXPECT_DOUBLE_EQ(fa.available_s, stamp_s + 0.01);
  cv::Mat blur_vs_sharp;
  cv::absdiff(fa.image_bgr, b.step(stamp_s).image_bgr, blur_vs_sharp);
  const double mean_blur_diff = cv::mean(blur_vs_sharp.reshape(1))[0];
  std::printf("exposure 20 ms, 4 samples: max |blurred - mean of sub-frames| %.0f, mean |blurred - sharp| %.2f\n",
              max_diff, mean_blur_diff);
  // Measured 0.46 grey levels mean over the frame (7.5 mm between the first and last sub-frame).
  EXPECT_GT(mean_blur_diff, 0.15);
}

// Exposure 0 is the instantaneous render: bit-identical (noise included) to the image the rig gives
// without timing, whether the projector frame was set or submitted.
TEST(SimRigExposure, ExposureZeroIsTheInstantaneousImage) {
  RigDescription rig = moving_rig();
  rig.image_noise.gaussian_sigma = 2.0;
  rig.image_noise.blur_sigma_px = 0.5;
  SimRigOptions plain;
  plain.render_depth = false;
  SimRigOptions zero = plain;
  zero.camera.exposure_s = 0.0;
  zero.camera.exposure_samples = 5;
  zero.camera.transfer_delay_s = 0.004;
  zero.projector.display_lag_s = 0.01;
  SimRig a(planar_scene(), rig, plain);
  SimRig b(planar_scene(), rig, zero);
  const cv::Mat pattern = projector_pattern(rig);
  a.set_projector_image(pattern);
  b.submit_projector_image(3, pattern, 0.1);
  for (const double t : {0.4, 0.7}) {
    const SimFrame fa = a.step(t);
    const SimFrame fb = b.step(t);
    EXPECT_TRUE(bit_identical(fa.image_bgr, fb.image_bgr)) << t;
    ASSERT_EQ(fb.shown_keys.size(), 1u);
    EXPECT_EQ(fb.shown_keys[0], std::optional<std::uint64_t>(3));
    EXPECT_DOUBLE_EQ(fb.available_s, t + 0.004);
  }
}

// A white frame reaches the wall 70 % into a 20 ms exposure (black before): the wall gets 30 % of
// the white frame's light. 20 samples put the change exactly between two of them.
TEST(SimRigExposure, ProjectorChangeInsideTheExposureGivesPartialLight) {
  const std::vector<Eigen::Isometry3d> poses = {render::look_at({0.0, 0.0, 1.0}, {0.0, 0.0, 0.0}, {0, 1, 0})};
  RigDescription rig = test::with_fixed_poses(test::noise_free_rig(), TrajectoryAnchor::projector, poses);
  rig.lighting.ambient = 0.1;  // white must not clip
  rig.trajectory.fixed.dwell_s = 100.0;
  const auto& kp = rig.truth.projector;
  const cv::Mat black(kp.height, kp.width, CV_8UC3, cv::Scalar::all(0));
  const cv::Mat white(kp.height, kp.width, CV_8UC3, cv::Scalar::all(255));
  SimRigOptions timed;
  timed.render_depth = false;
  timed.camera.exposure_s = 0.02;
  timed.camera.exposure_samples = 20;
  timed.projector.display_lag_s = 0.004;
  SimRig sim(planar_scene(), rig, timed);
  sim.submit_projector_image(1, black, 0.5);
  // Exposure [0.99, 1.01]; published 0.99 latches at 1.0, on the wall from 1.004.
  const SubmitResult r = sim.submit_projector_image(2, white, 0.99);
  EXPECT_DOUBLE_EQ(r.shown_from_s, 1.004);
  const SimFrame f = sim.step(1.0);
  ASSERT_EQ(f.shown_keys.size(), 20u);
  EXPECT_EQ(std::count(f.shown_keys.begin(), f.shown_keys.end(), std::optional<std::uint64_t>(2)), 6);
  EXPECT_EQ(std::count(f.shown_keys.begin(), f.shown_keys.end(), std::optional<std::uint64_t>(1)), 14);

  SimRigOptions instant;
  instant.render_depth = false;
  SimRig ref(planar_scene(), rig, instant);
  const auto grey_of = [](const cv::Mat& bgr) {
    cv::Mat grey, out;
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    grey.convertTo(out, CV_32F);
    return out;
  };
  ref.set_projector_image(black);
  const cv::Mat dark = grey_of(ref.step(1.0).image_bgr);
  ref.set_projector_image(white);
  const cv::Mat lit = grey_of(ref.step(1.0).image_bgr);
  const cv::Mat mixed = grey_of(f.image_bgr);
  std::vector<float> ratios;
  for (int v = 0; v < lit.rows; ++v) {
    for (int u = 0; u < lit.cols; ++u) {
      const float full = lit.at<float>(v, u) - dark.at<float>(v, u);
      if (full > 150.0f && lit.at<float>(v, u) < 250.0f)
        ratios.push_back((mixed.at<float>(v, u) - dark.at<float>(v, u)) / full);
    }
  }
  ASSERT_GT(ratios.size(), 100000u);
  std::nth_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2), ratios.end());
  const double median = ratios[ratios.size() / 2];
  std::printf("white from 70 %% of the exposure: %zu pixels, median light fraction %.4f (expected 0.3)\n",
              ratios.size(), median);
  EXPECT_NEAR(median, 0.3, 0.02);
}

TEST(SimRigExposure, SubmittedFramesAreReleasedAndOrderIsKept) {
  const std::vector<Eigen::Isometry3d> poses = {render::look_at({0.0, 0.0, 1.0}, {0.0, 0.0, 0.0}, {0, 1, 0})};
  RigDescription rig = test::with_fixed_poses(test::noise_free_rig(), TrajectoryAnchor::projector, poses);
  SimRigOptions o;
  o.render_depth = false;
  SimRig sim(planar_scene(), rig, o);
  const cv::Mat pattern = projector_pattern(rig);
  for (std::uint64_t k = 0; k < 30; ++k) {
    const double t = static_cast<double>(k) / 30.0;
    const SimFrame f = sim.step(t);
    if (k > 0) {
      EXPECT_EQ(f.shown_keys[0], std::optional<std::uint64_t>(k - 1)) << k;
    }
    sim.submit_projector_image(k, pattern, t);
  }
  // One frame on the wall, one waiting at most: the others' pixels were released.
  EXPECT_THROW(sim.submit_projector_image(99, pattern, 0.5), std::invalid_argument);
  EXPECT_THROW(sim.submit_projector_image(99, cv::Mat(10, 10, CV_8UC3), 2.0), std::invalid_argument);
  EXPECT_THROW(sim.step(0.1), std::logic_error);  // frame 3's pixels are gone
}

}  // namespace
}  // namespace mpar::sim_rig
