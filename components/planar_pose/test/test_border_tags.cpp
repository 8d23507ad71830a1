// SPDX-License-Identifier: Apache-2.0
// Tags cut by the image border (issue 11, item 3), end to end on drawn images: OpenCV-drawn
// views of the wall poster (tag_board_image.hpp) near 1 m at +-35 deg, aimed so that tags are cut
// by the left, right, top or bottom border by 5-30 px, run through the AprilTag detector and
// solve_pose. libapriltag decodes some of the cut tags with their lost corners on the border;
// the default settings (border margin, robust solver) must keep every frame's content error
// within 1.5 mm, and the old behaviour (margin 0, least squares) must be visibly worse.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "mpar/apriltag_detector/detector.hpp"
#include "mpar/planar_pose/pose_estimator.hpp"
#include "synthetic_view.hpp"
#include "tag_board_image.hpp"

namespace mpar::planar_pose {
namespace {

constexpr double kDeg = M_PI / 180.0;
enum class Border { left, right, top, bottom };
const char* name(Border b) {
  return b == Border::left ? "left" : b == Border::right ? "right" : b == Border::top ? "top" : "bottom";
}

// How far (px) the most outside tag corner lies beyond `border` (negative: inside).
double outside_px(const TagMap& map, const CameraInfo& camera, const Eigen::Isometry3d& T_world_camera, Border border) {
  double worst = -1e9;
  for (const auto& tag : map.tags) {
    for (const auto& c : tag.corners_world_m) {
      if ((T_world_camera.inverse() * c).z() < 0.1) return -1e9;  // not a view of the poster
      const Eigen::Vector2d p = testing::project_px(camera, T_world_camera, c);
      const double o = border == Border::left    ? -0.5 - p.x()
                       : border == Border::right ? p.x() - (camera.width_px - 0.5)
                       : border == Border::top   ? -0.5 - p.y()
                                                 : p.y() - (camera.height_px - 0.5);
      worst = std::max(worst, o);
    }
  }
  return worst;
}

// A camera at `distance_m` / `yaw_deg` looking at the poster's centre, then panned (about its
// own y axis for left/right, x axis for top/bottom) until the poster's outermost corner lies
// `beyond_px` past the border.
Eigen::Isometry3d view_cut_by(const TagMap& map, const CameraInfo& camera, Border border, double distance_m,
                              double yaw_deg, double beyond_px) {
  const bool horizontal = border == Border::left || border == Border::right;
  const Eigen::Isometry3d centred = testing::look_at_wall(distance_m, yaw_deg * kDeg, (horizontal ? 5.0 : 0.0) * kDeg);
  auto view = [&](double pan_rad) {
    Eigen::Isometry3d T = centred;
    T.linear() =
        centred.linear() *
        Eigen::AngleAxisd(pan_rad, horizontal ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX()).toRotationMatrix();
    return T;
  };
  auto f = [&](double pan) { return outside_px(map, camera, view(pan), border) - beyond_px; };
  // Step the pan away from the centred view both ways until the poster crosses the border by the
  // wanted amount, then bisect.
  EXPECT_LT(f(0.0), 0.0);
  double b = 0.0;
  for (double step = 0.002; step <= 1.0 && b == 0.0; step += 0.002) {
    if (f(step) > 0.0)
      b = step;
    else if (f(-step) > 0.0)
      b = -step;
  }
  EXPECT_NE(b, 0.0) << name(border) << " " << distance_m << " m " << yaw_deg << " deg: no pan cuts the poster";
  double a = b > 0 ? b - 0.002 : b + 0.002;
  for (int i = 0; i < 60; ++i) {
    const double m = 0.5 * (a + b);
    (f(m) < 0.0 ? a : b) = m;
  }
  return view(0.5 * (a + b));
}

struct Frame {
  std::string label;
  double content_mm = 0.0, camera_mm = 0.0;
  bool has_pose = false;
  int border_rejected = 0, corners_rejected = 0;
  std::vector<int> rejected_ids;  // by the border margin or the outlier test
};

struct BorderTags : ::testing::Test {
  TagMap map = load_tag_map(std::string(MPAR_PARAMS_DIR) + "/tag_map_wall.yaml");
  CameraInfo camera = load_camera_info(std::string(MPAR_PARAMS_DIR) + "/calibration/camera.yaml");
  apriltag::Detector detector{apriltag::DetectorSettings{}};  // the pipeline's settings (params/sim_planar.yaml)

