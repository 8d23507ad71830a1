// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "mpar/planar_pose/rig_extrinsics.hpp"
#include "mpar/projection_planar/warp.hpp"

namespace mpar::projection_planar {
namespace {

const std::string kParams = MPAR_PARAMS_DIR;
constexpr double kDeg = M_PI / 180.0;

// Projector looking at world point `target` on the wall from `distance_m`, turned by yaw/pitch.
Eigen::Isometry3d projector_pose(double distance_m, double yaw_rad, double pitch_rad,
                                 const Eigen::Vector3d& target = Eigen::Vector3d::Zero()) {
  const Eigen::Matrix3d turn =
      (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Vector3d position = target + turn * Eigen::Vector3d(0, 0, distance_m);
  const Eigen::Vector3d z = (target - position).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitY()).normalized();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = position;
  return T;
}

std::array<Eigen::Vector3d, 4> rect(double x0, double y0, double x1, double y1) {
  return {Eigen::Vector3d(x0, y1, 0), Eigen::Vector3d(x1, y1, 0), Eigen::Vector3d(x1, y0, 0),
          Eigen::Vector3d(x0, y0, 0)};
}

// A black 200x100 image with a white 3x3 block centred on pixel (60, 40).
cv::Mat dot_image() {
  cv::Mat img(100, 200, CV_8UC3, cv::Scalar::all(0));
  img(cv::Rect(59, 39, 3, 3)).setTo(cv::Scalar::all(255));
  return img;
}

// Intensity-weighted centroid of the frame within a window around `guess`.
Eigen::Vector2d blob_centroid(const cv::Mat& frame, const Eigen::Vector2d& guess, int half = 15) {
  cv::Mat grey;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  double sw = 0, sx = 0, sy = 0;
  for (int y = static_cast<int>(guess.y()) - half; y <= static_cast<int>(guess.y()) + half; ++y) {
    for (int x = static_cast<int>(guess.x()) - half; x <= static_cast<int>(guess.x()) + half; ++x) {
      if (x < 0 || y < 0 || x >= grey.cols || y >= grey.rows) continue;
      const double w = grey.at<uint8_t>(y, x);
      sw += w;
      sx += w * x;
      sy += w * y;
    }
  }
  return sw > 0 ? Eigen::Vector2d(sx / sw, sy / sw) : Eigen::Vector2d(-1, -1);
}

Eigen::Vector2d project(const planar_pose::CameraInfo& p, const Eigen::Isometry3d& T_world_projector,
                        const Eigen::Vector3d& world) {
  return (p.K * (T_world_projector.inverse() * world)).hnormalized();
}

struct Warp : ::testing::Test {
  planar_pose::CameraInfo projector = planar_pose::load_camera_info(kParams + "/calibration/projector.yaml");
  Content content;
  void SetUp() override { content.items.push_back(make_content_item("dot", dot_image(), rect(-0.1, 0.15, 0.1, 0.25))); }
  Eigen::Vector3d dot_world() const {
    return {(content.items[0].H_plane_image * Eigen::Vector3d(60, 40, 1)).hnormalized().x(),
            (content.items[0].H_plane_image * Eigen::Vector3d(60, 40, 1)).hnormalized().y(), 0.0};
  }
};

}  // namespace

TEST(PlaneHomography, IsKTimesR1R2T) {
  Eigen::Matrix3d k;
  k << 1500, 0, 959.5, 0, 1500, 539.5, 0, 0, 1;
  const Eigen::Isometry3d T_projector_world = projector_pose(1.2, 0.3, -0.1).inverse();
  const Eigen::Matrix3d h = plane_to_projector_homography(k, T_projector_world);
  for (const Eigen::Vector3d& w : {Eigen::Vector3d(0.1, 0.2, 0), Eigen::Vector3d(-0.4, -0.3, 0)}) {
    const Eigen::Vector2d direct = (k * (T_projector_world * w)).hnormalized();
    const Eigen::Vector2d via_h = (h * Eigen::Vector3d(w.x(), w.y(), 1)).hnormalized();
    EXPECT_LT((direct - via_h).norm(), 1e-9);
  }
}

TEST_F(Warp, WorldPointLandsWhereKpTPredicts) {
  // The world point under the dot must be drawn at K_p T_projector_world X within 0.5 px.
  PlanarWarper warper(content, projector);
  cv::Mat frame;
  for (double yaw_deg : {-35.0, 0.0, 20.0}) {
    for (double distance : {0.9, 1.2, 1.4}) {
      const Eigen::Isometry3d T_world_projector = projector_pose(distance, yaw_deg * kDeg, 5 * kDeg);
      const WarpStats stats = warper.render(T_world_projector, frame);
      ASSERT_EQ(stats.items_drawn, 1);
      ASSERT_EQ(frame.size(), cv::Size(1920, 1080));
      ASSERT_EQ(frame.type(), CV_8UC3);
      const Eigen::Vector2d predicted = project(projector, T_world_projector, dot_world());
      const Eigen::Vector2d via_h =
          (warper.item_homography(0, T_world_projector.inverse()) * Eigen::Vector3d(60, 40, 1)).hnormalized();
      EXPECT_LT((via_h - predicted).norm(), 1e-9);
      const Eigen::Vector2d seen = blob_centroid(frame, predicted);
      EXPECT_LT((seen - predicted).norm(), 0.5) << "yaw " << yaw_deg << " d " << distance << " seen "
                                                << seen.transpose() << " predicted " << predicted.transpose();
    }
  }
}

TEST_F(Warp, ItemCornersAndBackground) {
  Content white;
  white.items.push_back(
      make_content_item("white", cv::Mat(50, 100, CV_8UC3, cv::Scalar::all(255)), rect(-0.2, -0.1, 0.2, 0.1)));
  PlanarWarper warper(white, projector);
  const Eigen::Isometry3d pose = projector_pose(1.0, 0.0, 0.0);
  cv::Mat frame;
  warper.render(pose, frame);
  // Inside: white; just outside the projected corners: black.
  const Eigen::Vector2d tl = project(projector, pose, white.items[0].corners_world_m[0]);
  const Eigen::Vector2d br = project(projector, pose, white.items[0].corners_world_m[2]);
  // One source pixel is ~6 projector pixels here; the edge ramp spans +-3 px around the edge.
  EXPECT_EQ(frame.at<cv::Vec3b>(cvRound(tl.y()) + 5, cvRound(tl.x()) + 5), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(frame.at<cv::Vec3b>(cvRound(br.y()) - 5, cvRound(br.x()) - 5), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(frame.at<cv::Vec3b>(cvRound(tl.y()) - 5, cvRound(tl.x()) - 5), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(frame.at<cv::Vec3b>(cvRound(br.y()) + 5, cvRound(br.x()) + 5), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(frame.at<cv::Vec3b>(5, 5), cv::Vec3b(0, 0, 0));
  // Area: 0.4 m x 0.2 m at 1 m is (0.4 fx) x (0.2 fy) px; the edge ramps put 50 % on the true
  // edge, so the summed coverage is the exact area.
  cv::Mat grey;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  const double area = 0.4 * projector.K(0, 0) * 0.2 * projector.K(1, 1);
  EXPECT_NEAR(cv::sum(grey)[0] / 255.0, area, 0.002 * area);
  // The row through the middle: 50 % crossing within 0.25 px of the projected left edge.
  const int row = cvRound((tl.y() + br.y()) / 2);
  int crossings = 0;
  for (int x = cvRound(tl.x()) - 4; x < cvRound(tl.x()) + 4; ++x) {
    const double a = grey.at<uint8_t>(row, x), b = grey.at<uint8_t>(row, x + 1);
    if (a < 127.5 && b >= 127.5) {
      EXPECT_NEAR(x + (127.5 - a) / (b - a), tl.x(), 0.25);
      ++crossings;
    }
  }
  for (int x = cvRound(br.x()) - 4; x < cvRound(br.x()) + 4; ++x) {
    const double a = grey.at<uint8_t>(row, x), b = grey.at<uint8_t>(row, x + 1);
    if (a >= 127.5 && b < 127.5) {
      EXPECT_NEAR(x + (a - 127.5) / (a - b), br.x(), 0.25);
      ++crossings;
    }
  }
  EXPECT_EQ(crossings, 2);
}

TEST_F(Warp, LaterItemsDrawOverEarlierOnesAndOffscreenItemsAreSkipped) {
  Content two;
  two.items.push_back(
      make_content_item("red", cv::Mat(10, 10, CV_8UC3, cv::Scalar(0, 0, 255)), rect(-0.1, -0.1, 0.1, 0.1)));
  two.items.push_back(
      make_content_item("blue", cv::Mat(10, 10, CV_8UC3, cv::Scalar(255, 0, 0)), rect(0.0, -0.1, 0.2, 0.1)));
  two.items.push_back(
      make_content_item("far", cv::Mat(10, 10, CV_8UC3, cv::Scalar(0, 255, 0)), rect(5.0, 0, 5.1, 0.1)));
  PlanarWarper warper(two, projector);
  const Eigen::Isometry3d pose = projector_pose(1.0, 0.0, 0.0);
  cv::Mat frame;
  const WarpStats stats = warper.render(pose, frame);
  EXPECT_EQ(stats.items_drawn, 2);
  EXPECT_EQ(stats.items_outside, 1);
  const Eigen::Vector2d left = project(projector, pose, Eigen::Vector3d(-0.05, 0, 0));
  const Eigen::Vector2d overlap = project(projector, pose, Eigen::Vector3d(0.05, 0, 0));
  EXPECT_EQ(frame.at<cv::Vec3b>(cvRound(left.y()), cvRound(left.x())), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(frame.at<cv::Vec3b>(cvRound(overlap.y()), cvRound(overlap.x())), cv::Vec3b(255, 0, 0));
  // Projector behind the wall: nothing drawn, counted as behind.
  Eigen::Isometry3d behind = pose;
  behind.translation().z() = -1.0;
  const WarpStats back = warper.render(behind, frame);
  EXPECT_EQ(back.items_drawn, 0);
  EXPECT_EQ(back.items_behind, 3);
  EXPECT_EQ(cv::countNonZero(frame.reshape(1)), 0);
}

TEST_F(Warp, DistortionPrecompensationPutsPointAtDistortedPixel) {
  planar_pose::CameraInfo lens = projector;
  lens.D = {-0.12, 0.03, 0.0, 0.0, 0.0};
  PlanarWarper warper(content, lens, WarpSettings{true});
  const Eigen::Isometry3d pose = projector_pose(1.0, 15 * kDeg, 0.0, Eigen::Vector3d(0.25, -0.1, 0));
  cv::Mat frame;
  warper.render(pose, frame);
  const Eigen::Vector2d ideal = project(lens, pose, dot_world());
  const Eigen::Vector2d physical = planar_pose::distort_pixels(lens, {ideal})[0];
  ASSERT_GT((physical - ideal).norm(), 5.0);  // the lens matters here
  const Eigen::Vector2d seen = blob_centroid(frame, physical);
  EXPECT_LT((seen - physical).norm(), 0.5) << seen.transpose() << " vs " << physical.transpose();
  // Without pre-compensation the dot sits at the ideal pixel, off by the distortion.
  PlanarWarper plain(content, lens, WarpSettings{false});
  plain.render(pose, frame);
  EXPECT_LT((blob_centroid(frame, ideal) - ideal).norm(), 0.5);
}

TEST(WarpShipped, AllShippedItemsVisibleFromTheRig) {
  const Content content = load_content(kParams + "/content_planar.yaml");
  const auto projector = planar_pose::load_camera_info(kParams + "/calibration/projector.yaml");
  const auto rig = planar_pose::load_rig_extrinsics(kParams + "/calibration/camera_projector_extrinsics.yaml");
  PlanarWarper warper(content, projector);
  cv::Mat frame;
  // The paper's experiment 3 sweeps: distance 0.9-1.4 m head-on, angle -40..40 deg at 1.2 m,
  // with either the camera or the projector aimed at the grid centre (the sim can anchor either).
  const std::vector<std::pair<double, double>> poses{{0.9, 0.0},   {1.1, 0.0},  {1.4, 0.0}, {1.2, -40.0},
                                                     {1.2, -20.0}, {1.2, 20.0}, {1.2, 40.0}};
  for (const bool camera_anchor : {true, false}) {
    for (const auto& [distance, yaw_deg] : poses) {
      const Eigen::Isometry3d aimed = projector_pose(distance, yaw_deg * kDeg, 0.0);
      const Eigen::Isometry3d T_world_projector = camera_anchor ? aimed * rig.T_parent_child : aimed;
      const WarpStats stats = warper.render(T_world_projector, frame);
      EXPECT_EQ(stats.items_drawn, 4) << distance << " " << yaw_deg;
      // Every corner inside the projector frame.
      for (const auto& item : content.items) {
        for (const auto& c : item.corners_world_m) {
          const Eigen::Vector2d p = project(projector, T_world_projector, c);
          EXPECT_TRUE(p.x() >= 0 && p.y() >= 0 && p.x() < 1920 && p.y() < 1080)
              << item.name << " at d=" << distance << " yaw=" << yaw_deg << (camera_anchor ? " camera" : " projector")
              << " aimed: " << p.transpose();
        }
      }
    }
  }
}

TEST(WarpErrors, BadProjectorOrEmptyContentThrow) {
  planar_pose::CameraInfo bad;
  bad.width_px = 1920;
  bad.height_px = 1080;
  bad.K(0, 0) = 0.0;
  Content one;
  one.items.push_back(make_content_item("x", cv::Mat(2, 2, CV_8UC3), rect(0, 0, 0.1, 0.1)));
  EXPECT_THROW(PlanarWarper(one, bad), std::invalid_argument);
  planar_pose::CameraInfo good = bad;
  good.K(0, 0) = 1000.0;
  good.K(1, 1) = 1000.0;
  EXPECT_THROW(PlanarWarper(Content{}, good), std::invalid_argument);
}

}  // namespace mpar::projection_planar
