// SPDX-License-Identifier: Apache-2.0
// The calibration file writers: what they write reads back through planar_pose's loaders, each
// write keeps the previous file as <name>.bak, and a failed write leaves the previous file intact.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <mpar/planar_pose/camera_info.hpp>
#include <mpar/planar_pose/rig_extrinsics.hpp>

#include "mpar/calibration/calibration_files.hpp"

namespace mpar::calibration {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test, removed afterwards.
class CalibrationFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "mpar_calibration_files_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    folder_ = pattern;
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(folder_, fs::perms::owner_all, ec);
    fs::remove_all(folder_, ec);
  }
  std::string path(const std::string& name) const { return (folder_ / name).string(); }
  fs::path folder_;
};

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

DeviceIntrinsics a_projector() {
  DeviceIntrinsics d;
  d.width_px = 1920;
  d.height_px = 1080;
  // Values with long decimal expansions: the round trip must be exact, not to 6 digits.
  d.K << 1531.2345678901234, 0.0, 958.49876543210987, 0.0, 1532.1098765432101, 881.93456789012345, 0.0, 0.0, 1.0;
  d.D = {-0.012345678901234567, 0.0034567890123456789, 1.2345678901234567e-5, -9.8765432109876543e-6,
         -0.00056789012345678901};
  return d;
}

Eigen::Isometry3d a_rig_transform() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.3 * M_PI / 180.0, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.8 * M_PI / 180.0, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(-1.8 * M_PI / 180.0, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.0131234567, 0.1019876543, 0.0100123456);
  return T;
}

TEST_F(CalibrationFiles, CameraInfoRoundTripsThroughTheLoader) {
  const DeviceIntrinsics d = a_projector();
  const std::string file = path("projector.yaml");
  const Outcome written =
      write_camera_info_yaml(file, camera_info_of(d, "rig_projector"), "Projector of the rig\nmpar test");
  ASSERT_TRUE(written.ok()) << written.to_string();
  const planar_pose::CameraInfo back = planar_pose::load_camera_info(file);
  EXPECT_EQ(back.camera_name, "rig_projector");
  EXPECT_EQ(back.width_px, 1920);
  EXPECT_EQ(back.height_px, 1080);
  EXPECT_EQ(back.distortion_model, "plumb_bob");
  // Bit-exact: the writer prints each double with the digits it needs to read back unchanged.
  EXPECT_EQ(back.K, d.K);
  ASSERT_EQ(back.D.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(back.D[i], d.D[i]) << i;
  EXPECT_EQ(back.R, Eigen::Matrix3d::Identity());
  EXPECT_EQ(back.P.leftCols<3>(), d.K);
  EXPECT_EQ(back.P.col(3), Eigen::Vector3d::Zero());
  EXPECT_EQ(read(file).rfind("# Projector of the rig\n# mpar test\nimage_width: 1920\n", 0), 0u);
  // No temp file is left behind.
  int entries = 0;
  for (const auto& e : fs::directory_iterator(folder_)) entries += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(entries, 1);
}

TEST_F(CalibrationFiles, RigExtrinsicsRoundTripThroughTheLoader) {
  const Eigen::Isometry3d T = a_rig_transform();
  const std::string file = path("camera_projector_extrinsics.yaml");
  ASSERT_TRUE(write_rig_extrinsics_yaml(file, T).ok());
  const planar_pose::RigExtrinsics back = planar_pose::load_rig_extrinsics(file);
  EXPECT_EQ(back.parent_frame, "camera_optical_frame");
  EXPECT_EQ(back.child_frame, "projector_optical_frame");
  EXPECT_EQ(back.T_parent_child.translation(), T.translation());
  // Through a quaternion: rounding of the conversions only (measured 1e-16).
  EXPECT_LT((back.T_parent_child.linear() - T.linear()).cwiseAbs().maxCoeff(), 1e-14);
}

TEST_F(CalibrationFiles, TheBackupHoldsThePreviousFile) {
  const std::string file = path("camera_projector_extrinsics.yaml");
  ASSERT_TRUE(write_rig_extrinsics_yaml(file, Eigen::Isometry3d::Identity()).ok());
  EXPECT_FALSE(fs::exists(file + ".bak"));
  const std::string first = read(file);
  ASSERT_TRUE(write_rig_extrinsics_yaml(file, a_rig_transform()).ok());
  EXPECT_EQ(read(file + ".bak"), first);
  EXPECT_NE(read(file), first);
  EXPECT_TRUE(planar_pose::load_rig_extrinsics(file + ".bak").T_parent_child.isApprox(Eigen::Isometry3d::Identity()));
  const std::string second = read(file);
  ASSERT_TRUE(write_rig_extrinsics_yaml(file, Eigen::Isometry3d::Identity()).ok());
  EXPECT_EQ(read(file + ".bak"), second);
}

TEST_F(CalibrationFiles, AFailedWriteLeavesThePreviousFileIntact) {
  // A folder that does not exist.
  const Outcome missing =
      write_camera_info_yaml(path("no/such/folder/camera.yaml"), camera_info_of(a_projector(), "p"));
  EXPECT_EQ(missing.code, Code::internal_error) << missing.to_string();

  const std::string file = path("camera.yaml");
  ASSERT_TRUE(write_camera_info_yaml(file, camera_info_of(a_projector(), "previous")).ok());
  const std::string previous = read(file);
  DeviceIntrinsics other = a_projector();
  other.K(0, 0) = 1000.0;

  // The backup cannot be made (a folder is in its place): the new file is not written either.
  fs::create_directory(file + ".bak");
  fs::create_directory(file + ".bak/keep");
  const Outcome no_backup = write_camera_info_yaml(file, camera_info_of(other, "new"));
  EXPECT_EQ(no_backup.code, Code::internal_error) << no_backup.to_string();
  EXPECT_EQ(read(file), previous);
  fs::remove_all(file + ".bak");

  // An unwritable folder (permissions do not bind root, so only checked for other users).
  if (::geteuid() != 0) {
    fs::permissions(folder_, fs::perms::owner_read | fs::perms::owner_exec);
    const Outcome unwritable = write_camera_info_yaml(file, camera_info_of(other, "new"));
    EXPECT_EQ(unwritable.code, Code::internal_error) << unwritable.to_string();
    fs::permissions(folder_, fs::perms::owner_all);
    EXPECT_EQ(read(file), previous);
  }

  // Invalid values are refused before anything is written.
  DeviceIntrinsics bad = a_projector();
  bad.K(0, 0) = std::nan("");
  EXPECT_EQ(write_camera_info_yaml(file, camera_info_of(bad, "bad")).code, Code::invalid_input);
  Eigen::Isometry3d sheared = Eigen::Isometry3d::Identity();
  sheared.linear()(0, 1) = 0.5;
  EXPECT_EQ(write_rig_extrinsics_yaml(path("rig.yaml"), sheared).code, Code::invalid_input);
  EXPECT_EQ(read(file), previous);
  EXPECT_FALSE(fs::exists(path("rig.yaml")));

  // Nothing but the file itself is left in the folder.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder_)) names.push_back(e.path().filename().string());
  ASSERT_EQ(names.size(), 1u);
  EXPECT_EQ(names[0], "camera.yaml");
}

}  // namespace
}  // namespace mpar::calibration
