// SPDX-License-Identifier: Apache-2.0
// Surfaces anywhere in the world: the projector homography of a pose, the ray-cast mapping through
// the tracked camera pose onto the BIM plane (against rendered truth on the corner's floor seen at
// 45 deg, and analytic with lens distortion), where the true projector's light lands, the projector's
// distance and angle to a surface (the experiment-3 sweep), and several surfaces in one image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <opencv2/core.hpp>

#include "check_scene.hpp"
#include "mpar/projection_check/surface_mapping.hpp"

namespace mpar::projection_check {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Optical frame at `eye` looking at `target`, image up along `up` (x = z x up, y = z x x).
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(up).normalized();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

// A plane of params/scene_corner.yaml as a surface frame (origin at `origin_m`, normal x_axis x y_axis).
Eigen::Isometry3d surface_frame(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& x_axis,
                                const Eigen::Vector3d& y_axis) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x_axis;
  T.linear().col(1) = y_axis;
  T.linear().col(2) = x_axis.cross(y_axis);
  T.translation() = origin_m;
  return T;
}

std::vector<Eigen::Vector2d> planned_of(const MarkLayout& layout) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& m : layout.marks()) out.push_back(m.surface_m);
  return out;
}

PinholePx rig_projector() { return PinholePx{1536.0, 1536.0, 959.5, 880.0}; }

