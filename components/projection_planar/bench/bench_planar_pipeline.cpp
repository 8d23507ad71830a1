// SPDX-License-Identifier: Apache-2.0
// Per-stage cost of the planar chain on this machine: detect (1280x720, the 14-tag poster as the
// rig camera sees it at ~1.2 m, noise sigma 3), pose (56 corners), warp (1920x1080, the shipped
// content and a worst-case full-frame item). Prints one table.
// Usage: bench_planar_pipeline [--json FILE]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include <mpar/bench/json_report.hpp>
#include <mpar/testing/synthetic_tag.hpp>

#include "mpar/apriltag_detector/detector.hpp"
#include "mpar/planar_pose/pose_estimator.hpp"
#include "mpar/planar_pose/rig_extrinsics.hpp"
#include "mpar/projection_planar/generator.hpp"

namespace {

using Clock = std::chrono::steady_clock;
const std::string kParams = MPAR_PARAMS_DIR;

void row(mpar::bench::Table& table, const char* name, int runs, const std::function<void()>& fn) {
  std::vector<double> ms;
  fn();  // warm-up
  for (int i = 0; i < runs; ++i) {
    const auto t0 = Clock::now();
    fn();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  std::printf("%-46s %6d %10.3f %10.3f %10.3f\n", name, runs, ms[ms.size() / 2], ms[ms.size() * 95 / 100], ms.back());
  table.row({name, runs, ms[ms.size() / 2], ms[ms.size() * 95 / 100], ms.back()});
}

Eigen::Isometry3d frontal(double distance_m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  T.translation() = Eigen::Vector3d(0.0, 0.0, distance_m);
  return T;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mpar;
  const std::string json = bench::take_json_flag(argc, argv);
  if (argc > 1) {
    std::fprintf(stderr, "usage: %s [--json FILE]\n", argv[0]);
    return 2;
  }
  bench::JsonReport report(
      "bench_planar_pipeline",
      "per-stage cost of the planar chain: detect 1280x720 (14 tags at 1.2 m), pose (56 corners), warp 1920x1080");
  auto& table = report.table("planar chain stages", {"stage", "runs", "median ms", "p95 ms", "max ms"});
  const auto map = planar_pose::load_tag_map(kParams + "/tag_map_wall.yaml");
  const auto camera = planar_pose::load_camera_info(kParams + "/calibration/camera.yaml");
  const auto projector = planar_pose::load_camera_info(kParams + "/calibration/projector.yaml");
  const auto rig = planar_pose::load_rig_extrinsics(kParams + "/calibration/camera_projector_extrinsics.yaml");
  const Eigen::Isometry3d T_world_camera = frontal(1.2);

  // Camera image of the poster: each tag's cell square mapped through the true camera pose.
  std::vector<apriltag::testing::SyntheticTag> tags;
  std::vector<planar_pose::TagObservation> truth_obs;
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  for (const auto& tag : map.tags) {
    std::array<cv::Point2d, 4> quad;
    planar_pose::TagObservation obs;
    obs.id = tag.id;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d p = (camera.K * (T_camera_world * tag.corners_world_m[k])).hnormalized();
      quad[k] = {p.x(), p.y()};
      obs.corners_px[k] = p;
    }
    apriltag::testing::SyntheticTag st;
    st.id = tag.id;
    st.H_px_cells = apriltag::testing::homography_for_corners(st.family, quad);
    tags.push_back(st);
    truth_obs.push_back(obs);
  }
  cv::Mat image = apriltag::testing::render_tags({camera.width_px, camera.height_px}, tags, 2);
  {
    cv::Mat noise(image.size(), CV_16SC1), wide;
    cv::RNG rng(7);
    rng.fill(noise, cv::RNG::NORMAL, 0, 3);
    image.convertTo(wide, CV_16SC1);
    wide += noise;
    wide.convertTo(image, CV_8UC1);
  }
  cv::Mat bgr;
  cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);

