// SPDX-License-Identifier: Apache-2.0
// The projected AprilTag (the paper's verification mark): its planned corners, its projector image,
// and its corners found in camera frames rendered by OpenCV warps (check_scene), against the
// rendered truth; and the refusals (no tag, another id, washed out, corners in another order).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/LU>
#include <opencv2/imgproc.hpp>

#include <mpar/apriltag_detector/tag_image.hpp>

#include <mpar/planar_pose/camera_info.hpp>

#include "check_scene.hpp"
#include "mpar/projection_check/marks.hpp"
#include "mpar/projection_check/projected_tag.hpp"

namespace mpar::projection_check {
namespace {

// The wall poster's 14 printed tags (params/tag_map_wall.yaml): 10 cm, 15 cm apart, rows at y = +-0.075.
std::vector<planar_pose::TagMapEntry> poster_tags() {
  std::vector<planar_pose::TagMapEntry> tags;
  for (int id = 0; id < 14; ++id) {
    planar_pose::TagMapEntry e;
    e.id = id;
    e.size_m = 0.10;
    const double cx = -0.45 + 0.15 * (id % 7), cy = id < 7 ? 0.075 : -0.075;
    e.corners_world_m = {Eigen::Vector3d(cx - 0.05, cy - 0.05, 0), Eigen::Vector3d(cx + 0.05, cy - 0.05, 0),
                         Eigen::Vector3d(cx + 0.05, cy + 0.05, 0), Eigen::Vector3d(cx - 0.05, cy + 0.05, 0)};
    tags.push_back(e);
  }
  return tags;
}

// The rig looking at the tag's centre from `distance_m`, turned `yaw_deg` about the wall's y axis.
test::Rig rig_at(double distance_m, double yaw_deg, const ProjectedTagSettings& s) {
  test::Rig rig = test::make_rig(distance_m, yaw_deg);
  // make_rig aims at (0.3, 0.2): slide the wall so the camera's axis meets the tag centre.
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() = Eigen::Vector3d(0.3 - s.centre_x_m, 0.2 - s.centre_y_m, 0.0);
  rig.T_camera_surface = rig.T_camera_surface * shift;
  return rig;
}

struct TagScene {
  ProjectedTagSettings settings;
  test::Rig rig;
  cv::Mat projector;
  ProjectedTagImage rendered;
  std::vector<Eigen::Vector2d> truth_px;      // camera px of the planned corners
  std::vector<Eigen::Vector2d> predicted_px;  // a tracked pose's prediction, a few px off

