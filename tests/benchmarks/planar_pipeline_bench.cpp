// SPDX-License-Identifier: Apache-2.0
// Planar pipeline latency benchmark, composed in one process (zero-copy): camera message ->
// tags/detections -> pose/tracking -> projector/image, 1280x720 camera, 1920x1080 projector, on
// the executor with 2 threads. Camera frames are rendered by the simulator beforehand (so
// rendering is not measured) and published at a fixed rate. Prints per-stage and end-to-end
// latency and the frames lost between components.
//
//   mpar_planar_pipeline_bench [--frames N] [--rate HZ] [--processes] [--json FILE]
//
// --processes runs detector, pose and projection one process each (mpar_launch with
// planar_pipeline_multiprocess.launch.yaml) instead of composed in this process.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <thread>

#include <mpar/bench/json_report.hpp>
#include <mpar/conversions/geometry.hpp>
#include <mpar/conversions/image.hpp>
#include <mpar/msgs/apriltag_msgs/AprilTagDetectionArray.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/node_common/sim_calibration_msgs.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>
#include <mpar/sim_rig/sim_rig.hpp>

using namespace mpar;
using namespace std::chrono_literals;

namespace {

struct Times {
  std::size_t index = 0;
  std::int64_t published = 0, detected = 0, tracked = 0, projected = 0;
};

double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

std::shared_ptr<rt::Node> load(const std::string& plugin, const std::string& name, const std::string& params) {
  rt::NodeOptions o;
  o.name = name;
  o.namespace_ = "/bench";
  o.parameter_files = {params};
  o.parameter_overrides = {{"use_sim_time", "false"}};  // real time: stamps are wall-clock
  return rt::make_component(plugin, o);
}

}  // namespace

