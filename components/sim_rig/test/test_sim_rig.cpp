// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/sim_rig.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace mpar::sim_rig {
namespace {

SceneDescription planar_scene() { return load_scene(test::params_file("scene_planar_wall.yaml")); }

bool bit_identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

// Projector frames with one white square: the lit spot in the camera image sits where the
// ray-cast ground truth of the square's centre pixel projects, within 1 px.
TEST(SimRig, ProjectedSquareAppearsWhereRayCastingPredicts) {
  const std::vector<Eigen::Isometry3d> poses = {
      render::look_at({0.1, 0.05, 1.2}, {0.0, 0.0, 0.0}, {0, 1, 0}),
      render::look_at({-0.45, 0.0, 1.0}, {0.0, 0.02, 0.0}, {0, 1, 0}),
  };
  SimRig sim(planar_scene(), test::with_fixed_poses(test::noise_free_rig(), TrajectoryAnchor::projector, poses));
  const auto& kp = sim.rig().truth.projector;
  const auto& kc = sim.rig().truth.rgb_camera;
  const cv::Mat black(kp.height, kp.width, CV_8UC3, cv::Scalar::all(0));
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double t = static_cast<double>(i) + 0.5;
    sim.set_projector_image(black);
    const SimFrame dark = sim.step(t);
    // Squares aimed at the plain white poster band above the tag rows (uniform albedo around
    // them); the ground truth below comes from ray casting the chosen pixel, not from the aim.
    for (const Eigen::Vector3d& aim :
         {Eigen::Vector3d(-0.2, 0.25, 0.0), Eigen::Vector3d(0.15, 0.3, 0.0), Eigen::Vector3d(0.35, 0.22, 0.0)}) {
      const auto aim_px = render::project(dark.projector_intrinsics_true, dark.T_world_projector.inverse() * aim);
      ASSERT_TRUE(aim_px.has_value());
      const Eigen::Vector2d centre(std::round(aim_px->x()), std::round(aim_px->y()));
      ASSERT_TRUE(centre.x() > 10 && centre.y() > 10 && centre.x() < kp.width - 10 && centre.y() < kp.height - 10)
          << "test geometry: aim outside the projector frame";
      cv::Mat frame = black.clone();
      frame(cv::Rect(static_cast<int>(centre.x()) - 4, static_cast<int>(centre.y()) - 4, 9, 9))
          .setTo(cv::Scalar::all(255));
      sim.set_projector_image(frame);
      const SimFrame lit = sim.step(t);
      const auto truth_world = sim.projector_pixel_to_world(centre, lit);
      ASSERT_TRUE(truth_world.has_value());
      const auto truth_px = render::project(kc, lit.T_world_camera.inverse() * *truth_world);
      ASSERT_TRUE(truth_px.has_value());
      cv::Mat diff;
      cv::absdiff(lit.image_bgr, dark.image_bgr, diff);
      cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
      const cv::Moments m = cv::moments(diff);
      ASSERT_GT(m.m00, 0.0) << "square not visible";
      const Eigen::Vector2d seen(m.m10 / m.m00, m.m01 / m.m00);
      std::printf("pose %zu square (%.0f, %.0f): camera error (%+.3f, %+.3f) px\n", i, centre.x(), centre.y(),
                  seen.x() - truth_px->x(), seen.y() - truth_px->y());
      EXPECT_LT((seen - *truth_px).norm(), 1.0);
    }
  }
}

