// SPDX-License-Identifier: Apache-2.0
// Detection time on a 1280x720 frame with the 14-tag wall poster, as the camera sees it at ~1.2 m,
// and full-frame against windowed detection on a moving sequence of it (same run, same frames).
// Usage: bench_apriltag_detector [--json FILE]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include <opencv2/imgproc.hpp>

#include <mpar/bench/json_report.hpp>
#include <mpar/testing/synthetic_tag.hpp>

#include "mpar/apriltag_detector/detector.hpp"
#include "mpar/apriltag_detector/tag_predictor.hpp"

namespace {

cv::Mat poster_frame(cv::Point2d shift = {}) {
  using mpar::apriltag::testing::SyntheticTag;
  std::vector<SyntheticTag> tags;
  for (int id = 0; id < 14; ++id) {
    const double cx = 190.0 + 150.0 * (id % 7) + shift.x, cy = 300.0 + 130.0 * (id / 7) + shift.y, h = 42.0;
    const std::array<cv::Point2d, 4> quad{cv::Point2d(cx - h, cy + h), cv::Point2d(cx + h, cy + h * 0.97),
                                          cv::Point2d(cx + h, cy - h * 0.97), cv::Point2d(cx - h, cy - h)};
    SyntheticTag tag;
    tag.id = id;
    tag.H_px_cells = mpar::apriltag::testing::homography_for_corners(tag.family, quad);
    tags.push_back(tag);
  }
  cv::Mat image = mpar::apriltag::testing::render_tags({1280, 720}, tags, 2);
  cv::Mat noise(image.size(), CV_16SC1), wide;
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::NORMAL, 0, 3);
  image.convertTo(wide, CV_16SC1);
  wide += noise;
  wide.convertTo(image, CV_8UC1);
  return image;
}