// The corner's floor (z = 0, faces +z) with its frame at the floor's centre, seen by the rig camera
// from 1 m at 45 deg incidence, looking along +y (away from wall_a) and down.
struct FloorScene {
  Eigen::Isometry3d T_world_surface =
      surface_frame({0.75, 0.75, 0.0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY());
  MarkLayout layout;
  test::Rig rig = test::make_rig();
  Eigen::Isometry3d T_world_camera;

  FloorScene() : layout(settings()) {
    const Eigen::Vector3d target = T_world_surface * Eigen::Vector3d(0.0, 0.0, 0.0);
    const Eigen::Vector3d eye = target + Eigen::Vector3d(0.0, -std::sin(45 * kDeg), std::cos(45 * kDeg));
    T_world_camera = look_at(eye, target, Eigen::Vector3d::UnitZ());
    rig.T_camera_surface = T_world_camera.inverse() * T_world_surface;
  }
  static MarkSettings settings() {
    MarkSettings s;
    s.origin_x_m = -0.3;
    s.origin_y_m = -0.15;
    s.width_m = 0.6;
    s.height_m = 0.3;
    return s;
  }
  Eigen::Isometry3d T_world_projector() const { return T_world_camera * rig.T_camera_projector; }
};

TEST(SurfaceMapping, ProjectorHomographyIsTheRigsPlaneHomography) {
  const test::Rig rig = test::make_rig(1.0, 20.0);
  // Any world: the surface's pose in it and the projector's must give the rig's H.
  const Eigen::Isometry3d T_world_surface =
      surface_frame({0.3, -0.2, 1.5}, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ());
  const Eigen::Isometry3d T_world_projector = T_world_surface * rig.T_camera_surface.inverse() * rig.T_camera_projector;
  Eigen::Matrix3d H = projector_from_surface(rig_projector(), T_world_projector, T_world_surface);
  Eigen::Matrix3d expected = rig.H_projector_surface();
  H /= H(2, 2);
  expected /= expected(2, 2);
  EXPECT_LT((H - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff());
  // Its third row is the depth in the projector: positive in front.
  EXPECT_GT(
      (projector_from_surface(rig_projector(), T_world_projector, T_world_surface) * Eigen::Vector3d(0.3, 0.2, 1.0))
          .z(),
      0.9);
  const planar_pose::CameraInfo info = rig.camera;
  const PinholePx k = pinhole_of(info);
  EXPECT_EQ(k.fx_px, 605.0);
  EXPECT_EQ(k.cx_px, 639.5);
  EXPECT_EQ(k.cy_px, 359.5);
}

TEST(SurfaceMapping, RayCastOfRenderedDotsOnTheFloorAt45Degrees) {
  const FloorScene scene;
  const Eigen::Matrix3d H = projector_from_surface(rig_projector(), scene.T_world_projector(), scene.T_world_surface);
  const MarkImage image = render_marks(scene.layout, H, scene.rig.projector_size);
  std::vector<Eigen::Vector2d> truth_px, predicted_px;
  for (std::size_t i = 0; i < image.marks.size(); ++i) {
    ASSERT_TRUE(image.marks[i].outcome.ok()) << i << ": " << image.marks[i].outcome.to_string();
    truth_px.push_back(test::truth_camera_px(scene.rig, H, image.marks[i].projector_px));
    predicted_px.push_back(truth_px.back() + Eigen::Vector2d(4.3 * std::cos(1.7 * i), 4.3 * std::sin(1.7 * i)));
  }
  const std::vector<Eigen::Vector2d> planned = planned_of(scene.layout);

  // The exact camera image of each planned centre maps back onto it: the mapping adds nothing.
  std::vector<DetectedMark> exact(truth_px.size());
  for (std::size_t i = 0; i < truth_px.size(); ++i) exact[i].camera_px = truth_px[i];
  ErrorSummary s =
      summarise(mark_errors_ray_cast(planned, exact, scene.rig.camera, scene.T_world_camera, scene.T_world_surface));
  ASSERT_TRUE(s.outcome.ok()) << s.outcome.to_string();
  EXPECT_LT(s.max_mm, 1e-6);

  // The sim's camera: blur, noise, gamma, ambient (params/sim_rig_experiment3.yaml's figures).
  test::FrameOptions o;
  o.blur_sigma_px = 0.8;
  o.noise_sigma = 2.0;
  o.gamma = 2.2;
  o.ambient = 0.35;
  const test::Frames frames = test::render_frames(scene.rig, H, image.image, o);
  const std::vector<DetectedMark> found = detect_marks(frames.marks, frames.reference, predicted_px);
  const std::vector<MarkError> errors =
      mark_errors_ray_cast(planned, found, scene.rig.camera, scene.T_world_camera, scene.T_world_surface);
  s = summarise(errors);
  ASSERT_TRUE(s.outcome.ok()) << s.outcome.to_string();
  EXPECT_EQ(s.usable, 20);
  std::printf(
      "[ figures  ] ray cast, floor at 45 deg from 1 m, rendered: median %.3f mm, RMS %.3f mm, max %.3f mm, "
      "mean x %.3f mm, mean y %.3f mm\n",
      s.median_mm, s.rms_mm, s.max_mm, s.mean_x_mm, s.mean_y_mm);
  EXPECT_LT(s.median_mm, 0.21);  // measured 0.069
  EXPECT_LT(s.max_mm, 0.5);      // measured 0.162

  // Negative control: the BIM surface 5 mm off along its x. The marks' error shows the 5 mm.
  Eigen::Isometry3d shifted = scene.T_world_surface;
  shifted.translate(Eigen::Vector3d(0.005, 0.0, 0.0));
  s = summarise(mark_errors_ray_cast(planned, found, scene.rig.camera, scene.T_world_camera, shifted));
  std::printf("[ figures  ] the floor 5 mm off along x: median %.3f mm, mean x %.3f mm\n", s.median_mm, s.mean_x_mm);
  EXPECT_NEAR(s.mean_x_mm, -5.0, 0.25);  // measured -4.996
  EXPECT_NEAR(s.median_mm, 5.0, 0.3);    // measured 5.002
  // ... and 5 mm off along its normal (towards the camera): the rays meet it early, ~5 mm at 45 deg.
  shifted = scene.T_world_surface;
  shifted.translate(Eigen::Vector3d(0.0, 0.0, 0.005));
  s = summarise(mark_errors_ray_cast(planned, found, scene.rig.camera, scene.T_world_camera, shifted));
  std::printf("[ figures  ] the floor 5 mm off along its normal: median %.3f mm, mean y %.3f mm\n", s.median_mm,
              s.mean_y_mm);
  EXPECT_GT(s.median_mm, 3.5);  // measured 5.239
  EXPECT_LT(s.median_mm, 7.0);
}

TEST(SurfaceMapping, RayCastAgreesWithWhereTheTrueProjectorPutTheMarks) {
  // The marks drawn through a given calibration off by 2 mm and 0.3 deg in T_camera_projector and 1 %
  // in focal length; the scene lit by the true projector. The camera-measured error (ray cast) must
  // be the ground-truth error (landed_on_surface of the true projector), the sim validation.
  const FloorScene scene;
  const PinholePx K_true = rig_projector();
  const PinholePx K_given{K_true.fx_px * 1.01, K_true.fy_px * 1.01, K_true.cx_px, K_true.cy_px};
  Eigen::Isometry3d T_camera_projector_given = scene.rig.T_camera_projector;
  T_camera_projector_given.translate(Eigen::Vector3d(0.002, 0.0, 0.0));
  T_camera_projector_given.rotate(Eigen::AngleAxisd(0.3 * kDeg, Eigen::Vector3d::UnitX()));
  const Eigen::Isometry3d T_world_projector_given = scene.T_world_camera * T_camera_projector_given;
  const Eigen::Matrix3d H_given = projector_from_surface(K_given, T_world_projector_given, scene.T_world_surface);
  const Eigen::Matrix3d H_true = projector_from_surface(K_true, scene.T_world_projector(), scene.T_world_surface);
  const MarkImage image = render_marks(scene.layout, H_given, scene.rig.projector_size);
  std::vector<Eigen::Vector2d> predicted_px;
  for (std::size_t i = 0; i < image.marks.size(); ++i) {
    ASSERT_TRUE(image.marks[i].outcome.ok()) << i << ": " << image.marks[i].outcome.to_string();
    // The node predicts with the given calibration: where it thinks the marks are.
    predicted_px.push_back(
        (scene.rig.H_camera_surface() * scene.layout.marks()[i].surface_m.homogeneous()).hnormalized());
  }
  test::FrameOptions o;
  o.blur_sigma_px = 0.8;
  o.noise_sigma = 2.0;
  o.gamma = 2.2;
  o.ambient = 0.35;
  const test::Frames frames = test::render_frames(scene.rig, H_true, image.image, o);
  const std::vector<MarkError> measured =
      mark_errors_ray_cast(planned_of(scene.layout), detect_marks(frames.marks, frames.reference, predicted_px),
                           scene.rig.camera, scene.T_world_camera, scene.T_world_surface);
  std::vector<double> disagreement_mm;
  double truth_sum_mm = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    ASSERT_TRUE(measured[i].outcome.ok()) << i << ": " << measured[i].outcome.to_string();
    const auto landed =
        landed_on_surface(K_true, scene.T_world_projector(), image.marks[i].projector_px, scene.T_world_surface);
    ASSERT_TRUE(landed.has_value());
    const Eigen::Vector2d truth_mm = 1000.0 * (*landed - measured[i].planned_m);
    truth_sum_mm += truth_mm.norm();
    disagreement_mm.push_back((Eigen::Vector2d(measured[i].error_x_mm, measured[i].error_y_mm) - truth_mm).norm());
  }
  std::sort(disagreement_mm.begin(), disagreement_mm.end());
  const double median_mm = 0.5 * (disagreement_mm[9] + disagreement_mm[10]);
  std::printf(
      "[ figures  ] given calibration off: truth error mean %.2f mm; measured - truth median %.3f mm, "
      "max %.3f mm\n",
      truth_sum_mm / 20.0, median_mm, disagreement_mm.back());
  EXPECT_GT(truth_sum_mm / 20.0, 3.0);      // measured 7.09: the perturbation shows, several mm
  EXPECT_LT(median_mm, 0.16);               // measured 0.054 (the bound is 0.3)
  EXPECT_LT(disagreement_mm.back(), 0.45);  // measured 0.143
}

TEST(SurfaceMapping, RayCastUndistortsAndAgreesWithTheHomographyPath) {
  // Analytic: the planned points through the camera's lens model, then back.
  FloorScene scene;
  scene.rig.camera.D = {-0.08, 0.05, 0.0005, -0.0003, 0.0};
  const std::vector<Eigen::Vector2d> planned = planned_of(scene.layout);
  std::vector<DetectedMark> detected(planned.size());
  for (std::size_t i = 0; i < planned.size(); ++i) {
    const Eigen::Vector2d ideal = (scene.rig.H_camera_surface() * planned[i].homogeneous()).hnormalized();
    detected[i].camera_px = planar_pose::distort_pixels(scene.rig.camera, {ideal})[0];
  }
  ErrorSummary s =
      summarise(mark_errors_ray_cast(planned, detected, scene.rig.camera, scene.T_world_camera, scene.T_world_surface));
  ASSERT_TRUE(s.outcome.ok()) << s.outcome.to_string();
  EXPECT_LT(s.max_mm, 1e-5);
  // Without the lens model the same pixels land visibly off: the undistortion is what makes it exact.
  planar_pose::CameraInfo pinhole = scene.rig.camera;
  pinhole.D = {0, 0, 0, 0, 0};
  s = summarise(mark_errors_ray_cast(planned, detected, pinhole, scene.T_world_camera, scene.T_world_surface));
  std::printf("[ figures  ] ray cast ignoring k1 -0.08: max %.3f mm\n", s.max_mm);
  EXPECT_GT(s.max_mm, 1.0);

  // The generic planned-points overload of the homography path gives the layout overload's result.
  SurfaceHomography H;
  H.H_surface_camera = scene.rig.H_camera_surface().inverse();
  const std::vector<MarkError> by_layout = mark_errors(scene.layout, detected, H, scene.rig.camera);
  const std::vector<MarkError> by_points = mark_errors(planned, detected, H, scene.rig.camera);
  ASSERT_EQ(by_layout.size(), by_points.size());
  for (std::size_t i = 0; i < by_points.size(); ++i) {
    EXPECT_EQ(by_points[i].index, by_layout[i].index);
    EXPECT_EQ(by_points[i].outcome.code, by_layout[i].outcome.code);
    EXPECT_EQ(by_points[i].error_x_mm, by_layout[i].error_x_mm);
    EXPECT_EQ(by_points[i].error_y_mm, by_layout[i].error_y_mm);
    EXPECT_LT(by_points[i].error_mm, 1e-5);
  }
  H.outcome = Outcome::failure(Code::insufficient_data, "one tag");
  EXPECT_EQ(mark_errors(planned, detected, H, scene.rig.camera)[0].outcome.code, Code::not_initialised);
  EXPECT_THROW(mark_errors(std::vector<Eigen::Vector2d>(3), detected, H, scene.rig.camera), std::invalid_argument);
}

TEST(SurfaceMapping, RayCastRefusals) {
  const FloorScene scene;
  const planar_pose::CameraInfo& camera = scene.rig.camera;
  const Eigen::Isometry3d T_world_surface = scene.T_world_surface;
  const Eigen::Vector2d centre_px(camera.K(0, 2), camera.K(1, 2));
  std::vector<DetectedMark> one(1);
  one[0].camera_px = centre_px;
  const std::vector<Eigen::Vector2d> planned{Eigen::Vector2d::Zero()};
  const Eigen::Vector3d above = T_world_surface * Eigen::Vector3d(0.0, 0.0, 0.5);

  // Looking along the floor: the principal ray never meets it.
  const Eigen::Isometry3d level = look_at(above, above + Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
  MarkError e = mark_errors_ray_cast(planned, one, camera, level, T_world_surface)[0];
  EXPECT_EQ(e.outcome.code, Code::invalid_input);
  EXPECT_NE(e.outcome.detail.find("parallel"), std::string::npos);
  // Looking up: the plane is behind the camera.
  const Eigen::Isometry3d up = look_at(above, above + Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  e = mark_errors_ray_cast(planned, one, camera, up, T_world_surface)[0];
  EXPECT_EQ(e.outcome.code, Code::insufficient_data);
  EXPECT_NE(e.outcome.detail.find("behind"), std::string::npos);
  // Under the floor looking up at it: its front faces away from the camera.
  const Eigen::Vector3d below = T_world_surface * Eigen::Vector3d(0.0, 0.0, -0.5);
  const Eigen::Isometry3d under = look_at(below, below + Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  e = mark_errors_ray_cast(planned, one, camera, under, T_world_surface)[0];
  EXPECT_EQ(e.outcome.code, Code::insufficient_data);
  EXPECT_NE(e.outcome.detail.find("faces away"), std::string::npos);
  // Non-finite or non-rigid poses, an invalid camera_info.
  Eigen::Isometry3d nan_pose = scene.T_world_camera;
  nan_pose.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(mark_errors_ray_cast(planned, one, camera, nan_pose, T_world_surface)[0].outcome.code, Code::invalid_input);
  EXPECT_EQ(mark_errors_ray_cast(planned, one, camera, scene.T_world_camera, nan_pose)[0].outcome.code,
            Code::invalid_input);
  Eigen::Isometry3d scaled = scene.T_world_camera;
  scaled.linear() *= 1.01;
  EXPECT_EQ(mark_errors_ray_cast(planned, one, camera, scaled, T_world_surface)[0].outcome.code, Code::invalid_input);
  planar_pose::CameraInfo bad = camera;
  bad.K(0, 0) = -1.0;
  EXPECT_EQ(mark_errors_ray_cast(planned, one, bad, scene.T_world_camera, T_world_surface)[0].outcome.code,
            Code::invalid_input);
  // A detection that was not usable keeps its outcome, whatever the geometry.
  one[0].outcome = Outcome::failure(Code::quality_gate, "occluded");
  e = mark_errors_ray_cast(planned, one, camera, scene.T_world_camera, T_world_surface)[0];
  EXPECT_EQ(e.outcome.code, Code::quality_gate);
  EXPECT_EQ(mark_errors_ray_cast(planned, one, camera, nan_pose, T_world_surface)[0].outcome.code, Code::quality_gate);
  EXPECT_FALSE(summarise({e}).outcome.ok());
  // A usable detection at a non-finite pixel.
  one[0].outcome = Outcome::success();
  one[0].camera_px.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(mark_errors_ray_cast(planned, one, camera, scene.T_world_camera, T_world_surface)[0].outcome.code,
            Code::invalid_input);
  EXPECT_THROW(mark_errors_ray_cast({}, one, camera, scene.T_world_camera, T_world_surface), std::invalid_argument);
}

TEST(SurfaceMapping, LandedOnSurfaceInvertsTheProjectorHomography) {
  const PinholePx K = rig_projector();
  // The corner's wall_a (y = 0, faces +y) and the planar wall, projectors around them.
  const std::vector<Eigen::Isometry3d> surfaces = {
      surface_frame({0.75, 0.0, 0.6}, -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()),
      Eigen::Isometry3d::Identity()};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_m = 0.0;
  int cases = 0;
  for (const auto& T_world_surface : surfaces) {
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d target = T_world_surface * Eigen::Vector3d(0.2 * u(rng), 0.2 * u(rng), 0.0);
      const Eigen::Vector3d eye = T_world_surface * Eigen::Vector3d(0.5 * u(rng), 0.3 * u(rng), 1.0 + 0.3 * u(rng));
      const Eigen::Isometry3d T_world_projector = look_at(eye, target, T_world_surface.linear().col(1));
      const Eigen::Matrix3d H = projector_from_surface(K, T_world_projector, T_world_surface);
      for (int j = 0; j < 10; ++j) {
        const Eigen::Vector2d p(0.4 * u(rng), 0.4 * u(rng));
        const Eigen::Vector2d px = (H * p.homogeneous()).hnormalized();
        const auto landed = landed_on_surface(K, T_world_projector, px, T_world_surface);
        ASSERT_TRUE(landed.has_value());
        worst_m = std::max(worst_m, (*landed - p).norm());
        ++cases;
      }
    }
  }
  std::printf("[ figures  ] landed_on_surface o projector_from_surface: worst %.2e m over %d points\n", worst_m, cases);
  EXPECT_LT(worst_m, 1e-9);

  // The wall from 1 m straight on: the principal ray lands.
  const Eigen::Isometry3d wall = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d front = look_at({0, 0, 1}, {0, 0, 0}, Eigen::Vector3d::UnitY());
  EXPECT_TRUE(landed_on_surface(K, front, {959.5, 880.0}, wall).has_value());
  // Looking along the wall: the principal ray is parallel.
  const Eigen::Isometry3d along = look_at({0, 0, 1}, {1, 0, 1}, Eigen::Vector3d::UnitY());
  EXPECT_FALSE(landed_on_surface(K, along, {959.5, 880.0}, wall).has_value());
  // Looking away: behind.
  const Eigen::Isometry3d away = look_at({0, 0, 1}, {0, 0, 2}, Eigen::Vector3d::UnitY());
  EXPECT_FALSE(landed_on_surface(K, away, {959.5, 880.0}, wall).has_value());
  // Behind the wall looking at its back.
  const Eigen::Isometry3d back = look_at({0, 0, -1}, {0, 0, 0}, Eigen::Vector3d::UnitY());
  EXPECT_FALSE(landed_on_surface(K, back, {959.5, 880.0}, wall).has_value());
  EXPECT_FALSE(landed_on_surface(K, front, {std::numeric_limits<double>::quiet_NaN(), 0.0}, wall).has_value());
}

TEST(SurfaceMapping, ViewOfSurfaceGivesTheExperiment3SweepBack) {
  // params/sim_rig_experiment3.yaml: distances x angles about up = y around the wall's normal.
  const std::vector<double> distances_m = {0.9, 1.0, 1.1, 1.2, 1.3, 1.4};
  const std::vector<double> angles_deg = {-40, -30, -20, -10, 0, 10, 20, 30, 40};
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY(), normal = Eigen::Vector3d::UnitZ();
  double worst_distance_m = 0.0, worst_angle_deg = 0.0;
  for (const Eigen::Vector3d& target : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.2, 0.25, 0)}) {
    for (double d : distances_m) {
      for (double a : angles_deg) {
        const Eigen::Vector3d dir = Eigen::AngleAxisd(a * kDeg, up) * normal;
        const SurfaceView v = view_of_surface(look_at(target + d * dir, target, up), Eigen::Isometry3d::Identity());
        ASSERT_TRUE(v.outcome.ok()) << v.outcome.to_string();
        worst_distance_m = std::max(worst_distance_m, std::abs(v.distance_m - d));
        worst_angle_deg = std::max(worst_angle_deg, std::abs(v.angle_deg - a));
      }
    }
  }
  EXPECT_LT(worst_distance_m, 1e-9);
  EXPECT_LT(worst_angle_deg, 1e-9);
  // The same sweep before the corner's wall_b (x = 0, faces +x, its y = world z): the pose's y turn.
  const Eigen::Isometry3d wall_b = surface_frame({0.0, 0.75, 0.6}, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d target = wall_b.translation();
  const Eigen::Vector3d dir = Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitX();
  SurfaceView v = view_of_surface(look_at(target + 1.1 * dir, target, Eigen::Vector3d::UnitZ()), wall_b);
  ASSERT_TRUE(v.outcome.ok());
  EXPECT_NEAR(v.distance_m, 1.1, 1e-9);
  EXPECT_NEAR(v.angle_deg, 30.0, 1e-9);  // on wall_b's +x (world +y) side

  // Refusals: the axis runs away from the wall, the projector is behind it, a pose is not finite.
  const Eigen::Isometry3d wall = Eigen::Isometry3d::Identity();
  v = view_of_surface(look_at({0, 0, 1}, {0, 0, 2}, up), wall);
  EXPECT_EQ(v.outcome.code, Code::insufficient_data);
  EXPECT_EQ(v.distance_m, 0.0);
  v = view_of_surface(look_at({0, 0, 1}, {1, 0, 1}, up), wall);
  EXPECT_EQ(v.outcome.code, Code::insufficient_data);
  v = view_of_surface(look_at({0, 0, -1}, {0, 0, 0}, up), wall);
  EXPECT_EQ(v.outcome.code, Code::insufficient_data);
  EXPECT_NE(v.outcome.detail.find("faces away"), std::string::npos);
  Eigen::Isometry3d nan_pose = wall;
  nan_pose(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(view_of_surface(nan_pose, wall).outcome.code, Code::invalid_input);
}

TEST(SurfaceMapping, MarksOfSeveralSurfacesInOneImage) {
  // params/sim_rig_corner.yaml's fixed pose looking into the corner; a grid on each plane near the target.
  const PinholePx K = rig_projector();
  const cv::Size size(1920, 1080);
  const Eigen::Isometry3d T_world_projector = look_at({1.1, 1.1, 0.9}, {0.45, 0.45, 0.35}, Eigen::Vector3d::UnitZ());
  MarkSettings small;
  small.rows = 2;
  small.cols = 3;
  small.origin_x_m = -0.1;
  small.origin_y_m = -0.05;
  small.width_m = 0.2;
  small.height_m = 0.1;
  const std::vector<SurfaceMarks> corner = {
      // The short-throw projector throws upward: of the floor it reaches only the part near the corner.
      {MarkLayout(small), surface_frame({0.15, 0.15, 0.0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY())},
      {MarkLayout(small), surface_frame({0.45, 0.0, 0.45}, -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ())},
      {MarkLayout(small), surface_frame({0.0, 0.45, 0.45}, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ())}};
  const MarkImage all = render_marks_on_surfaces(corner, K, T_world_projector, size);
  ASSERT_EQ(all.marks.size(), 18u);
  cv::Mat expected = cv::Mat::zeros(size, CV_8UC1);
  for (std::size_t s = 0; s < corner.size(); ++s) {
    const MarkImage one =
        render_marks(corner[s].layout, projector_from_surface(K, T_world_projector, corner[s].T_world_surface), size);
    cv::max(expected, one.image, expected);
    for (std::size_t i = 0; i < one.marks.size(); ++i) {
      const RenderedMark& m = all.marks[6 * s + i];
      ASSERT_TRUE(m.outcome.ok()) << "surface " << s << " mark " << i << ": " << m.outcome.to_string();
      EXPECT_LT((m.projector_px - one.marks[i].projector_px).norm(), 1e-9);
      // Each mark's light lands where it was planned.
      const auto landed = landed_on_surface(K, T_world_projector, m.projector_px, corner[s].T_world_surface);
      ASSERT_TRUE(landed.has_value());
      EXPECT_LT((*landed - corner[s].layout.marks()[i].surface_m).norm(), 1e-9);
    }
  }
  EXPECT_EQ(cv::countNonZero(all.image != expected), 0);
  EXPECT_GT(cv::countNonZero(all.image), 18 * 50);

  // wall_a seen from its back (its normal flipped): nothing drawn, each of its marks refused.
  std::vector<SurfaceMarks> with_back = corner;
  with_back[1].T_world_surface = surface_frame({0.45, 0.0, 0.45}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
  const MarkImage refused = render_marks_on_surfaces(with_back, K, T_world_projector, size);
  for (int i = 6; i < 12; ++i) {
    EXPECT_EQ(refused.marks[i].outcome.code, Code::insufficient_data);
    EXPECT_NE(refused.marks[i].outcome.detail.find("faces away from the projector"), std::string::npos);
  }
  for (int i : {0, 5, 12, 17}) EXPECT_TRUE(refused.marks[i].outcome.ok());
  cv::Mat without_a = cv::Mat::zeros(size, CV_8UC1);
  for (std::size_t s : {0u, 2u}) {
    cv::max(
        without_a,
        render_marks(corner[s].layout, projector_from_surface(K, T_world_projector, corner[s].T_world_surface), size)
            .image,
        without_a);
  }
  EXPECT_EQ(cv::countNonZero(refused.image != without_a), 0);

  // A surface whose marks are behind the projector (in front of its plane, looking away), a NaN pose.
  const Eigen::Isometry3d looking_away = look_at({1.1, 1.1, 0.9}, {2.0, 2.0, 1.2}, Eigen::Vector3d::UnitZ());
  const MarkImage behind = render_marks_on_surfaces(corner, K, looking_away, size);
  for (const auto& m : behind.marks) EXPECT_FALSE(m.outcome.ok());
  EXPECT_EQ(cv::countNonZero(behind.image), 0);
  Eigen::Isometry3d nan_pose = T_world_projector;
  nan_pose.translation().z() = std::numeric_limits<double>::quiet_NaN();
  const MarkImage nan_image = render_marks_on_surfaces(corner, K, nan_pose, size);
  for (const auto& m : nan_image.marks) EXPECT_EQ(m.outcome.code, Code::invalid_input);
  EXPECT_THROW(render_marks_on_surfaces(corner, K, T_world_projector, cv::Size(0, 0)), std::invalid_argument);
}

}  // namespace
}  // namespace mpar::projection_check