// lighting.projector_gamma: a mid-grey projector frame adds (128 / 255)^gamma of the light a white
// frame adds (the renderer is linear in the frame it is given; the 8-bit table gives 56 / 255 at
// 2.2). Measured on the wall poster's white band, noise free, ambient lowered so white does not clip.
TEST(SimRig, ProjectorGammaLightsTheWallByThePowerLaw) {
  const std::vector<Eigen::Isometry3d> poses = {render::look_at({0.0, 0.0, 1.0}, {0.0, 0.0, 0.0}, {0, 1, 0})};
  for (const double gamma : {1.0, 2.2}) {
    RigDescription rig = test::with_fixed_poses(test::noise_free_rig(), TrajectoryAnchor::projector, poses);
    rig.lighting.ambient = 0.1;
    rig.lighting.projector_gamma = gamma;
    SimRig sim(planar_scene(), rig);
    const auto& kp = sim.rig().truth.projector;
    const auto grey_of = [&](int level) {
      sim.set_projector_image(cv::Mat(kp.height, kp.width, CV_8UC3, cv::Scalar::all(level)));
      cv::Mat grey;
      cv::cvtColor(sim.step(0.5).image_bgr, grey, cv::COLOR_BGR2GRAY);
      cv::Mat out;
      grey.convertTo(out, CV_32F);
      return out;
    };
    const cv::Mat black = grey_of(0);
    const cv::Mat mid = grey_of(128);
    const cv::Mat white = grey_of(255);
    std::vector<float> ratios;
    for (int v = 0; v < white.rows; ++v) {
      for (int u = 0; u < white.cols; ++u) {
        const float full = white.at<float>(v, u) - black.at<float>(v, u);
        // Bright surfaces well inside the projected area (not the dark tag bits, not clipped).
        if (full > 150.0f && white.at<float>(v, u) < 250.0f) {
          ratios.push_back((mid.at<float>(v, u) - black.at<float>(v, u)) / full);
        }
      }
    }
    ASSERT_GT(ratios.size(), 100000U) << gamma;
    std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
    const double median = ratios[ratios.size() / 2];
    const double expected = std::pow(128.0 / 255.0, gamma);
    std::printf("projector_gamma %.1f: %zu pixels, median mid-grey / white light %.4f (law %.4f)\n", gamma,
                ratios.size(), median, expected);
    // Measured: 0.5052 at 1.0 (law 0.5020), 0.2216 at 2.2 (law 0.2195), 270 867 pixels: the camera's 8-bit
    // rounding biases it by ~0.003; tolerance ~3x. Either law is ~0.28 from the other.
    EXPECT_NEAR(median, expected, 0.01) << gamma;
  }
}

TEST(SimRig, ProjectorFocalLengthChangesWithDistance) {
  const std::vector<Eigen::Isometry3d> poses = {render::look_at({0.0, 0.0, 1.3}, {0.0, 0.0, 0.0}, {0, 1, 0})};
  SimRig sim(planar_scene(), test::with_fixed_poses(test::noise_free_rig(), TrajectoryAnchor::projector, poses));
  const SimFrame f = sim.step(0.0);
  EXPECT_NEAR(f.projector_distance_m, 1.3, 1e-9);
  const auto& fc = sim.rig().projector_focal_change;
  const double expected =
      sim.rig().truth.projector.fx * (1.0 + fc.relative_change_per_m * (1.3 - fc.reference_distance_m));
  EXPECT_NEAR(f.projector_intrinsics_true.fx, expected, 1e-9);
  EXPECT_NE(f.projector_intrinsics_true.fx, sim.rig().truth.projector.fx);
}

