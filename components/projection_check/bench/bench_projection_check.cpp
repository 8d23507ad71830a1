// SPDX-License-Identifier: Apache-2.0
// The cost of one check frame at the rig's sizes (issue 14's budget: <= 10 ms of pipeline time):
// render the 4 x 5 dots into the 1920x1080 projector image, find the 20 dots in the 1280x720 camera
// frame with its reference frame, fit H_w^c from the 14 tags of the wall poster (56 corners), and map
// the marks (homography and ray cast). The camera frames come from the projection_check tests' scene
// renderer (test/check_scene.cpp), made once and not timed: the rig 1.2 m from the wall, turned 20 deg.
// Usage: bench_projection_check [--runs N] [--json FILE]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <mpar/bench/json_report.hpp>

#include "../test/check_scene.hpp"
#include "mpar/projection_check/mark_detection.hpp"
#include "mpar/projection_check/marks.hpp"
#include "mpar/projection_check/surface_mapping.hpp"
#include "mpar/projection_check/world_mapping.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using namespace mpar;
using namespace mpar::projection_check;

struct Stats {
  double median_ms = 0.0;
  double p95_ms = 0.0;
  double max_ms = 0.0;
};

Stats row(bench::Table& table, const char* name, int runs, const std::function<void()>& fn) {
  std::vector<double> ms;
  fn();  // warm-up: first-touch allocations and OpenCV's lazy initialisation
  for (int i = 0; i < runs; ++i) {
    const auto t0 = Clock::now();
    fn();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  const Stats s{ms[ms.size() / 2], ms[ms.size() * 95 / 100], ms.back()};
  std::printf("%-64s %6d %10.3f %10.3f %10.3f\n", name, runs, s.median_ms, s.p95_ms, s.max_ms);
  table.row({name, runs, s.median_ms, s.p95_ms, s.max_ms});
  return s;
}

// params/tag_map_wall.yaml's poster: 7 x 2 tags of 0.10 m, 0.15 m apart, rows at y = +-0.075.
planar_pose::TagMap wall_poster() {
  std::vector<planar_pose::TagMapEntry> tags;
  for (int row = 0; row < 2; ++row) {
    for (int col = 0; col < 7; ++col) {
      planar_pose::TagMapEntry e;
      e.id = 7 * row + col;
      e.size_m = 0.10;
      const Eigen::Vector3d c(-0.45 + 0.15 * col, row == 0 ? 0.075 : -0.075, 0.0);
      const auto corners = planar_pose::tag_corners_in_tag_frame(e.size_m);
      for (int k = 0; k < 4; ++k)
        e.corners_world_m[static_cast<std::size_t>(k)] = c + corners[static_cast<std::size_t>(k)];
      tags.push_back(e);
    }
  }
  return planar_pose::make_tag_map("wall_poster", "tag36h11", tags, "bench");
}

}  // namespace

