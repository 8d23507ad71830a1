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

TEST(RigFiles, MissingFile) {
  EXPECT_NE(invalid_argument_message([] { load_rig("/nonexistent/rig.yaml"); }).find("/nonexistent/rig.yaml"),
            std::string::npos);
}

}  // namespace
}  // namespace mpar::sim_rig