// Depth points of the wall lie on the plane z = 0 within the configured noise.
TEST(SimRig, DepthPointsLieOnTheWallWithinConfiguredNoise) {
  const std::vector<Eigen::Isometry3d> poses = {render::look_at({0.3, 0.1, 1.6}, {0.0, 0.0, 0.0}, {0, 1, 0})};
  RigDescription rig =
      test::with_fixed_poses(load_rig(test::params_file("sim_rig.yaml")), TrajectoryAnchor::camera, poses);
  SimRig sim(planar_scene(), rig);
  const SimFrame f = sim.step(0.0);
  ASSERT_EQ(f.depth_points_xyz.type(), CV_32FC3);
  ASSERT_EQ(f.depth_points_xyz.size(), cv::Size(640, 576));
  const Eigen::Vector3d n_depth = f.T_world_depth.linear().transpose() * Eigen::Vector3d::UnitZ();
  const DepthNoise& dn = rig.depth_noise;
  int count = 0, outside_3sigma = 0;
  double sum = 0.0, sum_sq = 0.0;
  for (int v = 0; v < f.depth_points_xyz.rows; ++v) {
    for (int u = 0; u < f.depth_points_xyz.cols; ++u) {
      const cv::Vec3f p = f.depth_points_xyz.at<cv::Vec3f>(v, u);
      if (std::isnan(p[2])) continue;
      const Eigen::Vector3d pd(p[0], p[1], p[2]);
      const Eigen::Vector3d pw = f.T_world_depth * pd;
      if (std::abs(pw.x()) > 1.9 || std::abs(pw.y()) > 1.25) continue;
      // Noise moves the point along its pixel ray by delta_z * (x/z, y/z, 1); the plane residual
      // is that displacement's normal component. sigma_z uses the noisy z (differs by < 1e-5 rel).
      const double z = pd.z();
      const double sigma_z = dn.sigma_a_m + dn.sigma_b_per_m * z * z;
      const double sigma_plane = sigma_z * std::abs(n_depth.dot(pd / z));
      const double normalized = pw.z() / sigma_plane;
      ++count;
      sum += normalized;
      sum_sq += normalized * normalized;
      if (std::abs(normalized) > 3.0) ++outside_3sigma;
    }
  }
  ASSERT_GT(count, 300000);
  const double mean = sum / count;
  const double rms = std::sqrt(sum_sq / count);
  std::printf("wall depth residuals: %d points, mean %.4f sigma, rms %.4f sigma, %.3f%% beyond 3 sigma\n", count, mean,
              rms, 100.0 * outside_3sigma / count);
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(rms, 1.0, 0.03);
  EXPECT_LT(static_cast<double>(outside_3sigma) / count, 0.004);  // Gaussian: 0.27 %
}

TEST(SimRig, SameSeedIsBitIdenticalDifferentSeedDiffers) {
  const std::vector<Eigen::Isometry3d> poses = {render::look_at({0.2, 0.0, 1.1}, {0.0, 0.0, 0.0}, {0, 1, 0}),
                                                render::look_at({-0.2, 0.1, 1.0}, {0.0, 0.0, 0.0}, {0, 1, 0})};
  RigDescription rig =
      test::with_fixed_poses(load_rig(test::params_file("sim_rig.yaml")), TrajectoryAnchor::camera, poses);
  const auto run = [&](std::uint32_t seed) {
    rig.seed = seed;
    SimRig sim(planar_scene(), rig);
    cv::Mat frame(1080, 1920, CV_8UC3, cv::Scalar(30, 160, 90));
    sim.set_projector_image(frame);
    std::vector<SimFrame> out;
    out.push_back(sim.step(0.2));
    out.push_back(sim.step(1.2));
    return out;
  };
  const auto a = run(42);
  const auto b = run(42);
  const auto c = run(43);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(bit_identical(a[i].image_bgr, b[i].image_bgr)) << "frame " << i;
    EXPECT_TRUE(bit_identical(a[i].depth_points_xyz, b[i].depth_points_xyz)) << "frame " << i;
    EXPECT_FALSE(bit_identical(a[i].image_bgr, c[i].image_bgr)) << "frame " << i;
    EXPECT_FALSE(bit_identical(a[i].depth_m, c[i].depth_m)) << "frame " << i;
    // Same scene, independent noise: the difference has std sqrt(2) * sigma (no clipping here).
    cv::Mat da, dc, diff;
    a[i].image_bgr.convertTo(da, CV_32F);
    c[i].image_bgr.convertTo(dc, CV_32F);
    cv::subtract(da, dc, diff);
    cv::Scalar mean, stddev;
    cv::meanStdDev(diff.reshape(1), mean, stddev);
    EXPECT_NEAR(stddev[0], std::sqrt(2.0) * rig.image_noise.gaussian_sigma, 0.15) << "frame " << i;
  }
  // Successive frames get different noise even at the same pose.
  EXPECT_FALSE(bit_identical(a[0].image_bgr, a[1].image_bgr));
}

