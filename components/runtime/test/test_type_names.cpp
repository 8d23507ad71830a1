// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <mpar/msgs/apriltag_msgs/AprilTagDetection.hpp>
#include <mpar/msgs/apriltag_msgs/AprilTagDetectionArray.hpp>
#include <mpar/msgs/apriltag_msgs/Point.hpp>
#include <mpar/msgs/builtin_interfaces/Time.hpp>
#include <mpar/msgs/diagnostic_msgs/DiagnosticArray.hpp>
#include <mpar/msgs/diagnostic_msgs/DiagnosticStatus.hpp>
#include <mpar/msgs/diagnostic_msgs/KeyValue.hpp>
#include <mpar/msgs/geometry_msgs/Point.hpp>
#include <mpar/msgs/geometry_msgs/Pose.hpp>
#include <mpar/msgs/geometry_msgs/PoseStamped.hpp>
#include <mpar/msgs/geometry_msgs/PoseWithCovariance.hpp>
#include <mpar/msgs/geometry_msgs/PoseWithCovarianceStamped.hpp>
#include <mpar/msgs/geometry_msgs/Quaternion.hpp>
#include <mpar/msgs/geometry_msgs/Transform.hpp>
#include <mpar/msgs/geometry_msgs/TransformStamped.hpp>
#include <mpar/msgs/geometry_msgs/Twist.hpp>
#include <mpar/msgs/geometry_msgs/TwistWithCovariance.hpp>
#include <mpar/msgs/geometry_msgs/Vector3.hpp>
#include <mpar/msgs/mpar_msgs/ProjectionCheck.hpp>
#include <mpar/msgs/mpar_msgs/ProjectionError.hpp>
#include <mpar/msgs/mpar_msgs/ProjectionStatus.hpp>
#include <mpar/msgs/mpar_msgs/ProjectorCorrection.hpp>
#include <mpar/msgs/mpar_msgs/ProjectorFrameTiming.hpp>
#include <mpar/msgs/mpar_msgs/ProjectorShown.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/nav_msgs/Odometry.hpp>
#include <mpar/msgs/rosgraph_msgs/Clock.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/sensor_msgs/CompressedImage.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/sensor_msgs/Imu.hpp>
#include <mpar/msgs/sensor_msgs/PointCloud2.hpp>
#include <mpar/msgs/sensor_msgs/PointField.hpp>
#include <mpar/msgs/sensor_msgs/RegionOfInterest.hpp>
#include <mpar/msgs/std_msgs/Header.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>

namespace {

template <class T>
void expect_wire_name(const std::string& expected_ros_name) {
  typename mpar::rt::TypeSupport<T>::PubSubType type;
  EXPECT_EQ(mpar::rt::TypeSupport<T>::ros_name(), expected_ros_name);
  // ROS 2's mangling: pkg/msg/Type -> pkg::msg::dds_::Type_
  const auto slash1 = expected_ros_name.find('/');
  const auto slash2 = expected_ros_name.rfind('/');
  const std::string wire =
      expected_ros_name.substr(0, slash1) + "::msg::dds_::" + expected_ros_name.substr(slash2 + 1) + "_";
  EXPECT_EQ(std::string(type.getName()), wire);
}

}  // namespace

TEST(Messages, EveryTypeRegistersTheRos2WireName) {
  expect_wire_name<apriltag_msgs::msg::AprilTagDetection>("apriltag_msgs/msg/AprilTagDetection");
  expect_wire_name<apriltag_msgs::msg::AprilTagDetectionArray>("apriltag_msgs/msg/AprilTagDetectionArray");
  expect_wire_name<apriltag_msgs::msg::Point>("apriltag_msgs/msg/Point");
  expect_wire_name<builtin_interfaces::msg::Time>("builtin_interfaces/msg/Time");
  expect_wire_name<diagnostic_msgs::msg::DiagnosticArray>("diagnostic_msgs/msg/DiagnosticArray");
  expect_wire_name<diagnostic_msgs::msg::DiagnosticStatus>("diagnostic_msgs/msg/DiagnosticStatus");
  expect_wire_name<diagnostic_msgs::msg::KeyValue>("diagnostic_msgs/msg/KeyValue");
  expect_wire_name<geometry_msgs::msg::Point>("geometry_msgs/msg/Point");
  expect_wire_name<geometry_msgs::msg::Pose>("geometry_msgs/msg/Pose");
  expect_wire_name<geometry_msgs::msg::PoseStamped>("geometry_msgs/msg/PoseStamped");
  expect_wire_name<geometry_msgs::msg::PoseWithCovariance>("geometry_msgs/msg/PoseWithCovariance");
  expect_wire_name<geometry_msgs::msg::PoseWithCovarianceStamped>("geometry_msgs/msg/PoseWithCovarianceStamped");
  expect_wire_name<geometry_msgs::msg::Quaternion>("geometry_msgs/msg/Quaternion");
  expect_wire_name<geometry_msgs::msg::Transform>("geometry_msgs/msg/Transform");
  expect_wire_name<geometry_msgs::msg::TransformStamped>("geometry_msgs/msg/TransformStamped");
  expect_wire_name<geometry_msgs::msg::Twist>("geometry_msgs/msg/Twist");
  expect_wire_name<geometry_msgs::msg::TwistWithCovariance>("geometry_msgs/msg/TwistWithCovariance");
  expect_wire_name<geometry_msgs::msg::Vector3>("geometry_msgs/msg/Vector3");
  expect_wire_name<mpar_msgs::msg::ProjectionCheck>("mpar_msgs/msg/ProjectionCheck");
  expect_wire_name<mpar_msgs::msg::ProjectionError>("mpar_msgs/msg/ProjectionError");
  expect_wire_name<mpar_msgs::msg::ProjectorCorrection>("mpar_msgs/msg/ProjectorCorrection");
  expect_wire_name<mpar_msgs::msg::ProjectorFrameTiming>("mpar_msgs/msg/ProjectorFrameTiming");
  expect_wire_name<mpar_msgs::msg::ProjectorShown>("mpar_msgs/msg/ProjectorShown");
  expect_wire_name<nav_msgs::msg::Odometry>("nav_msgs/msg/Odometry");
  expect_wire_name<mpar_msgs::msg::ProjectionStatus>("mpar_msgs/msg/ProjectionStatus");
  expect_wire_name<mpar_msgs::msg::TrackingStatus>("mpar_msgs/msg/TrackingStatus");
  expect_wire_name<rosgraph_msgs::msg::Clock>("rosgraph_msgs/msg/Clock");
  expect_wire_name<sensor_msgs::msg::CameraInfo>("sensor_msgs/msg/CameraInfo");
  expect_wire_name<sensor_msgs::msg::CompressedImage>("sensor_msgs/msg/CompressedImage");
  expect_wire_name<sensor_msgs::msg::Imu>("sensor_msgs/msg/Imu");
  expect_wire_name<sensor_msgs::msg::Image>("sensor_msgs/msg/Image");
  expect_wire_name<sensor_msgs::msg::PointCloud2>("sensor_msgs/msg/PointCloud2");
  expect_wire_name<sensor_msgs::msg::PointField>("sensor_msgs/msg/PointField");
  expect_wire_name<sensor_msgs::msg::RegionOfInterest>("sensor_msgs/msg/RegionOfInterest");
  expect_wire_name<std_msgs::msg::Header>("std_msgs/msg/Header");
  expect_wire_name<tf2_msgs::msg::TFMessage>("tf2_msgs/msg/TFMessage");
}
