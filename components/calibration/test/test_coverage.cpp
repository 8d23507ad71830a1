// SPDX-License-Identifier: Apache-2.0
// Coverage of a calibration session on synthetic views (pinhole camera and projector at known board
// poses): the covered fractions are the grid cells the points fall in, a repeated view adds nothing,
// fronto-parallel views are never enough (the next need is tilt), a varied set is, the tilt is
// estimated from the camera points when no pose is given, and the coverage images show the points
// where they are.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include <mpar/testing/readme_parameters.hpp>

#include "mpar/calibration/coverage.hpp"
#include "synthetic_views.hpp"

namespace mpar::calibration {
namespace {

using testing::board_pose;
using testing::board_view;
using testing::projected_centre;
using testing::synthetic_rig;
using testing::SyntheticRig;

Coverage make_coverage(const SyntheticRig& rig, const CoverageSettings& s = {}) {
  return Coverage(s, rig.camera.width_px, rig.camera.height_px, rig.projector.width_px, rig.projector.height_px);
}

// The board where the projector throws its image at depth z, shifted by (dx, dy) m and tilted.
Eigen::Isometry3d pose_in_projection(const SyntheticRig& rig, double z_m, double dx_m, double dy_m, double rx_deg,
                                     double ry_deg) {
  const Eigen::Vector3d c = projected_centre(rig, z_m);
  return board_pose(c.x() + dx_m, c.y() + dy_m, z_m, rx_deg, ry_deg);
}

// Cells an independent count gives: OpenCV pixel convention, the image spans [-0.5, size - 0.5).
std::set<std::pair<int, int>> cells_of(const std::vector<CalibrationView>& views, bool camera, int w, int h, int cols,
                                       int rows) {
  std::set<std::pair<int, int>> cells;
  for (const auto& v : views) {
    for (const auto& o : v.points) {
      const auto& p = camera ? o.camera_px : o.projector_px;
      if (!p) continue;
      cells.insert({static_cast<int>((p->x() + 0.5) / w * cols), static_cast<int>((p->y() + 0.5) / h * rows)});
    }
  }
  return cells;
}

TEST(Coverage, FractionsAreTheCellsThePointsFallIn) {
  const SyntheticRig rig = synthetic_rig();
  Coverage coverage = make_coverage(rig);
  EXPECT_EQ(coverage.views(), 0);
  EXPECT_EQ(coverage.camera_coverage(), 0.0);
  EXPECT_EQ(coverage.next_need(), CoverageNeed::first_view);
  const std::vector<Eigen::Isometry3d> poses = {pose_in_projection(rig, 1.0, 0.0, 0.0, 0, 0),
                                                pose_in_projection(rig, 0.8, -0.3, 0.1, 0, 20)};
  std::vector<CalibrationView> views;
  for (const auto& T : poses) {
    views.push_back(board_view(rig, T));
    coverage.add(views.back(), &T);
  }
  ASSERT_EQ(coverage.views(), 2);
  const auto camera_cells = cells_of(views, true, 1280, 720, 8, 6);
  const auto projector_cells = cells_of(views, false, 1920, 1080, 8, 6);
  std::printf("two views: camera %zu cells, projector %zu cells of 48\n", camera_cells.size(), projector_cells.size());
  EXPECT_DOUBLE_EQ(coverage.camera_coverage(), camera_cells.size() / 48.0);
  EXPECT_DOUBLE_EQ(coverage.projector_coverage(), projector_cells.size() / 48.0);
  // The board (0.72 m) covers a minority of the camera image (93 deg wide) but much of the
  // projector's (64 deg): the fractions differ, so a mix-up of the two would show.
  EXPECT_LT(coverage.camera_coverage(), 0.5);
  EXPECT_GT(coverage.projector_coverage(), coverage.camera_coverage());
}

TEST(Coverage, RepeatedViewAddsNothingAndANewOneDoes) {
  const SyntheticRig rig = synthetic_rig();
  Coverage coverage = make_coverage(rig);
  const Eigen::Isometry3d T = pose_in_projection(rig, 1.0, 0.0, 0.0, 5, 5);
  const CalibrationView view = board_view(rig, T);
  const ViewNovelty first = coverage.novelty(view, &T);
  EXPECT_TRUE(first.usable);
  EXPECT_TRUE(first.adds_coverage);
  EXPECT_GT(first.new_camera_cells, 0);
  EXPECT_TRUE(std::isnan(first.tilt_from_nearest_deg));  // nothing to compare with yet
  EXPECT_NEAR(first.tilt_about_vertical_deg, 5.0, 1e-9);
  coverage.add(view, &T);

  const ViewNovelty again = coverage.novelty(view, &T);
  EXPECT_EQ(again.new_camera_cells, 0);
  EXPECT_EQ(again.new_projector_cells, 0);
  EXPECT_NEAR(again.tilt_from_nearest_deg, 0.0, 1e-6);
  EXPECT_TRUE(again.usable);
  EXPECT_FALSE(again.adds_coverage);

  // The same place turned by 15 deg more about the vertical axis: the tilt alone adds (14.94 deg
  // between the normals, the turn being applied after the 5 deg about the horizontal axis).
  const Eigen::Isometry3d tilted = pose_in_projection(rig, 1.0, 0.0, 0.0, 5, 20);
  const ViewNovelty tilt = coverage.novelty(board_view(rig, tilted), &tilted);
  const double normals_deg = 180.0 / M_PI * std::acos(T.linear().col(2).dot(tilted.linear().col(2)));
  EXPECT_NEAR(tilt.tilt_from_nearest_deg, normals_deg, 1e-9);
  EXPECT_GT(tilt.tilt_from_nearest_deg, CoverageSettings{}.min_new_tilt_deg);
  EXPECT_TRUE(tilt.adds_coverage);

  // Shifted towards the lower left: new cells in both images.
  const Eigen::Isometry3d shifted = pose_in_projection(rig, 1.0, -0.35, 0.2, 5, 5);
  const ViewNovelty moved = coverage.novelty(board_view(rig, shifted), &shifted);
  EXPECT_GT(moved.new_camera_cells, 0);
  EXPECT_GT(moved.new_projector_cells, 0);
  EXPECT_TRUE(moved.adds_coverage);
}

TEST(Coverage, ViewsWithTooFewPointsAreNotUsable) {
  const SyntheticRig rig = synthetic_rig();
  Coverage coverage = make_coverage(rig);
  const Eigen::Isometry3d T = pose_in_projection(rig, 1.0, 0.0, 0.0, 0, 0);
  CalibrationView view = board_view(rig, T);
  // Before the patterns are shown a candidate has camera points only: judged by them.
  CalibrationView camera_only = view;
  for (auto& o : camera_only.points) o.projector_px.reset();
  const ViewNovelty candidate = coverage.novelty(camera_only, &T);
  EXPECT_TRUE(candidate.usable);
  EXPECT_TRUE(candidate.adds_coverage);
  EXPECT_EQ(candidate.new_projector_cells, 0);
  // With projector points, but fewer than min_points_per_view of them (5 of 10): not usable, and
  // add() ignores it.
  int kept = 0;
  for (auto& o : view.points) {
    if (o.projector_px && kept++ >= 5) o.projector_px.reset();
  }
  const ViewNovelty few = coverage.novelty(view, &T);
  EXPECT_FALSE(few.usable);
  EXPECT_FALSE(few.adds_coverage);
  EXPECT_EQ(few.projector_points, 5);
  coverage.add(view, &T);
  EXPECT_EQ(coverage.views(), 0);
  EXPECT_EQ(coverage.projector_coverage(), 0.0);
}

TEST(Coverage, CandidateProjectorPointsArePredictedWithAProjectorModel) {
  const SyntheticRig rig = synthetic_rig();
  Coverage coverage = make_coverage(rig);
  coverage.set_camera_model(rig.camera.K);
  coverage.set_projector_model(rig.projector.K, rig.T_camera_projector);
  const Eigen::Isometry3d first = pose_in_projection(rig, 1.0, 0.0, 0.0, 0, 10);
  coverage.add(board_view(rig, first), &first);
  // A candidate further down and left, camera points only (before its patterns): its predicted
  // projector cells are those the measured view then reaches (exact model, no noise), with the
  // pose given and with the pose from the camera points.
  const Eigen::Isometry3d next = pose_in_projection(rig, 1.1, -0.25, 0.2, 15, 0);
  const CalibrationView measured = board_view(rig, next);
  CalibrationView candidate = measured;
  for (auto& o : candidate.points) o.projector_px.reset();
  const ViewNovelty truth = coverage.novelty(measured, &next);
  for (const Eigen::Isometry3d* T : {&next, static_cast<const Eigen::Isometry3d*>(nullptr)}) {
    const ViewNovelty predicted = coverage.novelty(candidate, T);
    EXPECT_TRUE(predicted.projector_predicted);
    EXPECT_FALSE(truth.projector_predicted);
    EXPECT_GT(truth.new_projector_cells, 0);
    EXPECT_EQ(predicted.new_projector_cells, truth.new_projector_cells);
    EXPECT_EQ(predicted.projector_points, truth.projector_points);
    EXPECT_TRUE(predicted.adds_coverage);
  }
  // Far to the side the camera (93 deg wide) still sees the board, the projector (64 deg) does
  // not: refused before any pattern is shown.
  const Eigen::Isometry3d aside = board_pose(-1.3, 0.0, 1.0, 0, 0);
  CalibrationView outside = board_view(rig, aside);
  for (auto& o : outside.points) o.projector_px.reset();
  const ViewNovelty refused = coverage.novelty(outside, &aside);
  EXPECT_GE(refused.camera_points, 10);
  EXPECT_TRUE(refused.projector_predicted);
  EXPECT_LT(refused.projector_points, 10);
  EXPECT_FALSE(refused.usable);
  EXPECT_FALSE(refused.adds_coverage);
}

// Views over the projected area at 0.8-1.4 m, shifted across it: `tilted` gives each view a tilt
// of up to +-25 deg about alternately the vertical and the horizontal axis.
std::vector<Eigen::Isometry3d> view_set(const SyntheticRig& rig, bool tilted) {
  struct P {
    double z, dx, dy, rx, ry;
  };
  const std::vector<P> poses = {
      {1.0, 0.0, 0.0, 0, 0},    {0.8, -0.3, -0.15, 25, 0},  {0.8, 0.3, -0.15, -25, 0},  {0.8, -0.3, 0.15, 0, 25},
      {0.8, 0.3, 0.15, 0, -25}, {1.2, -0.45, 0.0, 15, 15},  {1.2, 0.45, 0.0, -15, -15}, {1.4, 0.0, -0.3, 20, -20},
      {1.4, 0.0, 0.3, -20, 20}, {0.9, -0.4, 0.25, 10, -10}, {0.9, 0.4, -0.25, -10, 10},
  };
  std::vector<Eigen::Isometry3d> out;
  for (const auto& p : poses)
    out.push_back(pose_in_projection(rig, p.z, p.dx, p.dy, tilted ? p.rx : 0, tilted ? p.ry : 0));
  return out;
}

TEST(Coverage, FrontoParallelViewsAreNotEnough) {
  const SyntheticRig rig = synthetic_rig();
  Coverage coverage = make_coverage(rig);
  for (const auto& T : view_set(rig, false)) coverage.add(board_view(rig, T), &T);
  std::printf("fronto-parallel: %d views, camera %.3f, projector %.3f, tilt spread %.2f / %.2f deg; %s\n",
              coverage.views(), coverage.camera_coverage(), coverage.projector_coverage(),
              coverage.tilt_spread_about_vertical_deg(), coverage.tilt_spread_about_horizontal_deg(),
              coverage.guidance().c_str());
  EXPECT_EQ(coverage.views(), 11);
  EXPECT_LT(coverage.tilt_spread_about_vertical_deg(), 1e-9);
  EXPECT_FALSE(coverage.enough());
  EXPECT_EQ(coverage.next_need(), CoverageNeed::tilt_about_vertical);
  EXPECT_NE(coverage.guidance().find("tilt"), std::string::npos);
}

TEST(Coverage, VariedViewsAreEnough) {
  const SyntheticRig rig = synthetic_rig();
  Coverage coverage = make_coverage(rig);
  const auto poses = view_set(rig, true);
  int added = 0;
  for (const auto& T : poses) {
    const CalibrationView view = board_view(rig, T);
    const ViewNovelty n = coverage.novelty(view, &T);
    EXPECT_TRUE(n.adds_coverage) << "view " << added << ": " << n.why;
    coverage.add(view, &T);
    ++added;
    std::printf("after %d views: need %s, camera %.3f, projector %.3f, spread %.1f / %.1f deg; %s\n", added,
                coverage_need_name(coverage.next_need()), coverage.camera_coverage(), coverage.projector_coverage(),
                coverage.tilt_spread_about_vertical_deg(), coverage.tilt_spread_about_horizontal_deg(),
                coverage.guidance().c_str());
    // Five views never suffice with min_views 6, however they are placed.
    if (added < 6) {
      EXPECT_FALSE(coverage.enough());
    }
  }
  // The tilts of the set: -25..25 about both axes (board normals, 50 deg spread).
  EXPECT_NEAR(coverage.tilt_spread_about_vertical_deg(), 50.0, 1e-6);
  EXPECT_NEAR(coverage.tilt_spread_about_horizontal_deg(), 50.0, 1e-6);
  EXPECT_TRUE(coverage.enough()) << coverage.guidance();
  EXPECT_EQ(coverage.next_need(), CoverageNeed::none);
  // Stricter demands than the set meets are not enough.
  CoverageSettings strict;
  strict.min_camera_coverage = 0.99;  // the set reaches 0.958
  Coverage strict_coverage = make_coverage(rig, strict);
  for (const auto& T : poses) strict_coverage.add(board_view(rig, T), &T);
  EXPECT_EQ(strict_coverage.next_need(), CoverageNeed::camera_coverage);
  EXPECT_NE(strict_coverage.guidance().find("camera image"), std::string::npos);
}

TEST(Coverage, TiltIsEstimatedFromTheCameraPointsWithACameraModel) {
  const SyntheticRig rig = synthetic_rig();
  const Eigen::Isometry3d T = pose_in_projection(rig, 1.1, 0.1, 0.0, -12, 18);
  const CalibrationView view = board_view(rig, T);
  Coverage without_model = make_coverage(rig);
  const ViewNovelty unknown = without_model.novelty(view, nullptr);
  EXPECT_TRUE(std::isnan(unknown.tilt_about_vertical_deg));
  EXPECT_TRUE(unknown.adds_coverage);  // new cells still count
  Coverage with_model = make_coverage(rig);
  with_model.set_camera_model(rig.camera.K);
  const ViewNovelty estimated = with_model.novelty(view, nullptr);
  const ViewNovelty given = with_model.novelty(view, &T);
  std::printf("tilt from the points: %.6f / %.6f deg, from the pose %.6f / %.6f deg\n",
              estimated.tilt_about_vertical_deg, estimated.tilt_about_horizontal_deg, given.tilt_about_vertical_deg,
              given.tilt_about_horizontal_deg);
  // Noise-free points and the exact K: PnP recovers the tilt to numerical precision (measured
  // < 1e-6 deg).
  EXPECT_NEAR(estimated.tilt_about_vertical_deg, given.tilt_about_vertical_deg, 1e-4);
  EXPECT_NEAR(estimated.tilt_about_horizontal_deg, given.tilt_about_horizontal_deg, 1e-4);
  // Without poses or a model, tilt can never be shown and the guidance says so (need stays tilt).
  for (const auto& P : view_set(rig, true)) without_model.add(board_view(rig, P), nullptr);
  EXPECT_EQ(without_model.next_need(), CoverageNeed::tilt_about_vertical);
  EXPECT_EQ(without_model.tilt_spread_about_vertical_deg(), 0.0);
}

TEST(Coverage, ImagesShowThePointsWhereTheyAre) {
  const SyntheticRig rig = synthetic_rig();
  Coverage coverage = make_coverage(rig);
  const std::vector<Eigen::Isometry3d> poses = {pose_in_projection(rig, 1.0, -0.3, 0.0, 0, 10),
                                                pose_in_projection(rig, 1.3, 0.35, 0.1, 10, 0)};
  std::vector<CalibrationView> views;
  for (const auto& T : poses) {
    views.push_back(board_view(rig, T));
    coverage.add(views.back(), &T);
  }
  ASSERT_EQ(coverage.views(), 2);
  for (const bool camera : {true, false}) {
    const cv::Mat image = camera ? coverage.camera_image() : coverage.projector_image();
    const int w = camera ? 1280 : 1920, h = camera ? 720 : 1080;
    ASSERT_EQ(image.cols, w);
    ASSERT_EQ(image.rows, h);
    ASSERT_EQ(image.type(), CV_8UC3);
    const int radius = camera ? coverage.camera_point_radius_px() : coverage.projector_point_radius_px();
    // Every point of the last view is drawn in its colour at its pixel.
    int checked = 0;
    for (const auto& o : views.back().points) {
      const auto& p = camera ? o.camera_px : o.projector_px;
      if (!p) continue;
      EXPECT_EQ(image.at<cv::Vec3b>(static_cast<int>(std::lround(p->y())), static_cast<int>(std::lround(p->x()))),
                coverage_view_colour(1));
      ++checked;
    }
    EXPECT_GT(checked, 50);
    // Every pixel in a view's colour is within its disc radius of one of that view's points.
    for (int v = 0; v < 2; ++v) {
      const cv::Vec3b colour = coverage_view_colour(v);
      int pixels = 0, stray = 0;
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          if (image.at<cv::Vec3b>(y, x) != colour) continue;
          ++pixels;
          bool near = false;
          for (const auto& o : views[static_cast<std::size_t>(v)].points) {
            const auto& p = camera ? o.camera_px : o.projector_px;
            if (p && std::hypot(std::lround(p->x()) - x, std::lround(p->y()) - y) <= radius + 0.5) {
              near = true;
              break;
            }
          }
          if (!near) ++stray;
        }
      }
      EXPECT_GT(pixels, 100) << "view " << v;
      EXPECT_EQ(stray, 0) << "view " << v;
    }
    // Cell centres: uncovered cells are tinted red, covered ones grey (where no point is drawn).
    const auto covered = cells_of(views, camera, w, h, 8, 6);
    int uncovered_seen = 0, covered_seen = 0;
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 8; ++c) {
        const cv::Vec3b px = image.at<cv::Vec3b>((2 * r + 1) * h / 12, (2 * c + 1) * w / 16);
        if (covered.count({c, r}) == 0) {
          EXPECT_GT(px[2], px[1]) << "uncovered cell " << c << ", " << r;
          ++uncovered_seen;
        } else if (px[0] == px[1] && px[1] == px[2]) {
          ++covered_seen;
        }
      }
    }
    EXPECT_GT(uncovered_seen, 0);
    EXPECT_GT(covered_seen, 0);
  }
  EXPECT_NE(coverage_view_colour(0), coverage_view_colour(1));
}

TEST(Coverage, ReadmeTableAndRules) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "coverage",
                                                        params::markdown_table(coverage_parameters())));
  EXPECT_TRUE(params::violations(coverage_parameters(), CoverageSettings{}).empty());
  EXPECT_NO_THROW(CoverageSettings{}.validate());
  CoverageSettings s;
  s.grid_cols = 0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = CoverageSettings{};
  s.min_camera_coverage = 1.5;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = CoverageSettings{};
  s.min_tilt_spread_deg = std::nan("");
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = CoverageSettings{};
  s.min_new_cells = 2 * 48 + 1;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  const SyntheticRig rig = synthetic_rig();
  EXPECT_THROW(Coverage(CoverageSettings{}, 0, 720, 1920, 1080), std::invalid_argument);
  EXPECT_THROW(make_coverage(rig, s), std::invalid_argument);
}

}  // namespace
}  // namespace mpar::calibration
