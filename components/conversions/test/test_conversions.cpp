// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>

#include "mpar/conversions/geometry.hpp"
#include "mpar/conversions/image.hpp"
#include "mpar/conversions/point_cloud.hpp"

using namespace mpar::conv;

TEST(Image, RoundTripAndViewShareNoSurprises) {
  cv::Mat img(4, 5, CV_8UC3);
  cv::randu(img, 0, 255);
  auto msg = to_image_msg(img, "bgr8");
  EXPECT_EQ(msg->step(), 15u);
  const cv::Mat v = view(*msg);
  EXPECT_EQ(cv::norm(v, img, cv::NORM_INF), 0.0);
  EXPECT_EQ(v.data, msg->data().data()) << "view must not copy";
  EXPECT_EQ(to_mono8(*msg).type(), CV_8UC1);
}

TEST(Image, BadImagesAreClearErrors) {
  sensor_msgs::msg::Image msg;
  msg.encoding("yuv422");
  msg.width(2);
  msg.height(2);
  msg.step(4);
  msg.data().resize(8);
  try {
    view(msg);
    FAIL();
  } catch (const ImageError& e) {
    EXPECT_NE(std::string(e.what()).find("'yuv422' is not supported"), std::string::npos);
  }
  msg.encoding("bgr8");
  EXPECT_THROW(view(msg), ImageError);  // step 4 < 2 * 3
  msg.step(6);
  EXPECT_THROW(view(msg), ImageError);  // 8 bytes < 12
  msg.encoding("32FC1");
  msg.step(8);
  msg.data().resize(16);
  EXPECT_THROW(to_mono8(msg), ImageError);
  EXPECT_THROW(to_image_msg(cv::Mat(2, 2, CV_8UC1), "bgr8"), ImageError);
}

TEST(Geometry, TransformRoundTrip) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.1, -2.0, 3.5);
  const Eigen::Isometry3d back = from_transform_msg(to_transform_msg(T));
  EXPECT_LT((back.matrix() - T.matrix()).norm(), 1e-12);
  EXPECT_LT((from_pose_msg(to_pose_msg(T)).matrix() - T.matrix()).norm(), 1e-12);
}

TEST(Geometry, CameraInfoChecksFocalLength) {
  Eigen::Matrix3d K;
  K << 900, 0, 640, 0, 900, 360, 0, 0, 1;
  auto info = to_camera_info(K, Eigen::VectorXd::Zero(5), 1280, 720);
  EXPECT_EQ(camera_matrix(info), K);
  info.k()[0] = 0.0;
  EXPECT_THROW(camera_matrix(info), std::invalid_argument);
  info.k()[0] = NAN;
  EXPECT_THROW(camera_matrix(info), std::invalid_argument);
}

TEST(PointCloud, OrganizedRoundTripWithNaN) {
  cv::Mat xyz(2, 3, CV_32FC3, cv::Scalar(1.0f, 2.0f, 3.0f));
  xyz.at<cv::Vec3f>(1, 2) = cv::Vec3f(NAN, NAN, NAN);
  auto msg = to_cloud_msg(xyz);
  EXPECT_FALSE(msg->is_dense());
  EXPECT_EQ(msg->fields().size(), 3u);
  const cv::Mat back = from_cloud_msg(*msg);
  EXPECT_EQ(back.at<cv::Vec3f>(0, 1), cv::Vec3f(1, 2, 3));
  EXPECT_TRUE(std::isnan(back.at<cv::Vec3f>(1, 2)[0]));
  msg->fields().pop_back();
  EXPECT_THROW(from_cloud_msg(*msg), std::invalid_argument);
  sensor_msgs::msg::PointCloud2 empty;
  EXPECT_THROW(from_cloud_msg(empty), std::invalid_argument);
}
