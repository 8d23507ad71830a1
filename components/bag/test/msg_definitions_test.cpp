// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <filesystem>

#include "mpar/bag/msg_definitions.hpp"

namespace mpar::bag {
namespace {

const std::string kSep = "\n" + std::string(80, '=') + "\n";

TEST(MsgDefinitions, EveryDesignTypeIsPresentAndComplete) {
  const std::vector<std::string> design = {"builtin_interfaces/msg/Time",
                                           "std_msgs/msg/Header",
                                           "sensor_msgs/msg/Image",
                                           "sensor_msgs/msg/CompressedImage",
                                           "sensor_msgs/msg/CameraInfo",
                                           "sensor_msgs/msg/RegionOfInterest",
                                           "sensor_msgs/msg/PointCloud2",
                                           "sensor_msgs/msg/PointField",
                                           "geometry_msgs/msg/Point",
                                           "geometry_msgs/msg/Quaternion",
                                           "geometry_msgs/msg/Vector3",
                                           "geometry_msgs/msg/Pose",
                                           "geometry_msgs/msg/PoseStamped",
                                           "geometry_msgs/msg/PoseWithCovariance",
                                           "geometry_msgs/msg/PoseWithCovarianceStamped",
                                           "geometry_msgs/msg/Twist",
                                           "geometry_msgs/msg/TwistWithCovariance",
                                           "geometry_msgs/msg/Transform",
                                           "geometry_msgs/msg/TransformStamped",
                                           "nav_msgs/msg/Odometry",
                                           "sensor_msgs/msg/Imu",
                                           "tf2_msgs/msg/TFMessage",
                                           "rosgraph_msgs/msg/Clock",
                                           "diagnostic_msgs/msg/DiagnosticArray",
                                           "diagnostic_msgs/msg/DiagnosticStatus",
                                           "diagnostic_msgs/msg/KeyValue",
                                           "apriltag_msgs/msg/Point",
                                           "apriltag_msgs/msg/AprilTagDetection",
                                           "apriltag_msgs/msg/AprilTagDetectionArray",
                                           "mpar_msgs/msg/TrackingStatus",
                                           "mpar_msgs/msg/ProjectionStatus",
                                           "mpar_msgs/msg/ProjectionError",
                                           "mpar_msgs/msg/ProjectionCheck",
                                           "mpar_msgs/msg/ProjectorCorrection",
                                           "mpar_msgs/msg/ProjectorFrameTiming",
                                           "mpar_msgs/msg/ProjectorShown"};
  EXPECT_EQ(known_msg_types().size(), design.size());
  for (const auto& t : design) {
    ASSERT_TRUE(msg_text(t).has_value()) << t;
    EXPECT_TRUE(full_schema_text(t).has_value()) << t;
  }
}

// Every message type of idl/ can be recorded: the table has its .msg text.
TEST(MsgDefinitions, EveryIdlTypeHasAText) {
  std::size_t n = 0;
  for (const auto& pkg : std::filesystem::directory_iterator(MPAR_IDL_DIR)) {
    if (!std::filesystem::is_directory(pkg.path() / "msg")) continue;
    for (const auto& f : std::filesystem::directory_iterator(pkg.path() / "msg")) {
      if (f.path().extension() != ".idl") continue;
      const std::string type = pkg.path().filename().string() + "/msg/" + f.path().stem().string();
      EXPECT_TRUE(full_schema_text(type).has_value()) << type << " (" << f.path() << ") has no .msg text";
      ++n;
    }
  }
  EXPECT_EQ(n, known_msg_types().size());
}

TEST(MsgDefinitions, ImageFullTextInRosbag2Layout) {
  const std::string expected =
      "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\n"
      "uint32 step\nuint8[] data\n" +
      kSep + "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" + kSep +
      "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";
  EXPECT_EQ(full_schema_text("sensor_msgs/msg/Image").value(), expected);
  EXPECT_EQ(full_schema_text("sensor_msgs/Image").value(), expected);
}

TEST(MsgDefinitions, DependenciesDepthFirstSortedEachOnce) {
  const std::string t = full_schema_text("tf2_msgs/msg/TFMessage").value();
  std::vector<std::string> order;
  for (size_t p = t.find("MSG: "); p != std::string::npos; p = t.find("MSG: ", p + 1)) {
    order.push_back(t.substr(p + 5, t.find('\n', p) - p - 5));
  }
  const std::vector<std::string> want = {
      "geometry_msgs/TransformStamped", "geometry_msgs/Transform", "geometry_msgs/Quaternion",
      "geometry_msgs/Vector3",          "std_msgs/Header",         "builtin_interfaces/Time"};
  EXPECT_EQ(order, want);
}

TEST(MsgDefinitions, AprilTagDetectionFieldsAsRos2Package) {
  EXPECT_EQ(msg_text("apriltag_msgs/msg/AprilTagDetection").value(),
            "string family\nint32 id\nint32 hamming\nfloat32 goodness\nfloat32 decision_margin\n"
            "Point centre\nPoint[4] corners\nfloat64[9] homography\n");
  const std::string full = full_schema_text("apriltag_msgs/msg/AprilTagDetectionArray").value();
  EXPECT_NE(full.find(kSep + "MSG: apriltag_msgs/AprilTagDetection\n"), std::string::npos);
  EXPECT_NE(full.find(kSep + "MSG: apriltag_msgs/Point\nfloat64 x\nfloat64 y\n"), std::string::npos);
}

TEST(MsgDefinitions, CameraInfoAndPointCloudDependencies) {
  const std::string ci = full_schema_text("sensor_msgs/msg/CameraInfo").value();
  EXPECT_NE(ci.find("float64[9] k\nfloat64[9] r\nfloat64[12] p\n"), std::string::npos);
  EXPECT_NE(ci.find("MSG: sensor_msgs/RegionOfInterest\n"), std::string::npos);
  const std::string pc = full_schema_text("sensor_msgs/msg/PointCloud2").value();
  EXPECT_NE(pc.find("MSG: sensor_msgs/PointField\nuint8 INT8    = 1\n"), std::string::npos);
}

TEST(MsgDefinitions, UnknownTypesAreNullopt) {
  EXPECT_FALSE(msg_text("nope/msg/Nope").has_value());
  EXPECT_FALSE(full_schema_text("sensor_msgs/msg/MagneticField").has_value());
  EXPECT_FALSE(full_schema_text("").has_value());
  EXPECT_FALSE(full_schema_text("sensor_msgs/srv/Image").has_value());
}

}  // namespace
}  // namespace mpar::bag
