// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/rig.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>

namespace mpar::sim_rig {
namespace {

using test::invalid_argument_message;
using test::params_file;
using test::read_text;
using test::replaced;
using test::TempDir;

TEST(RigFiles, ShippedRigLoads) {
  const RigDescription rig = load_rig(params_file("sim_rig.yaml"));
  EXPECT_EQ(rig.seed, 42U);
  EXPECT_EQ(rig.truth.rgb_camera.width, 1280);
  EXPECT_EQ(rig.truth.rgb_camera.height, 720);
  EXPECT_EQ(rig.truth.depth_camera.width, 640);
  EXPECT_EQ(rig.truth.depth_camera.height, 576);
  EXPECT_EQ(rig.truth.projector.width, 1920);
  EXPECT_EQ(rig.truth.projector.height, 1080);
  EXPECT_NEAR(rig.truth.T_camera_projector.translation().y(), 0.10, 1e-12);
  // The given calibration differs from the truth.
  EXPECT_NE(rig.given.rgb_camera.fx, rig.truth.rgb_camera.fx);
  EXPECT_NE(rig.given.T_camera_projector.translation(), rig.truth.T_camera_projector.translation());
  EXPECT_EQ(rig.trajectory.type, TrajectoryType::sweep);
  EXPECT_EQ(rig.trajectory.anchor, TrajectoryAnchor::projector);
  EXPECT_EQ(rig.trajectory.sweep.distances_m.size(), 6U);
  EXPECT_EQ(rig.trajectory.sweep.angles_deg.size(), 5U);
  EXPECT_EQ(rig.trajectory.fixed.T_world_anchor.size(), 2U);
  EXPECT_TRUE(rig.projector_focal_change.enabled);
  EXPECT_DOUBLE_EQ(rig.depth_noise.sigma_b_per_m, 0.0015);
}

struct BadRig {
  const char* what;
  const char* from;
  const char* to;
  const char* expected_key;
  const char* expected_rule;
};

TEST(RigFiles, BadFilesFailNamingFileAndKey) {
  const std::string good = read_text(params_file("sim_rig.yaml"));
  const BadRig cases[] = {
      {"negative focal length", "fx: 605.0", "fx: -605.0", "rgb_camera.fx", "focal length > 0"},
      {"given negative focal", "fx: 1531.0", "fx: -1.0", "given_calibration.projector.fx", "focal length > 0"},
      {"missing key", "seed: 42 ", "", "seed", "missing required key"},
      {"missing intrinsic", "fy: 504.4, ", "", "depth_camera.fy", "missing required key"},
      {"unknown key", "blur_sigma_px: 0.5,", "blur_sigma_px: 0.5, vignetting: 0.2,", "image_noise.vignetting",
       "unknown key"},
      {"bad trajectory type", "type: sweep ", "type: teleport ", "trajectory.type",
       "must be one of fixed, sweep, random"},
      {"non-rigid pose", "up: [0.0, 1.0, 0.0]\n    distances_m", "up: [0.0, 2.0, 0.0]\n    distances_m",
       "trajectory.sweep.up", "unit vector"},
      {"not a number", "ambient: 0.35", "ambient: .nan", "lighting.ambient", "must be finite"},
      {"zero gamma", "projector_brightness: 0.8}", "projector_brightness: 0.8, projector_gamma: 0.0}",
       "lighting.projector_gamma", "must be in (0, 5]"},
      {"gamma too large", "projector_brightness: 0.8}", "projector_brightness: 0.8, projector_gamma: 5.5}",
       "lighting.projector_gamma", "must be in (0, 5]"},
      {"bad pose form", "T_camera_depth: {translation_m: [-0.032, -0.002, 0.004], rotation_rpy_deg: [-6.0, 0.0, 0.0]}",
       "T_camera_depth: {translation_m: [-0.032, -0.002], rotation_rpy_deg: [-6.0, 0.0, 0.0]}",
       "true_extrinsics.T_camera_depth.translation_m", "expected 3 numbers"},
  };
  TempDir dir;
  for (const BadRig& c : cases) {
    const std::string file = dir.write("rig.yaml", replaced(good, c.from, c.to));
    const std::string msg = invalid_argument_message([&] { load_rig(file); });
    EXPECT_NE(msg.find(file), std::string::npos) << c.what << ": " << msg;
    EXPECT_NE(msg.find(c.expected_key), std::string::npos) << c.what << ": " << msg;
    EXPECT_NE(msg.find(c.expected_rule), std::string::npos) << c.what << ": " << msg;
  }
}

TEST(RigFiles, EveryViolationIsListed) {
  std::string text = read_text(params_file("sim_rig.yaml"));
  text = replaced(text, "fx: 605.0", "fx: -605.0");
  text = replaced(text, "width: 640", "width: 0");
  text = replaced(text, "gaussian_sigma: 2.0", "gaussian_sigma: -2.0");
  TempDir dir;
  const std::string msg = invalid_argument_message([&] { load_rig(dir.write("rig.yaml", text)); });
  EXPECT_NE(msg.find("rgb_camera.fx"), std::string::npos) << msg;
  EXPECT_NE(msg.find("depth_camera.width"), std::string::npos) << msg;
  EXPECT_NE(msg.find("image_noise.gaussian_sigma"), std::string::npos) << msg;
  EXPECT_NE(msg.find("3 problems"), std::string::npos) << msg;
}

TEST(RigFiles, MotionRigsLoadWithBaseOdometryAndImu) {
  const RigDescription rig = load_rig(params_file("sim_rig_motion.yaml"));
  EXPECT_EQ(rig.trajectory.type, TrajectoryType::motion);
  EXPECT_EQ(rig.trajectory.anchor, TrajectoryAnchor::base);
  EXPECT_FALSE(rig.trajectory.loop);
  ASSERT_EQ(rig.trajectory.motion.segments.size(), 4u);
  EXPECT_EQ(rig.trajectory.motion.segments[0].kind, MotionKind::lateral);
  EXPECT_EQ(rig.trajectory.motion.segments[0].name, "lateral_0.25");
  EXPECT_DOUBLE_EQ(rig.trajectory.motion.segments[0].speed_mps, 0.25);
  EXPECT_EQ(rig.trajectory.motion.segments[2].kind, MotionKind::turn);
  EXPECT_DOUBLE_EQ(rig.trajectory.motion.segments[2].yaw_rate_deg_s, 20.0);
  EXPECT_EQ(rig.trajectory.motion.segments[3].kind, MotionKind::stop_and_go);
  EXPECT_EQ(rig.trajectory.motion.segments[3].repetitions, 4);
  EXPECT_NEAR(rig.T_base_camera.translation().z(), 1.3, 1e-12);
  // The camera looks along the base's +y (left), its x along the base's x.
  EXPECT_TRUE(rig.T_base_camera.linear().col(2).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE(rig.T_base_camera.linear().col(0).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_DOUBLE_EQ(rig.odometry.rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(rig.imu.rate_hz, 200.0);
  // Given = true calibration, as in sim_rig_experiment3.yaml.
  EXPECT_EQ(rig.given.T_camera_projector.matrix(), rig.truth.T_camera_projector.matrix());
  EXPECT_EQ(rig.given.rgb_camera.fx, rig.truth.rgb_camera.fx);
  const RigDescription corner = load_rig(params_file("sim_rig_corner_motion.yaml"));
  EXPECT_EQ(corner.trajectory.motion.segments.size(), 4u);
  EXPECT_NEAR(corner.T_base_camera.translation().z(), 0.8, 1e-12);
  // A rig file without base / odometry / imu blocks keeps the defaults.
  const RigDescription old = load_rig(params_file("sim_rig.yaml"));
  EXPECT_TRUE(old.T_base_camera.isApprox(default_T_base_camera(), 0.0));
  EXPECT_TRUE(default_T_base_camera().linear().col(2).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_EQ(old.odometry.rate_hz, OdometryModelSettings{}.rate_hz);
  EXPECT_EQ(old.imu.gyro_saturation_deg_s, ImuModelSettings{}.gyro_saturation_deg_s);
}

TEST(RigFiles, EveryShippedRigFileStillLoads) {
  for (const char* name : {"sim_rig.yaml", "sim_rig_calibrate.yaml", "sim_rig_corner.yaml", "sim_rig_corner_bag.yaml",
                           "sim_rig_corner_given.yaml", "sim_rig_corner_loss.yaml", "sim_rig_experiment3.yaml",
                           "sim_rig_experiment3_given.yaml", "sim_rig_motion.yaml", "sim_rig_corner_motion.yaml"}) {
    EXPECT_NO_THROW(load_rig(params_file(name))) << name;
  }
}

TEST(RigFiles, BadMotionRigsFailNamingFileAndKey) {
  const std::string good = read_text(params_file("sim_rig_motion.yaml"));
  const BadRig cases[] = {
      {"unknown segment kind", "kind: turn,", "kind: spin,", "trajectory.motion.segments[2].kind",
       "must be one of lateral, turn, stop_and_go"},
      {"another kind's key", "travel_m: 0.6, repetitions: 2}", "travel_m: 0.6, yaw_rate_deg_s: 5.0, repetitions: 2}",
       "trajectory.motion.segments[0].yaw_rate_deg_s", "unknown key"},
      {"missing name", "name: lateral_0.25, ", "", "trajectory.motion.segments[0].name", "missing required key"},
      {"stroke too short for the speed", "speed_mps: 0.5, accel_mps2: 1.0, travel_m: 0.6",
       "speed_mps: 0.5, accel_mps2: 1.0, travel_m: 0.4", "trajectory.motion.segments[1].travel_m",
       "must be >= 2 speed_mps^2 / accel_mps2"},
      {"duration and repetitions", "repetitions: 3}", "repetitions: 3, duration_s: 7.0}",
       "trajectory.motion.segments[1].duration_s", "not both"},
      {"negative speed", "speed_mps: 0.25,", "speed_mps: -0.25,", "trajectory.motion.segments.speed_mps",
       "must be [0.001, 3]"},
      {"no segments", "    segments:\n", "    segmentz:\n", "trajectory.motion.segments", "missing required key"},
      {"bad anchor", "anchor: base ", "anchor: wheel ", "trajectory.anchor", "must be one of camera, projector, base"},
      {"odometry unknown key", "scale_error: 0.01,", "scale_eror: 0.01,", "odometry.scale_eror", "unknown key"},
      {"imu rate out of range", "imu: {rate_hz: 200.0", "imu: {rate_hz: 0.0", "imu.rate_hz = 0.0", "must be [1, 4000]"},
      {"bad base pose", "T_base_camera: {translation_m: [0.0, 0.2, 1.3],", "T_base_camera: {translation_m: [0.0, 0.2],",
       "base.T_base_camera.translation_m", "expected 3 numbers"},
      {"unknown base key", "  T_base_camera:", "  T_base_lidar:", "base.T_base_lidar", "unknown key"},
  };
  TempDir dir;
  for (const BadRig& c : cases) {
    const std::string file = dir.write("rig.yaml", replaced(good, c.from, c.to));
    const std::string msg = invalid_argument_message([&] { load_rig(file); });
    EXPECT_NE(msg.find(file), std::string::npos) << c.what << ": " << msg;
    EXPECT_NE(msg.find(c.expected_key), std::string::npos) << c.what << ": " << msg;
    EXPECT_NE(msg.find(c.expected_rule), std::string::npos) << c.what << ": " << msg;
  }
}

TEST(RigFiles, MissingFile) {
  EXPECT_NE(invalid_argument_message([] { load_rig("/nonexistent/rig.yaml"); }).find("/nonexistent/rig.yaml"),
            std::string::npos);
}

}  // namespace
}  // namespace mpar::sim_rig
