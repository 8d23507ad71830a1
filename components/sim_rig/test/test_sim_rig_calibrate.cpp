// SPDX-License-Identifier: Apache-2.0
// params/sim_rig_calibrate.yaml, the rig of the simulated calibration (issue 13): its truth and
// given calibration are sim_rig.yaml's, every pose shows the tag poster to both the camera and the
// projector, and the Gray code sequence rendered by the simulator decodes to the true projector
// coordinates (the ground truth of the ray caster), with sub-pixel local homographies at the tags.
#include <mpar/calibration/gray_code.hpp>
#include <mpar/calibration/local_homography.hpp>
#include <mpar/sim_rig/sim_rig.hpp>

#include "apriltag_support.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <vector>

namespace mpar::sim_rig {
namespace {

constexpr double kPi = 3.14159265358979323846;

RigDescription calibrate_rig() { return load_rig(test::params_file("sim_rig_calibrate.yaml")); }

void expect_same_intrinsics(const render::PinholeIntrinsics& a, const render::PinholeIntrinsics& b, const char* what) {
  EXPECT_EQ(a.width, b.width) << what;
  EXPECT_EQ(a.height, b.height) << what;
  EXPECT_EQ(a.fx, b.fx) << what;
  EXPECT_EQ(a.fy, b.fy) << what;
  EXPECT_EQ(a.cx, b.cx) << what;
  EXPECT_EQ(a.cy, b.cy) << what;
}

void expect_same_calibration(const RigCalibration& a, const RigCalibration& b, const char* what) {
  expect_same_intrinsics(a.rgb_camera, b.rgb_camera, what);
  expect_same_intrinsics(a.depth_camera, b.depth_camera, what);
  expect_same_intrinsics(a.projector, b.projector, what);
  EXPECT_TRUE(a.T_camera_projector.isApprox(b.T_camera_projector, 1e-12)) << what;
  EXPECT_TRUE(a.T_camera_depth.isApprox(b.T_camera_depth, 1e-12)) << what;
}

TEST(SimRigCalibrate, RigFileIsSimRigWithCalibrationLightingAndPoses) {
  const RigDescription rig = calibrate_rig();
  const RigDescription base = load_rig(test::params_file("sim_rig.yaml"));
  expect_same_calibration(rig.truth, base.truth, "truth");
  expect_same_calibration(rig.given, base.given, "given");
  EXPECT_DOUBLE_EQ(rig.lighting.ambient, 0.35);
  EXPECT_DOUBLE_EQ(rig.lighting.projector_gamma, 2.2);
  EXPECT_DOUBLE_EQ(rig.image_noise.gaussian_sigma, 2.0);
  EXPECT_DOUBLE_EQ(rig.image_noise.blur_sigma_px, 0.5);
  EXPECT_FALSE(rig.projector_focal_change.enabled);
  EXPECT_EQ(rig.trajectory.type, TrajectoryType::fixed);
  EXPECT_EQ(rig.trajectory.anchor, TrajectoryAnchor::projector);
  EXPECT_FALSE(rig.trajectory.loop);
  // The whole sequence in lock-step at each pose: 38 patterns + a still check + a verify frame at 30 Hz.
  EXPECT_GE(rig.trajectory.fixed.dwell_s, 45.0 / 30.0);
  EXPECT_GE(rig.trajectory.fixed.T_world_anchor.size(), 12U);
  EXPECT_LE(rig.trajectory.fixed.T_world_anchor.size(), 15U);
}

bool inside(const std::optional<Eigen::Vector2d>& px, const render::PinholeIntrinsics& k, double margin_px) {
  return px && px->x() >= margin_px - 0.5 && px->y() >= margin_px - 0.5 && px->x() <= k.width - 0.5 - margin_px &&
         px->y() <= k.height - 0.5 - margin_px;
}

// At every pose >= 10 of the 14 tags have all four corners inside the camera image and inside the
// projector image where the projector's ray reaches that very corner (lit, not occluded); over the
// poses the tags land in different parts of both images and the poster is tilted about both axes.
TEST(SimRigCalibrate, EveryPoseShowsTheTagsToCameraAndProjector) {
  SimRigOptions options;
  options.render_depth = false;
  SimRig sim(load_scene(test::params_file("scene_planar_wall.yaml")), calibrate_rig(), options);
  const RigDescription& rig = sim.rig();
  const auto& kc = rig.truth.rgb_camera;
  const auto& kp = rig.truth.projector;
  const auto tags = sim.tag_map();
  ASSERT_EQ(tags.size(), 14U);
  const std::size_t poses = rig.trajectory.fixed.T_world_anchor.size();
  double camera_u[2] = {1e9, -1e9}, camera_v[2] = {1e9, -1e9}, projector_u[2] = {1e9, -1e9},
         projector_v[2] = {1e9, -1e9}, yaw_deg[2] = {1e9, -1e9}, pitch_deg[2] = {1e9, -1e9};
  const auto extend = [](double range[2], double x) {
    range[0] = std::min(range[0], x);
    range[1] = std::max(range[1], x);
  };
  for (std::size_t i = 0; i < poses; ++i) {
    const double t = (static_cast<double>(i) + 0.5) * rig.trajectory.fixed.dwell_s;
    Eigen::Isometry3d T_wc, T_wd, T_wp;
    sim.true_poses(t, T_wc, T_wd, T_wp);
    int seen = 0;
    Eigen::Vector2d camera_sum = Eigen::Vector2d::Zero(), projector_sum = Eigen::Vector2d::Zero();
    for (const auto& [id, corners] : tags) {
      bool ok = true;
      Eigen::Vector2d c_sum = Eigen::Vector2d::Zero(), p_sum = Eigen::Vector2d::Zero();
      for (const Eigen::Vector3d& x : corners) {
        const auto c = render::project(kc, T_wc.inverse() * x);
        const auto p = render::project(kp, T_wp.inverse() * x);
        // 8 px inside both images: the detector needs the tag's white margin, the local homography
        // a window around the corner.
        ok = ok && inside(c, kc, 8.0) && inside(p, kp, 8.0);
        if (!ok) break;
        const auto lit = projector_pixel_to_world(sim.ray_caster(), kp, T_wp, *p);
        ok = lit && (*lit - x).norm() < 1e-6;
        if (!ok) break;
        c_sum += *c;
        p_sum += *p;
      }
      if (!ok) continue;
      ++seen;
      camera_sum += c_sum / 4.0;
      projector_sum += p_sum / 4.0;
    }
    // The wall normal in the camera frame: the poster's tilt about the camera's vertical (yaw)
    // and horizontal (pitch) axes.
    const Eigen::Vector3d n = T_wc.linear().transpose() * Eigen::Vector3d::UnitZ();
    const double yaw = std::atan2(n.x(), -n.z()) * 180.0 / kPi;
    const double pitch = std::atan2(n.y(), -n.z()) * 180.0 / kPi;
    const double distance = (T_wc.inverse() * Eigen::Vector3d::Zero()).z();
    std::printf(
        "pose %2zu: %2d tags in both, poster centre at %.2f m, tilt yaw %+5.1f pitch %+5.1f deg, tag centroid camera "
        "(%4.0f, %4.0f) projector (%4.0f, %4.0f)\n",
        i, seen, distance, yaw, pitch, seen ? camera_sum.x() / seen : 0.0, seen ? camera_sum.y() / seen : 0.0,
        seen ? projector_sum.x() / seen : 0.0, seen ? projector_sum.y() / seen : 0.0);
    EXPECT_GE(seen, 10) << "pose " << i;
    EXPECT_GT(distance, 0.7) << "pose " << i;
    EXPECT_LT(distance, 1.5) << "pose " << i;
    if (seen == 0) continue;
    extend(camera_u, camera_sum.x() / seen);
    extend(camera_v, camera_sum.y() / seen);
    extend(projector_u, projector_sum.x() / seen);
    extend(projector_v, projector_sum.y() / seen);
    extend(yaw_deg, yaw);
    extend(pitch_deg, pitch);
  }
  std::printf(
      "tag centroids span camera %.0f x %.0f px, projector %.0f x %.0f px; yaw [%.1f, %.1f], pitch [%.1f, %.1f]\n",
      camera_u[1] - camera_u[0], camera_v[1] - camera_v[0], projector_u[1] - projector_u[0],
      projector_v[1] - projector_v[0], yaw_deg[0], yaw_deg[1], pitch_deg[0], pitch_deg[1]);
  // Measured: spans camera 306 x 183 px, projector 790 x 479 px; yaw [-34.0, +29.1], pitch [-32.5, +37.4].
  // The camera sees wider than the projector throws, so the same poster moves less in its image.
  EXPECT_GT(camera_u[1] - camera_u[0], 0.2 * kc.width);
  EXPECT_GT(camera_v[1] - camera_v[0], 0.2 * kc.height);
  EXPECT_GT(projector_u[1] - projector_u[0], 0.3 * kp.width);
  EXPECT_GT(projector_v[1] - projector_v[0], 0.3 * kp.height);
  // Tilted >= 25 deg both ways about both axes, none beyond ~40 deg (the tags must still decode).
  EXPECT_LT(yaw_deg[0], -25.0);
  EXPECT_GT(yaw_deg[1], 25.0);
  EXPECT_LT(pitch_deg[0], -25.0);
  EXPECT_GT(pitch_deg[1], 25.0);
  EXPECT_GT(std::min(yaw_deg[0], pitch_deg[0]), -40.0);
  EXPECT_LT(std::max(yaw_deg[1], pitch_deg[1]), 40.0);
}

// The projector coordinates of the wall point camera pixel (u, v) sees (ray-cast ground truth,
// true poses and intrinsics), or nullopt when the ray misses the scene or the point is outside
// the projector image.
std::optional<Eigen::Vector2d> true_projector_px(const SimRig& sim, const SimFrame& f, int u, int v) {
  const auto& kc = sim.rig().truth.rgb_camera;
  const Eigen::Vector3d ray = f.T_world_camera.linear() * render::pixel_ray(kc, Eigen::Vector2d(u, v));
  const auto hit = sim.ray_caster().cast(f.T_world_camera.translation(), ray.normalized());
  if (!hit) return std::nullopt;
  const auto p = render::project(f.projector_intrinsics_true, f.T_world_projector.inverse() * hit->point_world);
  if (!inside(p, f.projector_intrinsics_true, 0.0)) return std::nullopt;
  return p;
}

// The simulator shows the Gray code sequence (skipped_low_bits 2: blocks of 4 projector px, about
// 1.6 camera px) at one pose of sim_rig_calibrate.yaml (gamma 2.2, ambient 0.35, blur 0.5 px,
// noise 2 grey levels); the decodes are compared with the ray-cast truth of every camera pixel,
// and local homographies at the 56 tag corners with the true projector pixels of those corners.
TEST(SimRigCalibrate, SimulatedGrayCodeDecodesToTheTrueProjectorPixels) {
  SimRigOptions options;
  options.render_depth = false;
  SimRig sim(load_scene(test::params_file("scene_planar_wall.yaml")), calibrate_rig(), options);
  const auto& kc = sim.rig().truth.rgb_camera;
  calibration::GrayCodeSettings gray;
  gray.width_px = sim.rig().truth.projector.width;
  gray.height_px = sim.rig().truth.projector.height;
  gray.skipped_low_bits = 2;
  // The settings recommended for the calibration (components/sim_rig/README.md): a direct range of
  // 40 keeps the dim tag cells out (at 20, ~550 of their pixels decode > 3.5 px off).
  gray.min_contrast = 15.0;
  gray.min_direct_range = 40.0;
  // Pose 1: yawed and pitched, the poster off the centre of both images.
  const double t = 1.5 * sim.rig().trajectory.fixed.dwell_s;
  std::vector<cv::Mat> frames;
  SimFrame last;
  for (const cv::Mat& pattern : calibration::gray_code_patterns(gray)) {
    cv::Mat bgr;
    cv::cvtColor(pattern, bgr, cv::COLOR_GRAY2BGR);
    sim.set_projector_image(bgr);
    last = sim.step(t);
    cv::Mat grey;
    cv::cvtColor(last.image_bgr, grey, cv::COLOR_BGR2GRAY);
    frames.push_back(grey);
  }
  const calibration::GrayCodeDecode d = calibration::decode_gray_code(gray, frames);
  ASSERT_TRUE(d.outcome.ok()) << d.outcome.to_string();

  // Every camera pixel that sees the poster's white areas lit (the white - black range of a
  // bright surface) against its truth.
  const double half_block_px = 0.5 * (1 << gray.skipped_low_bits);
  int lit = 0, decoded = 0, within = 0;
  double max_error_px = 0.0;
  for (int v = 0; v < kc.height; ++v) {
    for (int u = 0; u < kc.width; ++u) {
      const auto truth = true_projector_px(sim, last, u, v);
      if (!truth || truth->x() < 3.0 || truth->y() < 3.0 || truth->x() > gray.width_px - 4.0 ||
          truth->y() > gray.height_px - 4.0) {
        continue;
      }
      // Bright surfaces only: the black tag cells are below min_direct_range by design.
      if (frames[0].at<std::uint8_t>(v, u) - frames[1].at<std::uint8_t>(v, u) < 100) continue;
      ++lit;
      if (!d.valid.at<std::uint8_t>(v, u)) continue;
      ++decoded;
      const double ex = std::abs(d.projector_x_px.at<float>(v, u) - truth->x());
      const double ey = std::abs(d.projector_y_px.at<float>(v, u) - truth->y());
      if (ex <= half_block_px && ey <= half_block_px) ++within;
      max_error_px = std::max({max_error_px, ex, ey});
    }
  }
  ASSERT_GT(lit, 100000);
  std::printf(
      "sim Gray code, skipped_low_bits 2: %d bright lit pixels, %.2f %% decoded (%d on edges), %.3f %% of them "
      "within %.1f px, max error %.2f px\n",
      lit, 100.0 * decoded / lit, d.edge_pixels, 100.0 * within / decoded, half_block_px, max_error_px);
  // Measured: 278 314 bright lit pixels, 100.00 % decoded (18 438 on edges), 99.998 % within 2 px, max 2.02 px
  // (a wrong bit is >= 4 px off).
  EXPECT_GT(static_cast<double>(decoded) / lit, 0.95);
  EXPECT_GT(static_cast<double>(within) / decoded, 0.99);
  EXPECT_LT(max_error_px, 3.5);

  // Local homographies at the tag corners (true camera pixels of the world corners).
  calibration::LocalHomographySettings lh;
  lh.window_px = 41;              // 31: max 0.13-0.20 px over poses 1, 4, 10, 11; 41: 0.08-0.12 px
  lh.outlier_threshold_px = 4.0;  // a correct decode is up to the block's corner (2.8 px) off
  lh.min_valid_fraction = 0.5;    // the black tag and, far away, a neighbour's border: down to 0.56
  int corners = 0, fitted = 0;
  double max_corner_error = 0.0, sum_sq = 0.0;
  for (const auto& [id, tag] : sim.tag_map()) {
    for (const Eigen::Vector3d& x : tag) {
      const auto c = render::project(kc, last.T_world_camera.inverse() * x);
      const auto p = render::project(last.projector_intrinsics_true, last.T_world_projector.inverse() * x);
      if (!inside(c, kc, 20.0) || !inside(p, last.projector_intrinsics_true, 8.0)) continue;
      ++corners;
      const calibration::ProjectorPoint q = calibration::projector_point_at(d, cv::Point2d(c->x(), c->y()), lh);
      if (!q.outcome.ok()) {
        std::printf("tag %d corner: %s\n", id, q.outcome.to_string().c_str());
        continue;
      }
      ++fitted;
      const double e = std::hypot(q.projector_px.x - p->x(), q.projector_px.y - p->y());
      max_corner_error = std::max(max_corner_error, e);
      sum_sq += e * e;
    }
  }
  std::printf("local homography at %d of %d tag corners: max error %.3f px, rms %.3f px\n", fitted, corners,
              max_corner_error, fitted ? std::sqrt(sum_sq / fitted) : 0.0);
  // Measured: 56 of 56 corners, max 0.084 px, rms 0.039 px (exposure 1.0: 0.092, 0.039); tolerance ~3x.
  EXPECT_GE(corners, 40);
  EXPECT_EQ(fitted, corners);
  EXPECT_LT(max_corner_error, 0.3);
  EXPECT_LT(std::sqrt(sum_sq / std::max(fitted, 1)), 0.12);
}

// The tags the geometric check counts are found by apriltag in the rendered views (decimate 2 with
// sigma 0.8, as params/sim_calibrate.yaml's detector), with the projector dark and showing white
// (the poster then clips at 255 with ambient 0.35).
TEST(SimRigCalibrate, AprilTagFindsTheTagsAtEveryPose) {
  SimRigOptions options;
  options.render_depth = false;
  SimRig sim(load_scene(test::params_file("scene_planar_wall.yaml")), calibrate_rig(), options);
  const auto& kc = sim.rig().truth.rgb_camera;
  const auto& kp = sim.rig().truth.projector;
  const auto tags = sim.tag_map();
  const std::size_t poses = sim.rig().trajectory.fixed.T_world_anchor.size();
  int fewest = 14;
  for (std::size_t i = 0; i < poses; ++i) {
    const double t = (static_cast<double>(i) + 0.5) * sim.rig().trajectory.fixed.dwell_s;
    for (const int level : {0, 255}) {
      sim.set_projector_image(cv::Mat(kp.height, kp.width, CV_8UC3, cv::Scalar::all(level)));
      const SimFrame f = sim.step(t);
      int found = 0;
      for (const test::Detection& d : test::detect_tag36h11(f.image_bgr, 2.0F, 0.8F)) {
        ASSERT_EQ(tags.count(d.id), 1U) << "pose " << i << ": unexpected id " << d.id;
        // The detection is that tag: its first corner within 1.5 px of the projected truth.
        const auto truth = render::project(kc, f.T_world_camera.inverse() * tags.at(d.id)[0]);
        ASSERT_TRUE(truth.has_value());
        EXPECT_LT((d.corners[0] - Eigen::Vector2d(0.5, 0.5) - *truth).norm(), 1.5) << "pose " << i << " tag " << d.id;
        ++found;
      }
      fewest = std::min(fewest, found);
      EXPECT_GE(found, 10) << "pose " << i << " projector " << level;
    }
  }
  std::printf("apriltag on the %zu calibration poses: at least %d tags per view\n", poses, fewest);
  // Measured: at least 12 (the geometric count, 12-14, is found at every pose, dark and white).
}

}  // namespace
}  // namespace mpar::sim_rig