int main(int argc, char** argv) {
  // Loopback benchmarks: unless told otherwise, discovery stays on loopback and shared memory.
  setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST", 0);
  const std::string json = bench::take_json_flag(argc, argv);
  std::size_t frames = 3000;
  double rate = 30.0;
  bool processes = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc)
      frames = std::stoul(argv[++i]);
    else if (a == "--rate" && i + 1 < argc)
      rate = std::stod(argv[++i]);
    else if (a == "--processes")
      processes = true;
    else {
      std::fprintf(stderr, "usage: %s [--frames N] [--rate HZ] [--processes] [--json FILE]\n", argv[0]);
      return 2;
    }
  }
  const std::string share = rt::share_dir();
  const std::string params = share + "/params/sim_planar.yaml";

  // Camera frames of the experiment-3 sweep, rendered up front with the projector dark.
  std::fprintf(stderr, "rendering 54 camera frames...\n");
  auto sim =
      sim_rig::SimRig::from_files(share + "/params/scene_planar_wall.yaml", share + "/params/sim_rig_experiment3.yaml");
  std::vector<cv::Mat> images;
  for (int k = 0; k < 54; ++k) images.push_back(sim->step(0.2 * k + 0.1).image_bgr.clone());
  const auto& given = sim->rig().given;

  rt::NodeOptions cam_options;
  cam_options.name = "bench_camera";
  cam_options.namespace_ = "/bench";
  auto camera = std::make_shared<rt::Node>(cam_options);
  auto image_pub = camera->create_publisher<sensor_msgs::msg::Image>("camera/image_raw", rt::QoS().keep_last(5));
  auto info_pub = camera->create_publisher<sensor_msgs::msg::CameraInfo>("camera/camera_info", rt::QoS().keep_last(5));
  auto projector_info_pub =
      camera->create_publisher<sensor_msgs::msg::CameraInfo>("projector/camera_info", rt::QoS::transient_local());
  auto tf_static_pub = camera->create_publisher<tf2_msgs::msg::TFMessage>("tf_static", rt::QoS::transient_local());

  std::mutex m;
  std::condition_variable cv;
  std::map<std::int64_t, Times> times;
  std::size_t projected = 0;
  std::size_t answered = 0;  // projector frames of any stamp, warm-up included
  auto stamp_ns = [](const builtin_interfaces::msg::Time& t) { return rt::Time::from_msg(t).ns; };
  auto det_sub = camera->create_subscription<apriltag_msgs::msg::AprilTagDetectionArray>(
      "tags/detections", rt::QoS().keep_last(10), [&](const auto& d) {
        std::lock_guard<std::mutex> l(m);
        if (auto it = times.find(stamp_ns(d->header().stamp())); it != times.end())
          it->second.detected = rt::steady_now_ns();
      });
  auto track_sub = camera->create_subscription<mpar_msgs::msg::TrackingStatus>(
      "pose/tracking", rt::QoS().keep_last(10), [&](const auto& t) {
        std::lock_guard<std::mutex> l(m);
        if (auto it = times.find(stamp_ns(t->header().stamp())); it != times.end())
          it->second.tracked = rt::steady_now_ns();
      });
  auto proj_sub = camera->create_subscription<sensor_msgs::msg::Image>(
      "projector/image", rt::QoS().keep_last(10), [&](const auto& p) {
        std::lock_guard<std::mutex> l(m);
        ++answered;
        auto it = times.find(stamp_ns(p->header().stamp()));
        if (it != times.end() && it->second.projected == 0) {
          it->second.projected = rt::steady_now_ns();
          ++projected;
        }
        cv.notify_all();
      });

  // The pipeline, loaded by class name like a container does, or in processes of its own.
  std::vector<std::shared_ptr<rt::Node>> nodes{camera};
  pid_t launcher = -1;
  if (processes) {
    const std::string exe = rt::executable_dir() + "/mpar_launch";
    const std::string file = std::string(MPAR_BENCH_DIR) + "/planar_pipeline_multiprocess.launch.yaml";
    launcher = fork();
    if (launcher == 0) {
      execl(exe.c_str(), exe.c_str(), file.c_str(), nullptr);
      _exit(127);
    }
  } else {
    for (const auto& [plugin, name] : std::vector<std::pair<std::string, std::string>>{
             {"mpar::apriltag::AprilTagDetectorComponent", "apriltag_detector"},
             {"mpar::planar_pose::PlanarPoseComponent", "planar_pose"},
             {"mpar::projection_planar::ProjectionPlanarComponent", "projection_planar"}}) {
      nodes.push_back(load(plugin, name, params));
    }
  }
  rt::Executor executor(2);
  for (auto& n : nodes) executor.add_node(n);
  executor.start();

  const auto statics = node_common::calibration_tf_static(given, "camera_optical_frame", "projector_optical_frame",
                                                          "depth_optical_frame");
  tf_static_pub->publish(statics);
  projector_info_pub->publish(node_common::camera_info_msg(given.projector, "projector_optical_frame"));
  const auto cinfo = node_common::camera_info_msg(given.rgb_camera, "camera_optical_frame");

  if (processes) {
    // Every process discovered: the detector reads our images, and the projector frames come.
    if (!image_pub->wait_for_subscriptions(1, 30s) || !proj_sub->wait_for_publishers(1, 30s) ||
        !track_sub->wait_for_publishers(1, 30s)) {
      std::fprintf(stderr, "pipeline processes were not discovered\n");
    }
  }
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate));
  auto next = std::chrono::steady_clock::now();
  auto publish_frame = [&](std::size_t i, bool measured) {
    const auto stamp = rt::Time{rt::system_now_ns()}.to_msg();
    auto info = std::make_unique<sensor_msgs::msg::CameraInfo>(cinfo);
    info->header().stamp(stamp);
    info_pub->publish(std::move(info));
    auto img = conv::to_image_msg(images[(i / 6) % images.size()], "bgr8");
    img->header().stamp(stamp);
    img->header().frame_id("camera_optical_frame");
    if (measured) {
      std::lock_guard<std::mutex> l(m);
      auto& t = times[rt::Time::from_msg(stamp).ns];
      t.index = i;
      t.published = rt::steady_now_ns();
    }
    image_pub->publish(std::move(img));
    next += period;
    std::this_thread::sleep_until(next);  // the camera's frame rate
  };

  // Warm-up: a component's subscriptions match its peers' publishers some time after the process
  // starts (and after the transient-local calibration arrives), so the measured run begins once
  // the whole chain has answered one frame, plus one second for the fail-safe's start-up dark
  // frames to pass. The warm-up frames are reported, not measured.
  std::size_t warmup = 0, first_answer = 0;
  const auto warmup_deadline = std::chrono::steady_clock::now() + 30s;
  for (;;) {
    {
      std::lock_guard<std::mutex> l(m);
      if (answered > 0 && first_answer == 0) first_answer = warmup;
      if (first_answer > 0 && warmup >= first_answer + static_cast<std::size_t>(rate)) break;
    }
    if (std::chrono::steady_clock::now() > warmup_deadline) {
      std::fprintf(stderr, "the pipeline answered no frame within 30 s of warm-up\n");
      break;
    }
    publish_frame(warmup++, false);
  }
  std::fprintf(stderr,
               "warm-up: the pipeline answered after %zu frame(s), %zu warm-up frames in all; publishing %zu frames at "
               "%.0f Hz...\n",
               first_answer, warmup, frames, rate);
  for (std::size_t i = 0; i < frames; ++i) publish_frame(i, true);
  {
    std::unique_lock<std::mutex> l(m);
    cv.wait_for(l, 2s, [&] { return projected >= frames; });
  }
  executor.stop();
  if (launcher > 0) {
    kill(launcher, SIGINT);
    waitpid(launcher, nullptr, 0);
  }

  std::vector<double> detect, pose, warp, total;
  for (const auto& [s, t] : times) {
    if (!t.published || !t.projected) continue;
    if (t.detected) detect.push_back((t.detected - t.published) * 1e-6);
    if (t.detected && t.tracked) pose.push_back((t.tracked - t.detected) * 1e-6);
    if (t.tracked) warp.push_back((t.projected - t.tracked) * 1e-6);
    total.push_back((t.projected - t.published) * 1e-6);
  }
  std::printf("planar pipeline, %s, 1280x720 camera -> 1920x1080 projector, %zu frames at %.0f Hz, 2 threads\n",
              processes ? "one process per component" : "composed", frames, rate);
  std::printf("%-34s %10s %10s %10s\n", "stage (ms)", "median", "p99", "max");
  bench::JsonReport report(
      "mpar_planar_pipeline_bench",
      std::string("planar pipeline latency, ") + (processes ? "one process per component" : "composed") +
          ": camera message -> projector frame, 1280x720 -> 1920x1080, pre-rendered camera frames");
  report.setting("variant", processes ? "processes" : "composed");
  report.setting("frames", frames);
  report.setting("rate_hz", rate);
  report.setting("warmup_frames", warmup);
  report.setting("executor_threads", 2);
  auto& table = report.table(processes ? "planar pipeline, one process per component" : "planar pipeline, composed",
                             {"stage", "median ms", "p99 ms", "max ms", "n"});
  auto row = [&table](const char* name, const std::vector<double>& v) {
    const double max = v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end());
    std::printf("%-34s %10.2f %10.2f %10.2f\n", name, pct(v, 0.5), pct(v, 0.99), v.empty() ? 0.0 : max);
    table.row({name, v.empty() ? std::nan("") : pct(v, 0.5), v.empty() ? std::nan("") : pct(v, 0.99), max, v.size()});
  };
  row("camera -> tags/detections", detect);
  row("detections -> pose/tracking", pose);
  row("pose/tracking -> projector/image", warp);
  row("camera -> projector/image (total)", total);
  std::printf("frames published %zu, projector frames %zu, lost between components %zu\n", frames, projected,
              frames - projected);
  report.setting("projector_frames", projected);
  report.target("total median", total.empty() ? std::nan("") : pct(total, 0.5), "<=", 15.0, "ms");
  report.target("total p99", total.empty() ? std::nan("") : pct(total, 0.99), "<=", 30.0, "ms");
  report.target("frames lost between components", static_cast<double>(frames - projected), "==", 0.0, "frames");
  // Where each lost frame stopped, so a loss can be told from a start-up race.
  for (const auto& [s, t] : times) {
    if (!t.published || t.projected) continue;
    const char* stage = !t.detected ? "camera -> detector" : !t.tracked ? "detector -> pose" : "pose -> projection";
    std::printf("  lost frame %zu at %s\n", t.index, stage);
    report.note("lost frame " + std::to_string(t.index) + " at " + stage);
  }
  return report.write(json) ? 0 : 1;
}