  // Every view: 4 borders x 2 distances x 2 yaws x 3 cut depths = 48 frames.
  template <class F>
  void for_each_view(F&& f) {
    unsigned seed = 1;
    for (Border border : {Border::left, Border::right, Border::top, Border::bottom}) {
      for (double distance : {0.95, 1.1}) {
        for (double yaw : {-35.0, 35.0}) {
          for (double beyond : {5.0, 15.0, 30.0}) {
            const Eigen::Isometry3d truth = view_cut_by(map, camera, border, distance, yaw, beyond);
            const cv::Mat image = testing::draw_tag_board(map, camera, truth, 2.0, seed++);
            const auto detected = detector.detect(image, "mono8");
            ASSERT_TRUE(detected.outcome.ok()) << detected.outcome.detail;
            std::vector<TagObservation> obs;
            for (const auto& d : detected.detections) {
              TagObservation o;
              o.id = d.id;
              o.family = d.family;
              for (int k = 0; k < 4; ++k) o.corners_px[k] = Eigen::Vector2d(d.corners_px[k].x, d.corners_px[k].y);
              obs.push_back(o);
            }
            char label[96];
            std::snprintf(label, sizeof label, "%s %.2f m %+.0f deg %.0f px", name(border), distance, yaw, beyond);
            f(std::string(label), truth, obs);
          }
        }
      }
    }
  }

  Frame solve(const std::string& label, const Eigen::Isometry3d& truth, const std::vector<TagObservation>& obs,
              const PoseSettings& settings) const {
    const PoseResult r = solve_pose(map, camera, std::nullopt, obs, PoseMethod::refined, settings);
    Frame out;
    out.label = label;
    out.has_pose = r.has_pose();
    out.content_mm = testing::wall_transfer_error_m(r.T_world_camera, truth, camera) * 1e3;
    out.camera_mm = (r.T_world_camera.translation() - truth.translation()).norm() * 1e3;
    out.border_rejected = static_cast<int>(r.border_rejected_ids.size());
    out.corners_rejected = r.corners_rejected;
    out.rejected_ids = r.border_rejected_ids;
    out.rejected_ids.insert(out.rejected_ids.end(), r.outlier_rejected_ids.begin(), r.outlier_rejected_ids.end());
    return out;
  }
};

}  // namespace

TEST_F(BorderTags, CutTagsAreRejectedAndEveryFrameStaysWithin1p5mm) {
  PoseSettings robust;  // defaults: border_margin_px 4, Huber 1 px, outlier test
  PoseSettings old = robust;
  old.border_margin_px = 0.0;
  old.huber_delta_px = 0.0;
  old.outlier_factor = 0.0;
  std::vector<Frame> fixed, before;
  int frames_with_cut_detections = 0;
  for_each_view([&](const std::string& label, const Eigen::Isometry3d& truth, const std::vector<TagObservation>& obs) {
    // Does libapriltag report tags that are not wholly in the image?
    std::vector<int> cut_ids;
    for (const auto& o : obs) {
      const auto& tag = map.tags[static_cast<std::size_t>(map.index_of(o.id))];
      bool cut = false;
      for (const auto& c : tag.corners_world_m) {
        const Eigen::Vector2d p = testing::project_px(camera, truth, c);
        cut = cut || p.x() < -0.5 || p.y() < -0.5 || p.x() > camera.width_px - 0.5 || p.y() > camera.height_px - 0.5;
      }
      if (cut) cut_ids.push_back(o.id);
    }
    frames_with_cut_detections += cut_ids.empty() ? 0 : 1;
    fixed.push_back(solve(label, truth, obs, robust));
    before.push_back(solve(label, truth, obs, old));
    // Every decoded cut tag is rejected (by the margin, or its corners by the outlier test).
    for (int id : cut_ids) {
      const auto& r = fixed.back().rejected_ids;
      EXPECT_NE(std::find(r.begin(), r.end(), id), r.end()) << label << ": cut tag " << id << " was used";
    }
  });
  ASSERT_EQ(fixed.size(), 48u);
  auto worst = [](const std::vector<Frame>& frames) {
    return *std::max_element(frames.begin(), frames.end(),
                             [](const Frame& a, const Frame& b) { return a.content_mm < b.content_mm; });
  };
  for (std::size_t i = 0; i < fixed.size(); ++i) {
    EXPECT_TRUE(fixed[i].has_pose) << fixed[i].label;
    std::printf(
        "%-28s content %.3f mm (old %.3f mm), camera %.2f mm (old %.2f mm), border-rejected %d, outlier corners %d\n",
        fixed[i].label.c_str(), fixed[i].content_mm, before[i].content_mm, fixed[i].camera_mm, before[i].camera_mm,
        fixed[i].border_rejected, fixed[i].corners_rejected);
  }
  const Frame w = worst(fixed), wb = worst(before);
  std::printf(
      "worst content error: %.3f mm (%s) with the defaults, %.3f mm (%s) with margin 0 and least squares; "
      "%d of 48 frames had a cut tag decoded\n",
      w.content_mm, w.label.c_str(), wb.content_mm, wb.label.c_str(), frames_with_cut_detections);
  // The views really exercise the defect: libapriltag decodes cut tags (measured: 22 of 48 frames).
  EXPECT_GE(frames_with_cut_detections, 10);
  // Measured 0.37 mm; the bound is 1.5 mm.
  EXPECT_LE(w.content_mm, 1.5);
  // The negative control: margin 0 and least squares, measured 5.38 mm worst (the 2-5 mm of the issue).
  EXPECT_GT(wb.content_mm, 2.0);
  EXPECT_GT(wb.content_mm, 4.0 * w.content_mm);
}

}  // namespace mpar::planar_pose