double pct(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v.empty() ? std::nan("")
                   : v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  const std::string json = mpar::bench::take_json_flag(argc, argv);
  if (argc > 1) {
    std::fprintf(stderr, "usage: %s [--json FILE]\n", argv[0]);
    return 2;
  }
  mpar::bench::JsonReport report(
      "bench_apriltag_detector",
      "AprilTag detection of the 14-tag poster on a 1280x720 frame (grey noise sigma 3), fixed decimation");
  auto& table =
      report.table("detect 1280x720, 14 tags", {"case", "runs", "median ms", "p95 ms", "max ms", "tags found"});
  const cv::Mat frame = poster_frame();
  std::printf("%-36s %10s %10s %10s %6s\n", "case (1280x720, 14 tags)", "median ms", "p95 ms", "max ms", "tags");
  for (double decimate : {2.0, 1.0}) {
    for (int threads : {1, 2}) {
      mpar::apriltag::DetectorSettings s;
      s.quad_decimate = decimate;
      s.adaptive_decimation = false;  // a fixed factor per row
      s.nthreads = threads;
      mpar::apriltag::Detector detector(s);
      std::vector<double> ms;
      std::size_t found = 0;
      const int runs = decimate > 1.5 ? 100 : 20;
      for (int i = 0; i < runs; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        const auto r = detector.detect(frame, "mono8");
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        found = r.detections.size();
      }
      std::sort(ms.begin(), ms.end());
      char name[64];
      std::snprintf(name, sizeof name, "detect decimate=%.0f threads=%d", decimate, threads);
      std::printf("%-36s %10.2f %10.2f %10.2f %6zu\n", name, ms[ms.size() / 2], ms[ms.size() * 95 / 100], ms.back(),
                  found);
      table.row({name, runs, ms[ms.size() / 2], ms[ms.size() * 95 / 100], ms.back(), found});
    }
  }
  // A moving rig: the poster slides laterally at 8-16 px per frame (0.5 m/s at 1.2 m is about
  // 14 px at 30 Hz) and drifts up and down; each frame is detected whole and, by a second
  // detector fed by TagPredictor, in windows.
  std::vector<cv::Mat> sequence;
  std::vector<double> stamps_s;
  cv::Point2d shift(-120.0, 0.0);
  for (int i = 0; i < 90; ++i) {
    shift += cv::Point2d(12.0 + 4.0 * std::sin(i * 0.2), 3.0 * std::cos(i * 0.15));
    if (shift.x > 120.0) shift.x -= 240.0;  // jumps back: a fallback every ~20 frames
    sequence.push_back(poster_frame(shift));
    stamps_s.push_back(i / 30.0);
  }
  auto& moving = report.table("full frame vs windowed, moving 1280x720 poster (90 frames, 14 tags)",
                              {"settings", "mode", "median ms", "p95 ms", "max ms", "full frames", "windowed frames",
                               "fallback frames", "max corner diff px", "tags found (min)"});
  std::printf("\n%-22s %-9s %10s %10s %10s %5s %5s %5s %10s\n", "moving poster", "mode", "median ms", "p95 ms",
              "max ms", "full", "win", "fall", "diff px");
  for (const bool sim : {true, false}) {
    mpar::apriltag::DetectorSettings s;
    if (sim) {  // params/sim_planar.yaml
      s.quad_decimate = 2.0;
      s.adaptive_decimation = false;
      s.quad_sigma_px = 0.8;
      s.min_white_black_diff = 5;
    }
    const char* settings_name = sim ? "sim_planar.yaml" : "defaults";
    mpar::apriltag::DetectorSettings full_settings = s;
    full_settings.window.enabled = false;
    mpar::apriltag::Detector full(full_settings), windowed(s);
    mpar::apriltag::TagPredictor predictor;
    std::vector<double> full_ms, windowed_ms;
    std::map<mpar::apriltag::DetectMode, int> modes;
    double worst_px = 0.0;
    std::size_t min_found = 99;
    for (int pass = 0; pass < 2; ++pass) {  // the first pass warms caches and is not counted
      for (std::size_t i = 0; i < sequence.size(); ++i) {
        auto t0 = std::chrono::steady_clock::now();
        const auto f = full.detect(sequence[i], "mono8");
        const double f_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        t0 = std::chrono::steady_clock::now();
        const auto w = windowed.detect(sequence[i], "mono8", predictor.predict(stamps_s[i] + pass * 10.0, s.window));
        predictor.observe(stamps_s[i] + pass * 10.0, w.detections);
        const double w_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        if (pass == 0) continue;
        full_ms.push_back(f_ms);
        windowed_ms.push_back(w_ms);
        ++modes[w.mode];
        min_found = std::min(min_found, w.detections.size());
        for (const auto& d : w.detections) {
          for (const auto& e : f.detections) {
            if (e.id != d.id) continue;
            for (int k = 0; k < 4; ++k) worst_px = std::max(worst_px, cv::norm(d.corners_px[k] - e.corners_px[k]));
          }
        }
      }
    }
    using mpar::apriltag::DetectMode;
    for (const bool is_windowed : {false, true}) {
      const auto& v = is_windowed ? windowed_ms : full_ms;
      const int n_full = is_windowed ? modes[DetectMode::full] : static_cast<int>(v.size());
      const int n_win = is_windowed ? modes[DetectMode::windowed] : 0;
      const int n_fall = is_windowed ? modes[DetectMode::fallback] : 0;
      std::printf("%-22s %-9s %10.2f %10.2f %10.2f %5d %5d %5d %10.4f\n", settings_name,
                  is_windowed ? "windowed" : "full", pct(v, 0.5), pct(v, 0.95), pct(v, 1.0), n_full, n_win, n_fall,
                  is_windowed ? worst_px : 0.0);
      moving.row({settings_name, is_windowed ? "windowed" : "full", pct(v, 0.5), pct(v, 0.95), pct(v, 1.0), n_full,
                  n_win, n_fall, is_windowed ? worst_px : 0.0, is_windowed ? min_found : std::size_t{14}});
    }
  }
  return report.write(json) ? 0 : 1;
}
