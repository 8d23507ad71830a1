// SPDX-License-Identifier: Apache-2.0
// Camera px -> surface through the tags' homography (H_w^c), the error per mark, and the whole
// measurement with a known projection error injected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <opencv2/core.hpp>

#include "check_scene.hpp"
#include "mpar/projection_check/world_mapping.hpp"

namespace mpar::projection_check {
namespace {

// Four 8 cm tags (10 cm with their white frame) around the content rectangle (0..0.6 x 0..0.4) on
// the wall z = 0, facing +z.
std::vector<planar_pose::TagMapEntry> wall_tag_entries() {
  std::vector<planar_pose::TagMapEntry> tags;
  const double size = 0.08;
  const std::vector<Eigen::Vector2d> centres = {{-0.15, -0.1}, {0.75, -0.1}, {0.75, 0.5}, {-0.15, 0.5}};
  for (std::size_t i = 0; i < centres.size(); ++i) {
    planar_pose::TagMapEntry e;
    e.id = static_cast<int>(i);
    e.size_m = size;
    const Eigen::Vector2d c = centres[i];
    const double h = size / 2;
    e.corners_world_m = {Eigen::Vector3d(c.x() - h, c.y() - h, 0), Eigen::Vector3d(c.x() + h, c.y() - h, 0),
                         Eigen::Vector3d(c.x() + h, c.y() + h, 0), Eigen::Vector3d(c.x() - h, c.y() + h, 0)};
    tags.push_back(e);
  }
  return tags;
}
planar_pose::TagMap wall_tags() { return planar_pose::make_tag_map("wall", "tag36h11", wall_tag_entries(), "test"); }

// The camera's view of the tags: projected, distorted, with detector noise.
std::vector<apriltag::Detection> detect_tags(const test::Rig& rig, const planar_pose::TagMap& map, double noise_px,
                                             unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_px);
  std::vector<apriltag::Detection> out;
  for (const auto& tag : map.tags) {
    apriltag::Detection d;
    d.family = map.family;
    d.id = tag.id;
    std::vector<Eigen::Vector2d> ideal;
    for (const auto& c : tag.corners_world_m)
      ideal.push_back((rig.H_camera_surface() * c.head<2>().homogeneous()).hnormalized());
    const auto distorted = planar_pose::distort_pixels(rig.camera, ideal);
    for (int k = 0; k < 4; ++k) {
      d.corners_px[k] = cv::Point2d(distorted[k].x() + noise(rng), distorted[k].y() + noise(rng));
    }
    out.push_back(d);
  }
  return out;
}

test::Rig distorted_rig() {
  test::Rig rig = test::make_rig(1.1, 25.0);
  rig.camera.D = {-0.08, 0.05, 0.0005, -0.0003, 0.0};
  return rig;
}

TEST(WorldMapping, TheTagMapIsTheSurfaceFrame) {
  const auto map = wall_tags();
  EXPECT_LT((map.corners_board_m[2][0] - Eigen::Vector2d(0.71, 0.46)).norm(), 1e-9);
}

TEST(WorldMapping, RecoversSurfacePointsThroughAKnownHomographyWithDistortion) {
  const test::Rig rig = distorted_rig();
  const auto map = wall_tags();
  const MarkLayout layout{MarkSettings{}};
  // Detected marks exactly where the camera sees the planned points (distorted px).
  std::vector<DetectedMark> detected;
  for (const auto& m : layout.marks()) {
    DetectedMark d;
    const Eigen::Vector2d ideal = (rig.H_camera_surface() * m.surface_m.homogeneous()).hnormalized();
    d.camera_px = planar_pose::distort_pixels(rig.camera, {ideal})[0];
    detected.push_back(d);
  }
  // Exact corners: the mapping itself adds nothing.
  SurfaceHomography H = estimate_surface_homography(detect_tags(rig, map, 0.0, 1), map, rig.camera);
  ASSERT_TRUE(H.outcome.ok()) << H.outcome.to_string();
  EXPECT_EQ(H.corners_used, 16);
  EXPECT_LT(H.corner_rms_px, 1e-6);
  ErrorSummary s = summarise(mark_errors(layout, detected, H, rig.camera));
  ASSERT_TRUE(s.outcome.ok());
  EXPECT_EQ(s.usable, 20);
  EXPECT_LT(s.max_mm, 1e-5);
  // Detector noise of 0.1 px on each corner (an AprilTag corner's typical figure).
  double worst_mm = 0.0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    H = estimate_surface_homography(detect_tags(rig, map, 0.1, seed), map, rig.camera);
    ASSERT_TRUE(H.outcome.ok()) << H.outcome.to_string();
    s = summarise(mark_errors(layout, detected, H, rig.camera));
    worst_mm = std::max(worst_mm, s.max_mm);
  }
  std::printf("[ figures  ] H_w^c from 16 corners with 0.1 px noise: worst mark error over 20 draws %.3f mm\n",
              worst_mm);
  EXPECT_LT(worst_mm, 1.0);  // measured 0.343 mm
  // Without undistorting, the same corners give a visibly worse map: distortion matters.
  planar_pose::CameraInfo pinhole = rig.camera;
  pinhole.D = {0, 0, 0, 0, 0};
  H = estimate_surface_homography(detect_tags(rig, map, 0.0, 1), map, pinhole);
  s = summarise(mark_errors(layout, detected, H, pinhole));
  std::printf("[ figures  ] the same without undistorting: corner RMS %.3f px, worst mark error %.3f mm\n",
              H.corner_rms_px, s.max_mm);
}