TEST(SimRig, RejectsWrongProjectorFrames) {
  SimRig sim(planar_scene(), test::noise_free_rig());
  EXPECT_THROW(sim.set_projector_image(cv::Mat(720, 1280, CV_8UC3)), std::invalid_argument);
  EXPECT_THROW(sim.set_projector_image(cv::Mat(1080, 1920, CV_8UC1)), std::invalid_argument);
  EXPECT_THROW(sim.set_projector_image(cv::Mat()), std::invalid_argument);
}

TEST(SimRig, FromFilesAndTruePosesFollowTheExtrinsics) {
  auto sim = SimRig::from_files(test::params_file("scene_corner.yaml"), test::params_file("sim_rig.yaml"));
  Eigen::Isometry3d T_wc, T_wd, T_wp;
  sim->true_poses(3.5, T_wc, T_wd, T_wp);
  EXPECT_TRUE((T_wc.inverse() * T_wp).isApprox(sim->rig().truth.T_camera_projector, 1e-12));
  EXPECT_TRUE((T_wc.inverse() * T_wd).isApprox(sim->rig().truth.T_camera_depth, 1e-12));
  // Anchor is the projector: it follows the sweep exactly.
  EXPECT_TRUE(T_wp.isApprox(sim->trajectory().T_world_anchor(3.5), 1e-12));
  EXPECT_EQ(sim->tag_map().size(), 1U);
}

// The rendered depth of the corner scene (planes, boxes, cylinders) agrees with the exact ray
// caster that provides the ground truth, away from depth discontinuities.
TEST(SimRig, RenderedDepthAgreesWithRayCasterOnTheCornerScene) {
  const std::vector<Eigen::Isometry3d> poses = {render::look_at({1.3, 1.2, 0.9}, {0.4, 0.4, 0.15}, {0, 0, 1}),
                                                render::look_at({0.9, 1.5, 0.7}, {0.3, 0.5, 0.1}, {0, 0, 1})};
  SimRig sim(load_scene(test::params_file("scene_corner.yaml")),
             test::with_fixed_poses(test::noise_free_rig(), TrajectoryAnchor::camera, poses));
  const auto& kd = sim.rig().truth.depth_camera;
  std::map<std::string, int> surfaces_seen;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const SimFrame f = sim.step(static_cast<double>(i) + 0.5);
    int compared = 0;
    int beyond_tolerance = 0;
    double worst_m = 0.0;
    for (int v = 2; v < kd.height - 2; v += 3) {
      for (int u = 2; u < kd.width - 2; u += 3) {
        const Eigen::Vector3d ray_depth((u - kd.cx) / kd.fx, (v - kd.cy) / kd.fy, 1.0);
        const auto hit = sim.ray_caster().cast(f.T_world_depth.translation(), f.T_world_depth.linear() * ray_depth);
        const float z = f.depth_m.at<float>(v, u);
        // Skip pixels next to a depth discontinuity (their pixel centre may sit on either side).
        bool edge = false;
        for (int dv = -1; dv <= 1; ++dv) {
          for (int du = -1; du <= 1; ++du) {
            const float zn = f.depth_m.at<float>(v + dv, u + du);
            edge = edge || std::isnan(zn) != std::isnan(z) || std::abs(zn - z) > 0.02F;
          }
        }
        if (edge) continue;
        if (!hit) {
          EXPECT_TRUE(std::isnan(z)) << u << "," << v;
          continue;
        }
        const double z_cast = (f.T_world_depth.inverse() * hit->point_world).z();
        if (z_cast > kd.far_m || z_cast < kd.near_m) continue;
        ASSERT_FALSE(std::isnan(z)) << u << "," << v << " hit " << hit->surface;
        worst_m = std::max(worst_m, std::abs(z - z_cast));
        if (std::abs(z - z_cast) > 2e-4) ++beyond_tolerance;
        ++surfaces_seen[hit->surface];
        ++compared;
      }
    }
    EXPECT_GT(compared, 20000) << "pose " << i;
    // Cylinders are rendered as 96-facet prisms (chord error r (1 - cos(pi/96)) < 0.05 mm, more
    // along grazing rays near their silhouettes), and pixels on contact lines (box on floor) may
    // fall on either surface: 99 % within 0.2 mm, none beyond 1 cm.
    std::printf("pose %zu: %d pixels compared, %.3f %% beyond 0.2 mm, worst %.2f mm\n", i, compared,
                100.0 * beyond_tolerance / compared, 1e3 * worst_m);
    EXPECT_LT(static_cast<double>(beyond_tolerance) / compared, 0.01) << "pose " << i;
    EXPECT_LT(worst_m, 0.01) << "pose " << i;
  }
  for (const char* s : {"floor", "wall_a", "wall_b", "box_large", "box_small", "cylinder_tall", "cylinder_short"}) {
    EXPECT_GT(surfaces_seen[s], 20) << s << " not compared";
  }
}

