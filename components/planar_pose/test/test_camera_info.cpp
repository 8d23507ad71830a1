// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "mpar/planar_pose/camera_info.hpp"
#include "mpar/planar_pose/rig_extrinsics.hpp"

namespace mpar::planar_pose {
namespace {

const std::string kParams = MPAR_PARAMS_DIR;

std::string camera_yaml(const std::string& k_data, const std::string& extra = "",
                        const std::string& model = "plumb_bob") {
  return "image_width: 640\nimage_height: 480\ncamera_name: cam\n"
         "camera_matrix: {rows: 3, cols: 3, data: [" +
         k_data +
         "]}\n"
         "distortion_model: " +
         model +
         "\n"
         "distortion_coefficients: {rows: 1, cols: 5, data: [0.1, -0.05, 0.001, 0.002, 0.0]}\n" +
         extra;
}

void expect_error(const std::string& yaml, const std::string& needle) {
  try {
    parse_camera_info(yaml, "cam.yaml");
    FAIL() << "expected an error containing '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cam.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(CameraInfo, LoadsShippedCalibration) {
  const CameraInfo cam = load_camera_info(kParams + "/calibration/camera.yaml");
  EXPECT_EQ(cam.width_px, 1280);
  EXPECT_EQ(cam.height_px, 720);
  EXPECT_EQ(cam.camera_name, "rig_camera");
  EXPECT_DOUBLE_EQ(cam.K(0, 0), 606.1);
  EXPECT_DOUBLE_EQ(cam.K(1, 2), 366.8);
  EXPECT_EQ(cam.D.size(), 5u);
  EXPECT_FALSE(cam.has_distortion());
  EXPECT_DOUBLE_EQ(cam.P(0, 0), 606.1);
  const CameraInfo proj = load_camera_info(kParams + "/calibration/projector.yaml");
  EXPECT_EQ(proj.width_px, 1920);
  EXPECT_EQ(proj.height_px, 1080);
  EXPECT_DOUBLE_EQ(proj.K(0, 0), 1531.0);
  EXPECT_DOUBLE_EQ(proj.K(1, 2), 882.0);
}

TEST(CameraInfo, ParsesFullRosLayout) {
  const CameraInfo cam = parse_camera_info(
      camera_yaml("500, 0, 320, 0, 510, 240, 0, 0, 1",
                  "rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}\n"
                  "projection_matrix: {rows: 3, cols: 4, data: [500, 0, 320, 0, 0, 510, 240, 0, 0, 0, 1, 0]}\n"),
      "cam.yaml");
  EXPECT_DOUBLE_EQ(cam.K(1, 1), 510.0);
  EXPECT_TRUE(cam.has_distortion());
  EXPECT_DOUBLE_EQ(cam.D[0], 0.1);
}

TEST(CameraInfo, ZeroFocalLengthIsAnError) {
  expect_error(camera_yaml("0, 0, 320, 0, 500, 240, 0, 0, 1"), "fx (data[0]) must be > 0");
  expect_error(camera_yaml("500, 0, 320, 0, 0.0, 240, 0, 0, 1"), "fy (data[4]) must be > 0");
  expect_error(camera_yaml("-500, 0, 320, 0, 500, 240, 0, 0, 1"), "fx");
}

TEST(CameraInfo, BadDocumentsAreErrors) {
  expect_error(camera_yaml("500, 0, 320, 0, 500, 240, 0, 0, 1", "colour: blue\n"), "colour: unknown key");
  expect_error(camera_yaml("500, 0, 320, 0, 500, 240, 0, 0"), "rows*cols = 9 but data has 8");
  expect_error(camera_yaml(".nan, 0, 320, 0, 500, 240, 0, 0, 1"), "finite");
  expect_error(camera_yaml("500, 0, 320, 0, 500, 240, 0, 0, 2"), "upper triangular");
  expect_error("image_width: 640\nimage_height: 480\n", "camera_matrix: required");
  expect_error("image_width: [640\n", "malformed YAML");
  expect_error("", "empty");
  expect_error("image_width: 0\nimage_height: 480\ncamera_matrix: {rows: 3, cols: 3, data: [1,0,0,0,1,0,0,0,1]}\n",
               "image_width: must be > 0");
  expect_error(camera_yaml("500, 0, 320, 0, 500, 240, 0, 0, 1", "", "fancy"),
               "distortion_model: 'fancy' is not plumb_bob");
  expect_error(camera_yaml("500, 0, 320, 0, 500, 240, 0, 0, 1", "", "equidistant"),
               "equidistant needs 4 coefficients, has 5");
  EXPECT_THROW(load_camera_info(kParams + "/calibration/does_not_exist.yaml"), std::invalid_argument);
}

TEST(CameraInfo, DistortionRoundTrip) {
  CameraInfo cam = parse_camera_info(camera_yaml("500, 0, 320, 0, 500, 240, 0, 0, 1"), "cam.yaml");
  std::vector<Eigen::Vector2d> ideal{{10, 20}, {320, 240}, {600, 450}, {100, 400}};
  const auto distorted = distort_pixels(cam, ideal);
  EXPECT_GT((distorted[0] - ideal[0]).norm(), 1.0);  // the lens really bends the corner
  const auto back = undistort_pixels(cam, distorted);
  for (std::size_t i = 0; i < ideal.size(); ++i) EXPECT_LT((back[i] - ideal[i]).norm(), 1e-6) << i;
  cam.distortion_model = "equidistant";
  cam.D = {0.05, -0.01, 0.002, 0.0};
  const auto d2 = distort_pixels(cam, ideal);
  const auto b2 = undistort_pixels(cam, d2);
  for (std::size_t i = 0; i < ideal.size(); ++i) EXPECT_LT((b2[i] - ideal[i]).norm(), 1e-4) << i;
}

TEST(RigExtrinsics, LoadsShippedCalibration) {
  const RigExtrinsics rig = load_rig_extrinsics(kParams + "/calibration/camera_projector_extrinsics.yaml");
  EXPECT_EQ(rig.parent_frame, "camera_optical_frame");
  EXPECT_EQ(rig.child_frame, "projector_optical_frame");
  EXPECT_NEAR((rig.T_parent_child.translation() - Eigen::Vector3d(0.013, 0.102, 0.01)).norm(), 0.0, 1e-12);
  // The quaternion is rpy [-1.8, 0.8, 0.3] deg with R = Rz(yaw) Ry(pitch) Rx(roll).
  const double d = M_PI / 180.0;
  const Eigen::Matrix3d expected =
      (Eigen::AngleAxisd(0.3 * d, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.8 * d, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(-1.8 * d, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  EXPECT_LT((rig.T_parent_child.linear() - expected).norm(), 1e-9);
}

TEST(RigExtrinsics, BadDocumentsAreErrors) {
  const std::string head = "rig_extrinsics:\n  parent_frame: a\n  child_frame: b\n";
  EXPECT_NO_THROW(parse_rig_extrinsics(head + "  translation_m: [0, 0, 0]\n  rotation_xyzw: [0, 0, 0, 1]\n", "x"));
  try {
    parse_rig_extrinsics(head + "  translation_m: [0, 0]\n  rotation_xyzw: [0, 0, 0, 2]\n  scale: 1\n", "rig.yaml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("rig.yaml"), std::string::npos);
    EXPECT_NE(msg.find("rig_extrinsics.translation_m: must have 3 elements"), std::string::npos) << msg;
    EXPECT_NE(msg.find("rig_extrinsics.rotation_xyzw: must be a unit quaternion"), std::string::npos) << msg;
    EXPECT_NE(msg.find("rig_extrinsics.scale: unknown key"), std::string::npos) << msg;
  }
  EXPECT_THROW(parse_rig_extrinsics("other: 1\n", "x"), std::invalid_argument);
}

}  // namespace mpar::planar_pose