TEST(WorldMapping, RefusesTooFewOrCollinearOrInconsistentCorners) {
  const test::Rig rig = distorted_rig();
  const auto map = wall_tags();
  auto tags = detect_tags(rig, map, 0.0, 1);
  const auto one_tag = std::vector<apriltag::Detection>(tags.begin(), tags.begin() + 1);
  const SurfaceHomography few = estimate_surface_homography(one_tag, map, rig.camera);
  EXPECT_EQ(few.outcome.code, Code::insufficient_data);
  EXPECT_EQ(few.corners_used, 4);
  // Tags not in the map do not count.
  auto unknown = tags;
  for (auto& d : unknown) d.id += 100;
  EXPECT_EQ(estimate_surface_homography(unknown, map, rig.camera).outcome.code, Code::insufficient_data);
  // Corners on one line.
  auto line = tags;
  for (auto& d : line) {
    for (int k = 0; k < 4; ++k) d.corners_px[k] = cv::Point2d(100 + 50 * k + d.id, 200 + 25 * k + 0.5 * d.id);
  }
  EXPECT_EQ(estimate_surface_homography(line, map, rig.camera).outcome.code, Code::degenerate);
  // A tag stuck 5 cm away from where the map says.
  auto moved = tags;
  for (auto& c : moved[3].corners_px) c.x += 30;
  const SurfaceHomography bad = estimate_surface_homography(moved, map, rig.camera);
  EXPECT_EQ(bad.outcome.code, Code::quality_gate);
  // A mark error from an unusable H is not_initialised, never a zero error.
  const MarkLayout layout{MarkSettings{}};
  std::vector<DetectedMark> detected(layout.marks().size());
  const auto errors = mark_errors(layout, detected, few, rig.camera);
  for (const auto& e : errors) EXPECT_EQ(e.outcome.code, Code::not_initialised);
  EXPECT_EQ(summarise(errors).outcome.code, Code::insufficient_data);
  EXPECT_EQ(summarise(errors).usable, 0);
  EXPECT_THROW(mark_errors(layout, std::vector<DetectedMark>(3), few, rig.camera), std::invalid_argument);
}

TEST(WorldMapping, MissingMarksAreCountedNotAveragedAsZero) {
  const MarkLayout layout{MarkSettings{}};
  const test::Rig rig = distorted_rig();
  const auto map = wall_tags();
  const SurfaceHomography H = estimate_surface_homography(detect_tags(rig, map, 0.0, 1), map, rig.camera);
  std::vector<DetectedMark> detected;
  for (const auto& m : layout.marks()) {
    DetectedMark d;
    // Every mark 2 mm off in x.
    const Eigen::Vector2d shifted = m.surface_m + Eigen::Vector2d(0.002, 0.0);
    d.camera_px =
        planar_pose::distort_pixels(rig.camera, {(rig.H_camera_surface() * shifted.homogeneous()).hnormalized()})[0];
    detected.push_back(d);
  }
  for (int i : {0, 3, 7, 8, 9, 12, 15, 19})
    detected[i].outcome = Outcome::failure(Code::insufficient_data, "not found");
  const auto errors = mark_errors(layout, detected, H, rig.camera);
  EXPECT_EQ(errors[7].outcome.code, Code::insufficient_data);
  const ErrorSummary s = summarise(errors);
  EXPECT_EQ(s.planned, 20);
  EXPECT_EQ(s.usable, 12);
  EXPECT_NEAR(s.median_mm, 2.0, 1e-5);
  EXPECT_NEAR(s.mean_x_mm, 2.0, 1e-5);
  EXPECT_NEAR(s.mean_y_mm, 0.0, 1e-5);
}