int main(int argc, char** argv) {
  const std::string json = bench::take_json_flag(argc, argv);
  int runs = 200;
  if (argc == 3 && std::strcmp(argv[1], "--runs") == 0) {
    runs = std::atoi(argv[2]);
  } else if (argc != 1) {
    std::fprintf(stderr, "usage: %s [--runs N] [--json FILE]\n", argv[0]);
    return 2;
  }
  if (runs < 20) {
    std::fprintf(stderr, "%s: --runs must be at least 20\n", argv[0]);
    return 2;
  }
  bench::JsonReport report(
      "bench_projection_check",
      "cost of one check frame: render 4x5 dots 1920x1080, detect 20 dots 1280x720 with reference, "
      "H_w^c from 14 tags, mark errors");
  report.setting("runs", runs);
  auto& table = report.table("check frame stages", {"stage", "runs", "median ms", "p95 ms", "max ms"});

  // The rig (camera 1280x720 fx 605, projector 1920x1080 fx 1536 cy 880) 1.2 m from the wall's
  // content centre, turned 20 deg; the content area of the planar scene, |x| <= 0.45, 0.15 <= y <= 0.36.
  test::Rig rig = test::make_rig(1.2, 20.0);
  {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(20.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                              Eigen::Vector3d(1, -1, -1).asDiagonal();
    rig.T_camera_surface.linear() = R;
    rig.T_camera_surface.translation() = Eigen::Vector3d(0, 0, 1.2) - R * Eigen::Vector3d(0.0, 0.2, 0.0);
  }
  MarkSettings ms;
  ms.origin_x_m = -0.45;
  ms.origin_y_m = 0.15;
  ms.width_m = 0.9;
  ms.height_m = 0.21;
  const MarkLayout layout(ms);
  const Eigen::Isometry3d T_world_surface = Eigen::Isometry3d::Identity();  // the wall is the world's z = 0
  const Eigen::Isometry3d T_world_camera = T_world_surface * rig.T_camera_surface.inverse();
  const Eigen::Isometry3d T_world_projector = T_world_camera * rig.T_camera_projector;
  const PinholePx K_projector{rig.K_projector(0, 0), rig.K_projector(1, 1), rig.K_projector(0, 2),
                              rig.K_projector(1, 2)};
  const Eigen::Matrix3d H_projector_surface = projector_from_surface(K_projector, T_world_projector, T_world_surface);

  // The camera frames (the simulator's figures: blur 0.5 px, noise 2, ambient 0.35; gamma 2.2).
  MarkImage marks = render_marks(layout, H_projector_surface, rig.projector_size);
  int reachable = 0;
  for (const auto& m : marks.marks) reachable += m.outcome.ok() ? 1 : 0;
  test::FrameOptions o;
  o.blur_sigma_px = 0.5;
  o.noise_sigma = 2.0;
  o.gamma = 2.2;
  o.ambient = 0.35;
  o.poster = true;
  o.content_level = 0.2;
  const test::Frames frames = test::render_frames(rig, H_projector_surface, marks.image, o);
  cv::Mat frame_bgr, reference_bgr;
  cv::cvtColor(frames.marks, frame_bgr, cv::COLOR_GRAY2BGR);
  cv::cvtColor(frames.reference, reference_bgr, cv::COLOR_GRAY2BGR);
  std::vector<Eigen::Vector2d> predicted_px;
  for (std::size_t i = 0; i < marks.marks.size(); ++i) {
    // A tracked pose is a few px off.
    predicted_px.push_back(test::truth_camera_px(rig, H_projector_surface, marks.marks[i].projector_px) +
                           Eigen::Vector2d(3.0 * std::cos(1.7 * i), 3.0 * std::sin(1.7 * i)));
  }
  std::vector<Eigen::Vector2d> planned;
  for (const auto& m : layout.marks()) planned.push_back(m.surface_m);

  // The poster's tags as the detector reports them: corners through the camera, 0.1 px noise.
  const planar_pose::TagMap map = wall_poster();
  std::vector<apriltag::Detection> detections;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.1);
  for (const auto& tag : map.tags) {
    apriltag::Detection d;
    d.family = map.family;
    d.id = tag.id;
    for (std::size_t k = 0; k < 4; ++k) {
      const Eigen::Vector2d p = (rig.H_camera_surface() * tag.corners_world_m[k].head<2>().homogeneous()).hnormalized();
      d.corners_px[k] = cv::Point2d(p.x() + noise(rng), p.y() + noise(rng));
    }
    detections.push_back(d);
  }

  std::printf("%-64s %6s %10s %10s %10s\n", "stage", "runs", "median ms", "p95 ms", "max ms");
  const cv::Size projector_size = rig.projector_size;
  row(table, "render_marks 4x5 dots into 1920x1080", runs,
      [&] { marks = render_marks(layout, H_projector_surface, projector_size); });
  const std::vector<SurfaceMarks> wall = {{layout, T_world_surface}};
  row(table, "render_marks_on_surfaces, the wall (from the poses)", runs,
      [&] { marks = render_marks_on_surfaces(wall, K_projector, T_world_projector, projector_size); });
  // Experiment 4's corner: a 2 x 3 grid on each of the floor and the two walls, from params/sim_rig_corner.yaml's
  // fixed pose (eye [1.1, 1.1, 0.9] looking at [0.45, 0.45, 0.35], up z).
  std::vector<SurfaceMarks> corner;
  {
    MarkSettings small;
    small.rows = 2;
    small.cols = 3;
    small.origin_x_m = -0.1;
    small.origin_y_m = -0.05;
    small.width_m = 0.2;
    small.height_m = 0.1;
    auto frame = [](const Eigen::Vector3d& origin, const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() << x, y, x.cross(y);
      T.translation() = origin;
      return T;
    };
    corner = {{MarkLayout(small), frame({0.15, 0.15, 0.0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY())},
              {MarkLayout(small), frame({0.45, 0.0, 0.45}, -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ())},
              {MarkLayout(small), frame({0.0, 0.45, 0.45}, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ())}};
  }
  Eigen::Isometry3d T_world_projector_corner = Eigen::Isometry3d::Identity();
  {
    const Eigen::Vector3d eye(1.1, 1.1, 0.9), z = (Eigen::Vector3d(0.45, 0.45, 0.35) - eye).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    T_world_projector_corner.linear() << x, z.cross(x), z;
    T_world_projector_corner.translation() = eye;
  }
  MarkImage corner_marks;
  row(table, "render_marks_on_surfaces, the corner (3 surfaces, 18 dots)", runs,
      [&] { corner_marks = render_marks_on_surfaces(corner, K_projector, T_world_projector_corner, projector_size); });
  int corner_drawn = 0;
  for (const auto& m : corner_marks.marks) corner_drawn += m.outcome.ok() ? 1 : 0;
  report.setting("corner_marks_drawn_of_18", corner_drawn);

  // projector/image is bgr8 (sim_rig and the projector driver take bgr8 or rgb8): the dots image converted.
  cv::Mat projector_bgr;
  row(table, "marks image mono8 -> bgr8 1920x1080", runs,
      [&] { cv::cvtColor(marks.image, projector_bgr, cv::COLOR_GRAY2BGR); });
  std::vector<DetectedMark> found;
  row(table, "detect_marks 20 dots mono8 1280x720 with reference", runs,
      [&] { found = detect_marks(frames.marks, frames.reference, predicted_px); });
  row(table, "detect_marks 20 dots bgr8 1280x720 with reference", runs,
      [&] { detect_marks(frame_bgr, reference_bgr, predicted_px); });
  SurfaceHomography H;
  row(table, "estimate_surface_homography, 14 tags (56 corners)", runs,
      [&] { H = estimate_surface_homography(detections, map, rig.camera); });
  std::vector<MarkError> errors;
  row(table, "mark_errors through H_w^c (20 marks)", runs, [&] { errors = mark_errors(layout, found, H, rig.camera); });
  const ErrorSummary by_h = summarise(errors);
  row(table, "mark_errors_ray_cast (20 marks)", runs,
      [&] { errors = mark_errors_ray_cast(planned, found, rig.camera, T_world_camera, T_world_surface); });
  const ErrorSummary by_ray = summarise(errors);
  SurfaceView view;
  row(table, "view_of_surface", runs, [&] { view = view_of_surface(T_world_projector, T_world_surface); });

  // The whole check frame as the node runs it: the marks image out, then the camera frame in.
  const Stats mono = row(table, "check frame: render + detect mono8 + H_w^c + errors", runs, [&] {
    marks = render_marks(layout, H_projector_surface, projector_size);
    found = detect_marks(frames.marks, frames.reference, predicted_px);
    H = estimate_surface_homography(detections, map, rig.camera);
    errors = mark_errors(layout, found, H, rig.camera);
  });
  const Stats bgr = row(table, "check frame: render + to bgr8 + detect bgr8 + H_w^c + errors", runs, [&] {
    marks = render_marks(layout, H_projector_surface, projector_size);
    cv::cvtColor(marks.image, projector_bgr, cv::COLOR_GRAY2BGR);
    found = detect_marks(frame_bgr, reference_bgr, predicted_px);
    H = estimate_surface_homography(detections, map, rig.camera);
    errors = mark_errors(layout, found, H, rig.camera);
  });

  int usable = 0;
  for (const auto& d : found) usable += d.outcome.usable() ? 1 : 0;
  std::printf("\nmarks reachable %d of 20, found %d of 20; H_w^c %s, %d corners, RMS %.3f px\n", reachable, usable,
              mpar::code_name(H.outcome.code), H.corners_used, H.corner_rms_px);
  std::printf("mark error through H_w^c: median %.3f mm, max %.3f mm; ray cast: median %.3f mm, max %.3f mm\n",
              by_h.median_mm, by_h.max_mm, by_ray.median_mm, by_ray.max_mm);
  std::printf("projector view: %.3f m, %.2f deg; threads: OpenCV %d\n", view.distance_m, view.angle_deg,
              cv::getNumThreads());
  report.setting("marks_reachable_of_20", reachable);
  report.setting("marks_found_of_20", usable);
  report.setting("homography_corners", H.corners_used);
  report.setting("homography_corner_rms_px", H.corner_rms_px);
  report.setting("error_homography_median_mm", by_h.median_mm);
  report.setting("error_ray_cast_median_mm", by_ray.median_mm);
  report.setting("projector_distance_m", view.distance_m);
  report.setting("projector_angle_deg", view.angle_deg);
  report.setting("opencv_threads", cv::getNumThreads());
  // The budget is judged on the median; the p95 (in the table) also shows other load on the machine.
  const bool met_mono = report.target("check frame median, mono8", mono.median_ms, "<=", 10.0, "ms");
  const bool met_bgr = report.target("check frame median, bgr8", bgr.median_ms, "<=", 10.0, "ms");
  if (!met_mono || !met_bgr) report.note("the check frame is over the issue's 10 ms budget on this machine");
  if (reachable != 20 || usable != 20) report.note("not every mark was reachable and found: the figures cover fewer");
  return report.write(json) ? 0 : 1;
}