  TagScene(double distance_m, double yaw_deg, const ProjectedTagSettings& s = ProjectedTagSettings{},
           const Eigen::Matrix3d& H_surface_drawn = Eigen::Matrix3d::Identity())
      : settings(s), rig(rig_at(distance_m, yaw_deg, s)) {
    projector = cv::Mat::zeros(rig.projector_size, CV_8UC1);
    rendered = render_projected_tag(settings, rig.H_projector_surface() * H_surface_drawn, projector);
    const auto planned = planned_tag_corners(settings);
    for (int k = 0; k < 4; ++k) {
      truth_px.push_back((rig.H_camera_surface() * planned[k].homogeneous()).hnormalized());
      predicted_px.push_back(truth_px.back() + Eigen::Vector2d(4.3 * std::cos(1.7 * k), 4.3 * std::sin(1.7 * k)));
    }
  }
};

struct CornerErrors {
  int usable = 0;
  double rms_px = 0.0;
  double max_px = 0.0;
};

CornerErrors errors_of(const TagScene& s, const std::vector<DetectedMark>& found) {
  CornerErrors e;
  double sum_sq = 0.0;
  for (std::size_t k = 0; k < found.size(); ++k) {
    if (!found[k].outcome.usable()) continue;
    const double d = (found[k].camera_px - s.truth_px[k]).norm();
    sum_sq += d * d;
    e.max_px = std::max(e.max_px, d);
    ++e.usable;
  }
  if (e.usable > 0) e.rms_px = std::sqrt(sum_sq / e.usable);
  return e;
}

test::FrameOptions realistic() {
  test::FrameOptions o;
  o.blur_sigma_px = 1.2;
  o.noise_sigma = 2.0;
  o.gamma = 2.2;
  return o;
}

ProjectedTagDetection detect(const TagScene& s, const test::Frames& frames, const ProjectedTagSettings& settings) {
  ProjectedTagDetector detector(settings, apriltag::DetectorSettings{});
  return detector.detect(frames.marks, frames.reference, s.predicted_px);
}

void expect_all(const std::vector<DetectedMark>& corners, Code code, const std::string& what) {
  ASSERT_EQ(corners.size(), 4u) << what;
  for (const auto& m : corners) {
    EXPECT_EQ(m.outcome.code, code) << what << ": " << m.outcome.to_string();
    EXPECT_FALSE(m.outcome.detail.empty()) << what;
  }
}

TEST(ProjectedTag, PlannedCornersAreInTheTagMapOrder) {
  ProjectedTagSettings s;
  const auto c = planned_tag_corners(s);
  // bottom-left, bottom-right, top-right, top-left with y up (params/tag_map_wall.yaml).
  EXPECT_NEAR(c[0].x(), -0.04, 1e-12);
  EXPECT_NEAR(c[0].y(), 0.215, 1e-12);
  EXPECT_NEAR(c[1].x(), 0.04, 1e-12);
  EXPECT_NEAR(c[1].y(), 0.215, 1e-12);
  EXPECT_NEAR(c[2].x(), 0.04, 1e-12);
  EXPECT_NEAR(c[2].y(), 0.295, 1e-12);
  EXPECT_NEAR(c[3].x(), -0.04, 1e-12);
  EXPECT_NEAR(c[3].y(), 0.295, 1e-12);
}

TEST(ProjectedTag, SettingsRules) {
  EXPECT_NO_THROW(ProjectedTagSettings{}.validate());
  EXPECT_TRUE(params::violations(projected_tag_parameters(), ProjectedTagSettings{}).empty());
  ProjectedTagSettings s;
  s.id = 587;  // tag36h11 has ids 0..586
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = ProjectedTagSettings{};
  s.family = "tagStandard41h12";  // data outside a white border: no dark border for the quiet zone to frame
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = ProjectedTagSettings{};
  s.family = "tag16h5";
  s.id = 29;
  EXPECT_NO_THROW(s.validate());
  s.id = 30;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = ProjectedTagSettings{};
  s.quiet_zone_cells = 0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = ProjectedTagSettings{};
  s.edge_m = std::nan("");
  EXPECT_THROW(planned_tag_corners(s), std::invalid_argument);
}

TEST(ProjectedTag, RenderedTagIsThePerspectiveImageOfTheCells) {
  const ProjectedTagSettings s;
  const test::Rig rig = rig_at(1.0, 30.0, s);
  const Eigen::Matrix3d H = rig.H_projector_surface();
  cv::Mat image(rig.projector_size, CV_8UC1, cv::Scalar(37));  // other content: drawn over, kept outside
  const ProjectedTagImage tag = render_projected_tag(s, H, image);
  ASSERT_TRUE(tag.outcome.ok()) << tag.outcome.to_string();
  const auto planned = planned_tag_corners(s);
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d expected = (H * planned[k].homogeneous()).hnormalized();
    EXPECT_LT((tag.projector_px[k] - expected).norm(), 1e-9);
  }
  // Every cell's centre shows its bit; the quiet zone is lit; beyond it the old content stays.
  const apriltag::TagLayout layout = apriltag::tag_layout(s.family);
  const cv::Mat cells = apriltag::tag_cells(s.family, s.id);
  const double cell_m = s.edge_m / layout.width_at_border_cells;
  auto at = [&](double u, double v) {  // cell coordinates: border square [0, W]^2, v down
    const Eigen::Vector2d p(s.centre_x_m - 0.5 * s.edge_m + u * cell_m, s.centre_y_m + 0.5 * s.edge_m - v * cell_m);
    const Eigen::Vector2d px = (H * p.homogeneous()).hnormalized();
    return static_cast<int>(
        image.at<std::uint8_t>(static_cast<int>(std::lround(px.y())), static_cast<int>(std::lround(px.x()))));
  };
  int wrong = 0;
  const int W = layout.width_at_border_cells;
  for (int v = -s.quiet_zone_cells; v < W + s.quiet_zone_cells; ++v) {
    for (int u = -s.quiet_zone_cells; u < W + s.quiet_zone_cells; ++u) {
      const bool in_border = u >= 0 && v >= 0 && u < W && v < W;
      const bool lit =
          !in_border || cells.at<std::uint8_t>(v + layout.border_start_cells, u + layout.border_start_cells) > 127;
      if (at(u + 0.5, v + 0.5) != (lit ? s.intensity : 0)) ++wrong;
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(at(-s.quiet_zone_cells - 1.0, 3.5), 37);
  EXPECT_EQ(at(W + s.quiet_zone_cells + 1.0, 3.5), 37);

  // Out of the projector's reach: refused, nothing drawn.
  ProjectedTagSettings far = s;
  far.centre_x_m = 3.0;
  cv::Mat untouched = cv::Mat::zeros(rig.projector_size, CV_8UC1);
  const ProjectedTagImage off = render_projected_tag(far, H, untouched);
  EXPECT_EQ(off.outcome.code, Code::insufficient_data);
  EXPECT_EQ(cv::countNonZero(untouched), 0);
  ProjectedTagSettings disabled = s;
  disabled.enabled = false;
  EXPECT_EQ(render_projected_tag(disabled, H, untouched).outcome.code, Code::insufficient_data);
  EXPECT_EQ(cv::countNonZero(untouched), 0);
  cv::Mat colour(rig.projector_size, CV_8UC3);
  EXPECT_THROW(render_projected_tag(s, H, colour), std::invalid_argument);
}

struct Case {
  std::string name;
  double distance_m;
  double yaw_deg;
  test::FrameOptions options;
};

TEST(ProjectedTag, CornersSubPixelAgainstRenderedTruth) {
  std::vector<Case> cases;
  for (double yaw : {0.0, 30.0}) {
    const std::string at = yaw == 0.0 ? "1 m, 0 deg" : "1 m, 30 deg";
    test::FrameOptions o = realistic();
    cases.push_back({at + ": blur 1.2, noise 2, gamma 2.2", 1.0, yaw, o});
    o.poster = true;
    o.tags = poster_tags();
    cases.push_back({at + ": + poster and its tags", 1.0, yaw, o});
    o.content_level = 0.2;
    cases.push_back({at + ": + content 0.2", 1.0, yaw, o});
  }
  test::FrameOptions o = realistic();
  o.poster = true;
  o.tags = poster_tags();
  cases.push_back({"1.4 m, 30 deg: poster", 1.4, 30.0, o});
  cases.push_back({"0.9 m, -30 deg: poster", 0.9, -30.0, o});
  // Tolerances ~3x the measured RMS / max, in the order above. Measured (px, RMS / max):
  // 0.053 / 0.070, 0.089 / 0.104, 0.097 / 0.129, 0.034 / 0.046, 0.081 / 0.094, 0.080 / 0.094,
  // 0.093 / 0.124, 0.073 / 0.101; libapriltag's own corners 0.30..0.66 / 0.39..0.80.
  const double rms_tol[] = {0.16, 0.27, 0.29, 0.10, 0.24, 0.24, 0.28, 0.22};
  const double max_tol[] = {0.21, 0.31, 0.39, 0.14, 0.28, 0.28, 0.37, 0.30};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const TagScene s(c.distance_m, c.yaw_deg);
    const test::Frames frames = test::render_frames(s.rig, s.rig.H_projector_surface(), s.projector, c.options);
    const ProjectedTagDetection refined = detect(s, frames, s.settings);
    ProjectedTagSettings raw_settings = s.settings;
    raw_settings.refine_corners = false;
    const ProjectedTagDetection raw = detect(s, frames, raw_settings);
    const CornerErrors e = errors_of(s, refined.corners);
    const CornerErrors r = errors_of(s, raw.corners);
    std::printf(
        "[ figures  ] %-40s RMS %.3f max %.3f px (libapriltag's %.3f / %.3f), edge fit %.3f px, "
        "edge bias %.3f px, contrast/noise %.0f\n",
        c.name.c_str(), e.rms_px, e.max_px, r.rms_px, r.max_px, refined.edge_fit_rms_px, refined.edge_bias_px,
        refined.corners[0].contrast_to_noise);
    for (const auto& m : refined.corners) EXPECT_TRUE(m.outcome.ok()) << c.name << ": " << m.outcome.to_string();
    EXPECT_EQ(refined.id, s.settings.id);
    EXPECT_EQ(e.usable, 4) << c.name;
    EXPECT_LT(e.rms_px, rms_tol[i]) << c.name;
    EXPECT_LT(e.max_px, max_tol[i]) << c.name;
    // The camera's gamma moves libapriltag's edges towards the dark border; the quiet zone's two
    // edges cancel it.
    EXPECT_LT(e.rms_px, r.rms_px) << c.name;
  }
}

TEST(ProjectedTag, ShippedWallLayoutWithTheDots) {
  // params/check/surfaces_wall.yaml: two rows of dots above and below the tag, a quiet zone of one
  // cell; the tag is drawn over the dots' image as the check does.
  ProjectedTagSettings tag;
  tag.quiet_zone_cells = 1;
  MarkSettings dots;
  dots.rows = 2;
  dots.cols = 7;
  dots.origin_x_m = -0.42;
  dots.origin_y_m = 0.155;
  dots.width_m = 0.84;
  dots.height_m = 0.205;
  test::FrameOptions o = realistic();
  o.poster = true;
  o.tags = poster_tags();
  // Measured RMS / max px: 0.061 / 0.108 (1 m, 0 deg), 0.096 / 0.136 (1.4 m, 30 deg).
  const double rms_tol[] = {0.18, 0.29}, max_tol[] = {0.32, 0.41};
  int i = 0;
  for (const auto& [distance_m, yaw_deg] : {std::pair{1.0, 0.0}, std::pair{1.4, 30.0}}) {
    TagScene s(distance_m, yaw_deg, tag);
    s.projector = render_marks(MarkLayout(dots), s.rig.H_projector_surface(), s.rig.projector_size).image;
    ASSERT_TRUE(render_projected_tag(tag, s.rig.H_projector_surface(), s.projector).outcome.ok());
    const test::Frames frames = test::render_frames(s.rig, s.rig.H_projector_surface(), s.projector, o);
    const ProjectedTagDetection d = detect(s, frames, tag);
    const CornerErrors e = errors_of(s, d.corners);
    std::printf("[ figures  ] shipped wall layout, %.1f m, %.0f deg: RMS %.3f max %.3f px\n", distance_m, yaw_deg,
                e.rms_px, e.max_px);
    for (const auto& m : d.corners) EXPECT_TRUE(m.outcome.ok()) << m.outcome.to_string();
    EXPECT_LT(e.rms_px, rms_tol[i]);
    EXPECT_LT(e.max_px, max_tol[i]);
    ++i;
  }
}

TEST(ProjectedTag, ThinQuietZoneOverADarkPatchOfThePoster) {
  // Poster seed 11 puts dark blocks under the one-cell quiet zone: the difference there is a fifth
  // of the rest, libapriltag's quad search loses the border in the plain difference and finds it
  // in the difference over the reference (measured: not found before that second search).
  ProjectedTagSettings tag;
  tag.quiet_zone_cells = 1;
  test::FrameOptions o = realistic();
  o.poster = true;
  o.seed = 11;
  o.content_level = 0.2;
  const TagScene s(1.0, 0.0, tag);
  const test::Frames frames = test::render_frames(s.rig, s.rig.H_projector_surface(), s.projector, o);
  const ProjectedTagDetection d = detect(s, frames, tag);
  const CornerErrors e = errors_of(s, d.corners);
  std::printf("[ figures  ] dark patch under a 1-cell quiet zone: %s, RMS %.3f max %.3f px\n",
              d.corners[0].outcome.to_string().c_str(), e.rms_px, e.max_px);
  for (const auto& m : d.corners) EXPECT_TRUE(m.outcome.ok()) << m.outcome.to_string();
  EXPECT_LT(e.rms_px, 0.25);  // measured 0.077
  EXPECT_LT(e.max_px, 0.35);  // measured 0.116
}

TEST(ProjectedTag, LensDistortion) {
  // The tag 310 px off the image centre of a camera with k1 = -0.15, k2 = 0.05 (12 px of
  // distortion there): its sides are straight in the ideal image, slightly curved in the frame.
  const ProjectedTagSettings s;
  ProjectedTagSettings aim = s;  // the camera looks 0.45 m left of and 0.25 m below the tag
  aim.centre_x_m -= 0.45;
  aim.centre_y_m -= 0.25;
  test::Rig rig = rig_at(1.0, 0.0, aim);
  rig.camera.D = {-0.15, 0.05, 0.0, 0.0, 0.0};
  cv::Mat projector = cv::Mat::zeros(rig.projector_size, CV_8UC1);
  ASSERT_TRUE(render_projected_tag(s, rig.H_projector_surface(), projector).outcome.ok());
  const test::Frames ideal = test::render_frames(rig, rig.H_projector_surface(), projector, realistic());
  // The distorted frame: each of its pixels shows the ideal image at its undistorted position.
  std::vector<Eigen::Vector2d> pixels;
  for (int y = 0; y < rig.camera.height_px; ++y)
    for (int x = 0; x < rig.camera.width_px; ++x) pixels.emplace_back(x, y);
  const std::vector<Eigen::Vector2d> sources = planar_pose::undistort_pixels(rig.camera, pixels);
  cv::Mat map_x(ideal.marks.size(), CV_32F), map_y(ideal.marks.size(), CV_32F);
  for (std::size_t i = 0; i < sources.size(); ++i) {
    map_x.at<float>(static_cast<int>(i)) = static_cast<float>(sources[i].x());
    map_y.at<float>(static_cast<int>(i)) = static_cast<float>(sources[i].y());
  }
  cv::Mat marks, reference;
  cv::remap(ideal.marks, marks, map_x, map_y, cv::INTER_LINEAR);
  cv::remap(ideal.reference, reference, map_x, map_y, cv::INTER_LINEAR);
  std::vector<Eigen::Vector2d> truth_ideal;
  for (const auto& p : planned_tag_corners(s))
    truth_ideal.push_back((rig.H_camera_surface() * p.homogeneous()).hnormalized());
  const std::vector<Eigen::Vector2d> truth = planar_pose::distort_pixels(rig.camera, truth_ideal);
  std::vector<Eigen::Vector2d> predicted;
  for (int k = 0; k < 4; ++k) predicted.push_back(truth[k] + Eigen::Vector2d(3.0 * std::cos(k), -2.0));
  ProjectedTagDetector detector(s, apriltag::DetectorSettings{});
  const ProjectedTagDetection d = detector.detect(marks, reference, predicted);
  double sum_sq = 0.0;
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(d.corners[k].outcome.ok()) << d.corners[k].outcome.to_string();
    sum_sq += (d.corners[k].camera_px - truth[k]).squaredNorm();
  }
  const double rms_px = std::sqrt(sum_sq / 4);
  std::printf("[ figures  ] k1 -0.15, 310 px off centre: RMS %.3f px\n", rms_px);
  // Measured 0.045 px: the sides' curvature over a tag's 48 px is far below the noise (fitting them
  // in the undistorted image instead gave 0.055 px), so the fit stays in the frame's pixels.
  EXPECT_LT(rms_px, 0.14);
}

TEST(ProjectedTag, PartlyHiddenIsNotOk) {
  const TagScene s(1.0, 20.0);
  Eigen::Vector2d lo = s.truth_px[0], hi = s.truth_px[0];
  for (const auto& p : s.truth_px) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const int x0 = static_cast<int>(lo.x()), y0 = static_cast<int>(lo.y());
  const int w = static_cast<int>(hi.x() - lo.x()), h = static_cast<int>(hi.y() - lo.y());
  struct Hidden {
    std::string name;
    cv::Rect rect;
    Code code;
  };
  // A quarter of the tag: it does not decode. Only the quiet zone on the left: the tag decodes, but
  // that side cannot be refined, so the corners are libapriltag's (biased by the gamma): degraded.
  const std::vector<Hidden> cases = {
      {"a quarter of the tag", cv::Rect(x0 - 20, y0 - 20, w / 2 + 20, h / 2 + 20), Code::insufficient_data},
      {"the left quiet zone", cv::Rect(x0 - 30, y0 - 20, 29, h + 40), Code::degraded}};
  for (const Hidden& c : cases) {
    test::FrameOptions o = realistic();
    o.occluder = c.rect;
    const test::Frames frames = test::render_frames(s.rig, s.rig.H_projector_surface(), s.projector, o);
    const ProjectedTagDetection d = detect(s, frames, s.settings);
    std::printf("[ figures  ] hidden %s: %s\n", c.name.c_str(), d.corners[0].outcome.to_string().c_str());
    expect_all(d.corners, c.code, c.name);
  }
}

TEST(ProjectedTag, NothingProjectedIsNotFound) {
  const TagScene s(1.0, 20.0);
  test::FrameOptions o = realistic();
  o.poster = true;
  o.tags = poster_tags();
  // The dots alone (no tag) and nothing at all: not found, never a position.
  MarkSettings dots;
  dots.origin_x_m = -0.3;
  dots.origin_y_m = 0.15;
  dots.width_m = 0.6;
  dots.height_m = 0.21;
  const test::Rig& rig = s.rig;
  const MarkImage dot_image = render_marks(MarkLayout(dots), rig.H_projector_surface(), rig.projector_size);
  for (const cv::Mat& projector : {cv::Mat(cv::Mat::zeros(rig.projector_size, CV_8UC1)), dot_image.image}) {
    const test::Frames frames = test::render_frames(rig, rig.H_projector_surface(), projector, o);
    const ProjectedTagDetection d = detect(s, frames, s.settings);
    expect_all(d.corners, Code::insufficient_data, "no tag projected");
    EXPECT_EQ(d.id, -1);
  }
  // Without the reference the poster's own printed tags are there, but not near the prediction's id.
  const test::Frames frames =
      test::render_frames(rig, rig.H_projector_surface(), cv::Mat::zeros(rig.projector_size, CV_8UC1), o);
  ProjectedTagDetector detector(s.settings, apriltag::DetectorSettings{});
  const ProjectedTagDetection single = detector.detect(frames.marks, cv::Mat(), s.predicted_px);
  std::printf("[ figures  ] no reference, poster: %s\n", single.corners[0].outcome.to_string().c_str());
  for (const auto& m : single.corners) EXPECT_FALSE(m.outcome.usable()) << m.outcome.to_string();
}

TEST(ProjectedTag, AnotherIdIsRefused) {
  ProjectedTagSettings drawn;
  drawn.id = 21;
  const TagScene s(1.0, 20.0, drawn);
  const test::Frames frames = test::render_frames(s.rig, s.rig.H_projector_surface(), s.projector, realistic());
  ProjectedTagSettings expected = drawn;
  expected.id = 20;
  const ProjectedTagDetection d = detect(s, frames, expected);
  expect_all(d.corners, Code::quality_gate, "id 21 projected, 20 expected");
  EXPECT_EQ(d.id, 21);
  // The same frame with the id it shows is found.
  const ProjectedTagDetection right = detect(s, frames, drawn);
  for (const auto& m : right.corners) EXPECT_TRUE(m.outcome.ok()) << m.outcome.to_string();
}

TEST(ProjectedTag, WashedOutIsRefused) {
  const TagScene s(1.0, 20.0);
  test::FrameOptions o = realistic();
  o.exposure = 3.0;  // the lit cells clip
  const test::Frames frames = test::render_frames(s.rig, s.rig.H_projector_surface(), s.projector, o);
  const ProjectedTagDetection d = detect(s, frames, s.settings);
  expect_all(d.corners, Code::quality_gate, "washed out");
  std::printf("[ figures  ] exposure 3: %.0f %% of the lit square clipped\n", 100.0 * d.corners[0].saturated_fraction);
  EXPECT_GT(d.corners[0].saturated_fraction, s.settings.max_saturated_fraction);
  // Flooded by ambient light instead: the difference has no lit tag left to find.
  o = realistic();
  o.ambient = 40.0;
  o.exposure = 0.02;
  const test::Frames flooded = test::render_frames(s.rig, s.rig.H_projector_surface(), s.projector, o);
  const ProjectedTagDetection f = detect(s, flooded, s.settings);
  std::printf("[ figures  ] flooded by ambient: %s\n", f.corners[0].outcome.to_string().c_str());
  for (const auto& m : f.corners) EXPECT_FALSE(m.outcome.usable()) << m.outcome.to_string();
}

TEST(ProjectedTag, CornersInAnotherOrderAreCaught) {
  // The tag drawn turned by 90 deg about its centre: the right id, but corner k sits where the plan
  // has corner k+1; a detector whose order differed from planned_tag_corners would look like this.
  const ProjectedTagSettings settings;
  Eigen::Matrix3d turn = Eigen::Matrix3d::Identity();
  turn.topLeftCorner<2, 2>() << 0, -1, 1, 0;
  const Eigen::Vector2d c(settings.centre_x_m, settings.centre_y_m);
  turn.topRightCorner<2, 1>() = c - turn.topLeftCorner<2, 2>() * c;
  const TagScene s(1.0, 20.0, settings, turn);
  const test::Frames frames = test::render_frames(s.rig, s.rig.H_projector_surface(), s.projector, realistic());
  const ProjectedTagDetection d = detect(s, frames, settings);
  std::printf("[ figures  ] turned by 90 deg: %s\n", d.corners[0].outcome.to_string().c_str());
  expect_all(d.corners, Code::quality_gate, "turned by 90 deg");
  EXPECT_EQ(d.id, settings.id);
}

TEST(ProjectedTag, BadPredictionsAndFrames) {
  const TagScene s(1.0, 20.0);
  const test::Frames frames = test::render_frames(s.rig, s.rig.H_projector_surface(), s.projector, realistic());
  ProjectedTagDetector detector(s.settings, apriltag::DetectorSettings{});
  std::vector<Eigen::Vector2d> three(s.predicted_px.begin(), s.predicted_px.begin() + 3);
  expect_all(detector.detect(frames.marks, frames.reference, three).corners, Code::invalid_input, "3 predictions");
  std::vector<Eigen::Vector2d> nan = s.predicted_px;
  nan[2].x() = std::nan("");
  expect_all(detector.detect(frames.marks, frames.reference, nan).corners, Code::invalid_input, "NaN prediction");
  expect_all(detector.detect(frames.marks, frames.reference(cv::Rect(0, 0, 100, 100)).clone(), s.predicted_px).corners,
             Code::invalid_input, "reference of another size");
  expect_all(detector.detect(cv::Mat(), cv::Mat(), s.predicted_px).corners, Code::invalid_input, "empty frame");
  std::vector<Eigen::Vector2d> crossed = s.predicted_px;
  std::swap(crossed[1], crossed[2]);  // a bow tie
  expect_all(detector.detect(frames.marks, frames.reference, crossed).corners, Code::invalid_input, "bow tie");
  const std::vector<Eigen::Vector2d> point(4, s.predicted_px[0]);
  expect_all(detector.detect(frames.marks, frames.reference, point).corners, Code::invalid_input, "one point");
  std::vector<Eigen::Vector2d> outside = s.predicted_px;
  for (auto& p : outside) p += Eigen::Vector2d(2000, 0);
  expect_all(detector.detect(frames.marks, frames.reference, outside).corners, Code::insufficient_data,
             "predicted outside the frame");
  // A pose 18 px off: the tag is in the region but farther than search_radius_px from the prediction.
  std::vector<Eigen::Vector2d> off = s.predicted_px;
  for (auto& p : off) p += Eigen::Vector2d(18, 0);
  expect_all(detector.detect(frames.marks, frames.reference, off).corners, Code::quality_gate, "18 px off");
  // The detector object is reused between frames: the same frame gives the same corners.
  const auto first = detector.detect(frames.marks, frames.reference, s.predicted_px);
  const auto again = detector.detect(frames.marks, frames.reference, s.predicted_px);
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(first.corners[k].outcome.ok());
    EXPECT_EQ(first.corners[k].camera_px, again.corners[k].camera_px);
  }
  // A colour camera's frames (bgr8) give the grey frames' corners.
  cv::Mat marks_bgr, reference_bgr;
  cv::cvtColor(frames.marks, marks_bgr, cv::COLOR_GRAY2BGR);
  cv::cvtColor(frames.reference, reference_bgr, cv::COLOR_GRAY2BGR);
  const auto colour = detector.detect(marks_bgr, reference_bgr, s.predicted_px);
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(colour.corners[k].outcome.ok()) << colour.corners[k].outcome.to_string();
    EXPECT_LT((colour.corners[k].camera_px - first.corners[k].camera_px).norm(), 1e-9);
  }
  ProjectedTagSettings off_settings = s.settings;
  off_settings.enabled = false;
  expect_all(detect_projected_tag(frames.marks, frames.reference, off_settings, s.predicted_px, {}),
             Code::insufficient_data, "disabled");
}