  std::printf("%-46s %6s %10s %10s %10s\n", "stage", "runs", "median ms", "p95 ms", "max ms");
  apriltag::DetectorSettings ds;  // the detector's defaults (adaptive decimation 1..2, 1 thread)
  apriltag::Detector detector(ds);
  std::size_t found = 0;
  row(table, "detect mono8 1280x720, defaults (14 tags)", 200,
      [&] { found = detector.detect(image, "mono8").detections.size(); });
  row(table, "detect bgr8 1280x720, defaults (14 tags)", 200, [&] { detector.detect(bgr, "bgr8"); });

  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.3);
  auto noisy = truth_obs;
  for (auto& o : noisy)
    for (auto& c : o.corners_px) c += Eigen::Vector2d(noise(rng), noise(rng));
  const planar_pose::PoseSettings ps;
  planar_pose::PoseResult pose;
  row(table, "pose homography (56 corners, 0.3 px noise)", 2000, [&] {
    pose = planar_pose::solve_pose(map, camera, rig.T_parent_child, noisy, planar_pose::PoseMethod::homography, ps);
  });
  const double err_h = (pose.T_world_camera.translation() - T_world_camera.translation()).norm();
  row(table, "pose refined (56 corners, 0.3 px noise)", 2000, [&] {
    pose = planar_pose::solve_pose(map, camera, rig.T_parent_child, noisy, planar_pose::PoseMethod::refined, ps);
  });
  const double err_r = (pose.T_world_camera.translation() - T_world_camera.translation()).norm();

  const auto content = projection_planar::load_content(kParams + "/content_planar.yaml");
  projection_planar::PlanarWarper warper(content, projector);
  const Eigen::Isometry3d T_world_projector = T_world_camera * rig.T_parent_child;
  cv::Mat frame;
  row(table, "warp 1920x1080, shipped content (4 items)", 200, [&] { warper.render(T_world_projector, frame); });

  projection_planar::Content full;
  cv::Mat big(1080, 1920, CV_8UC3);
  cv::randu(big, cv::Scalar::all(0), cv::Scalar::all(255));
  const double hw = 0.77 * 1.3, hh = 0.43 * 1.3;  // larger than the projector's view at 1.2 m
  full.items.push_back(
      projection_planar::make_content_item("full", big,
                                           {Eigen::Vector3d(-hw, hh, 0), Eigen::Vector3d(hw, hh, 0),
                                            Eigen::Vector3d(hw, -hh, 0), Eigen::Vector3d(-hw, -hh, 0)}));
  projection_planar::PlanarWarper full_warper(full, projector);
  row(table, "warp 1920x1080, one item filling the frame", 100, [&] { full_warper.render(T_world_projector, frame); });

  cv::Mat reference;
  const cv::Matx33d h_ref(1.1, 0.05, -20, -0.03, 1.05, 10, 1e-5, 2e-5, 1);
  row(table, "reference: cv::warpPerspective 1080p bgr", 100,
      [&] { cv::warpPerspective(big, reference, h_ref, big.size(), cv::INTER_LINEAR); });

  planar_pose::CameraInfo lens = projector;
  lens.D = {-0.05, 0.01, 0.0, 0.0, 0.0};
  const auto t0 = Clock::now();
  projection_planar::PlanarWarper lens_warper(content, lens, projection_planar::WarpSettings{true});
  const double map_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  row(table, "warp 1920x1080, 4 items + lens pre-compensation", 100,
      [&] { lens_warper.render(T_world_projector, frame); });

  projection_planar::PlanarProjectionGenerator gen(content, projector, {}, {});
  projection_planar::PoseInput stale;
  stale.valid = true;
  stale.stamp_s = 0.0;
  stale.outcome = Outcome::success();
  stale.T_world_projector = T_world_projector;
  row(table, "fail-safe dark frame 1920x1080", 200, [&] { gen.generate(stale, 10.0, frame); });

  std::printf("\ndetections found: %zu of 14; pose error vs truth: homography %.3f mm, refined %.3f mm\n", found,
              1e3 * err_h, 1e3 * err_r);
  std::printf("lens pre-compensation map build (once, at construction): %.0f ms\n", map_ms);
  std::printf("threads: OpenCV %d\n", cv::getNumThreads());
  report.setting("detections_found_of_14", found);
  report.setting("pose_error_homography_mm", 1e3 * err_h);
  report.setting("pose_error_refined_mm", 1e3 * err_r);
  report.setting("lens_map_build_ms", map_ms);
  report.setting("opencv_threads", cv::getNumThreads());
  return report.write(json) ? 0 : 1;
}