// The whole measurement: the projector is 3 mm right and 2 mm down of where the calibration says;
// the marks are drawn with the calibration, land elsewhere, are found in the rendered frame and
// mapped through the tags detected in the same rendered frames. The measured error per mark is the
// true one.
TEST(WorldMapping, RecoversAnInjectedProjectionError) {
  test::Rig rig = test::make_rig(1.0, 20.0);
  const auto map = wall_tags();
  const MarkLayout layout{MarkSettings{}};
  const Eigen::Matrix3d H_nominal = rig.H_projector_surface();
  test::Rig actual_rig = rig;
  actual_rig.T_camera_projector.translation() += Eigen::Vector3d(0.003, 0.002, 0.0);
  const Eigen::Matrix3d H_actual = actual_rig.H_projector_surface();
  const MarkImage image = render_marks(layout, H_nominal, rig.projector_size);

  test::FrameOptions o;
  o.blur_sigma_px = 1.2;
  o.noise_sigma = 2.0;
  o.gamma = 2.2;
  o.ambient = 0.3;
  o.poster = true;
  o.content_level = 0.2;
  o.tags = wall_tag_entries();
  const test::Frames frames = test::render_frames(rig, H_actual, image.image, o);
  // Predicted where the calibration expects them (the tracked pose is right, the projector is not).
  std::vector<Eigen::Vector2d> predicted;
  for (const auto& m : layout.marks())
    predicted.push_back((rig.H_camera_surface() * m.surface_m.homogeneous()).hnormalized());
  const auto detected = detect_marks(frames.marks, frames.reference, predicted);
  // H_w^c from the tags as the detector finds them in the rendered frame (libapriltag, refined edges).
  apriltag::Detector detector{apriltag::DetectorSettings{}};
  const apriltag::DetectResult tags = detector.detect(frames.reference, "mono8");
  ASSERT_TRUE(tags.outcome.ok()) << tags.outcome.to_string();
  const SurfaceHomography H = estimate_surface_homography(tags.detections, map, rig.camera);
  ASSERT_TRUE(H.outcome.ok()) << H.outcome.to_string();
  EXPECT_EQ(H.corners_used, 16);
  // Blur under the camera's gamma moves the detector's edges (measured RMS 0.77 px through H, worst
  // corner 1.04 px; with gamma 1 0.12 / 0.28 px, without blur too 0.10 / 0.26 px): the tags are the
  // weaker half of the measurement.
  // Corner error against the projected truth (the map's corners through the true H).
  double corner_max_px = 0.0;
  for (const auto& d : tags.detections) {
    const int index = map.index_of(d.id);
    ASSERT_GE(index, 0);
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d truth =
          (rig.H_camera_surface() * map.corners_board_m[index][k].homogeneous()).hnormalized();
      corner_max_px = std::max(corner_max_px, (Eigen::Vector2d(d.corners_px[k].x, d.corners_px[k].y) - truth).norm());
    }
  }
  std::printf("[ figures  ] rendered tags: %d corners, RMS through H %.3f px, worst corner vs truth %.3f px\n",
              H.corners_used, H.corner_rms_px, corner_max_px);
  const auto errors = mark_errors(layout, detected, H, rig.camera);

  double worst_disagreement_mm = 0.0, true_mean_mm = 0.0;
  std::vector<double> disagreements_mm;
  int usable = 0;
  for (std::size_t i = 0; i < errors.size(); ++i) {
    ASSERT_TRUE(errors[i].outcome.ok()) << errors[i].outcome.to_string();
    const Eigen::Vector2d landed = (H_actual.inverse() * image.marks[i].projector_px.homogeneous()).hnormalized();
    const Eigen::Vector2d true_error_mm = 1000.0 * (landed - layout.marks()[i].surface_m);
    const Eigen::Vector2d measured_mm(errors[i].error_x_mm, errors[i].error_y_mm);
    disagreements_mm.push_back((measured_mm - true_error_mm).norm());
    worst_disagreement_mm = std::max(worst_disagreement_mm, disagreements_mm.back());
    true_mean_mm += true_error_mm.norm();
    ++usable;
  }
  true_mean_mm /= usable;
  std::sort(disagreements_mm.begin(), disagreements_mm.end());
  const double median_disagreement_mm = 0.5 * (disagreements_mm[9] + disagreements_mm[10]);
  const ErrorSummary s = summarise(errors);
  std::printf(
      "[ figures  ] injected 3/2 mm: true mean error %.3f mm, measured median %.3f mm (x %.3f, y %.3f), "
      "measured-true median %.3f, worst %.3f mm\n",
      true_mean_mm, s.median_mm, s.mean_x_mm, s.mean_y_mm, median_disagreement_mm, worst_disagreement_mm);
  EXPECT_EQ(s.usable, 20);
  EXPECT_GT(true_mean_mm, 3.0);  // 3.85 mm
  // Issue 14 asks for 0.3 mm median agreement with the truth.
  EXPECT_LT(median_disagreement_mm, 0.3);
  EXPECT_LT(worst_disagreement_mm, 1.2);  // measured 0.39 mm
}

}  // namespace
}  // namespace mpar::projection_check
