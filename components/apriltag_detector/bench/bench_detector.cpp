// SPDX-License-Identifier: Apache-2.0
// Detection time on a 1280x720 frame with the 14-tag wall poster, as the camera sees it at ~1.2 m.
// Usage: bench_apriltag_detector [--json FILE]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <opencv2/imgproc.hpp>

#include <mpar/bench/json_report.hpp>
#include <mpar/testing/synthetic_tag.hpp>

#include "mpar/apriltag_detector/detector.hpp"

namespace {

cv::Mat poster_frame() {
  using mpar::apriltag::testing::SyntheticTag;
  std::vector<SyntheticTag> tags;
  for (int id = 0; id < 14; ++id) {
    const double cx = 190.0 + 150.0 * (id % 7), cy = 300.0 + 130.0 * (id / 7), h = 42.0;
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
  return report.write(json) ? 0 : 1;
}