TEST(ProjectedTag, CornerErrorsThroughTheWallHomography) {
  const TagScene s(1.0, 30.0);
  test::FrameOptions o = realistic();
  o.poster = true;
  o.tags = poster_tags();
  const test::Frames frames = test::render_frames(s.rig, s.rig.H_projector_surface(), s.projector, o);
  std::vector<DetectedMark> corners = detect(s, frames, s.settings).corners;
  SurfaceHomography H;
  H.H_surface_camera = s.rig.H_camera_surface().inverse();
  const auto errors = tag_corner_errors(s.settings, corners, H, s.rig.camera);
  ASSERT_EQ(errors.size(), 4u);
  const auto planned = planned_tag_corners(s.settings);
  double worst_mm = 0.0;
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(errors[k].outcome.ok()) << errors[k].outcome.to_string();
    EXPECT_EQ(errors[k].index, k);
    EXPECT_EQ(errors[k].planned_m, planned[k]);
    worst_mm = std::max(worst_mm, errors[k].error_mm);
  }
  std::printf("[ figures  ] tag corner errors through the true H_w^c (1 m, 30 deg, poster): max %.3f mm\n", worst_mm);
  EXPECT_LT(worst_mm, 0.55);  // measured 0.177 mm
  // A corner not found keeps its reason; no H gives not_initialised; never a zero error.
  corners[1].outcome = Outcome::failure(Code::insufficient_data, "not found");
  const auto missing = tag_corner_errors(s.settings, corners, H, s.rig.camera);
  EXPECT_EQ(missing[1].outcome.code, Code::insufficient_data);
  H.outcome = Outcome::failure(Code::insufficient_data, "too few tags");
  EXPECT_EQ(tag_corner_errors(s.settings, corners, H, s.rig.camera)[0].outcome.code, Code::not_initialised);
  EXPECT_THROW(tag_corner_errors(s.settings, {}, H, s.rig.camera), std::invalid_argument);
}

}  // namespace
}  // namespace mpar::projection_check