// The checkerboard scene (calibration target): OpenCV's sub-pixel corners in a noise-free view
// match the projected inner corners (OpenCV and the renderer share the pixel convention). A
// little optical blur keeps the X-junctions band-limited: on perfectly sharp renders
// cornerSubPix shows ±0.1 px pixel-phase errors (aliasing, not geometry).
TEST(SimRig, CheckerboardCornersMatchProjectedGroundTruth) {
  const std::vector<Eigen::Isometry3d> poses = {render::look_at({0.15, 0.1, 0.8}, {0.0, 0.0, 0.0}, {0, 1, 0}),
                                                render::look_at({-0.4, -0.1, 0.7}, {0.02, 0.0, 0.0}, {0.2, 1, 0})};
  RigDescription rig = test::with_fixed_poses(test::noise_free_rig(), TrajectoryAnchor::camera, poses);
  rig.lighting.ambient = 0.9;
  rig.image_noise.blur_sigma_px = 0.7;
  SimRig sim(load_scene(test::params_file("scene_checkerboard.yaml")), rig);
  const auto truth_world = checkerboard_inner_corners(sim.scene().checkerboards.front());
  const auto& K = sim.rig().truth.rgb_camera;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const SimFrame f = sim.step(static_cast<double>(i) + 0.5);
    cv::Mat grey;
    cv::cvtColor(f.image_bgr, grey, cv::COLOR_BGR2GRAY);
    std::vector<cv::Point2f> found;
    ASSERT_TRUE(cv::findChessboardCorners(grey, cv::Size(9, 6), found)) << "pose " << i;
    cv::cornerSubPix(grey, found, cv::Size(9, 9), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
    ASSERT_EQ(found.size(), truth_world.size());
    // OpenCV may start from either end of the board: compare with the better of both orders.
    double worst[2] = {0.0, 0.0};
    for (std::size_t k = 0; k < found.size(); ++k) {
      for (int order = 0; order < 2; ++order) {
        const std::size_t j = order == 0 ? k : found.size() - 1 - k;
        const auto truth = render::project(K, f.T_world_camera.inverse() * truth_world[j]);
        worst[order] = std::max(worst[order], std::hypot(found[k].x - truth->x(), found[k].y - truth->y()));
      }
    }
    const double best = std::min(worst[0], worst[1]);
    std::printf("pose %zu: checkerboard worst corner error %.3f px\n", i, best);
    EXPECT_LT(best, 0.1) << "pose " << i;
  }
}

}  // namespace
}  // namespace mpar::sim_rig
