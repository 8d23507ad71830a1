// SPDX-License-Identifier: Apache-2.0
// Planar pipeline latency benchmark, composed in one process (zero-copy): camera message ->
// tags/detections -> pose/tracking -> projector/image, 1280x720 camera, 1920x1080 projector, on
// the executor with 2 threads. Camera frames are rendered by the simulator beforehand (so
// rendering is not measured) and published at a fixed rate. Prints per-stage and end-to-end
// latency and the frames lost between components.
//
//   mpar_planar_pipeline_bench [--frames N] [--rate HZ] [--processes] [--window both|on|off] [--json FILE]
//
// --processes runs detector, pose and projection one process each (mpar_launch with
// planar_pipeline_multiprocess.launch.yaml) instead of composed in this process.
// --window (composed only): the detector's windowed detection (window.enabled) on, off, or both
// one after the other in this run (the default), each with its own nodes under its own
// namespace, so both are measured on the same machine state and reported side by side.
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

std::shared_ptr<rt::Node> load(const std::string& plugin, const std::string& name, const std::string& ns,
                               const std::string& params, const std::string& window_enabled) {
  rt::NodeOptions o;
  o.name = name;
  o.namespace_ = ns;
  o.parameter_files = {params};
  o.parameter_overrides = {{"use_sim_time", "false"}};  // real time: stamps are wall-clock
  if (plugin == "mpar::apriltag::AprilTagDetectorComponent" && !window_enabled.empty())
    o.parameter_overrides.emplace_back("window.enabled", window_enabled);
  return rt::make_component(plugin, o);
}

struct RunResult {
  std::vector<double> detect_ms, pose_ms, warp_ms, total_ms;
  std::size_t projected = 0, warmup = 0;
  std::vector<std::string> lost;  // "lost frame i at stage"
};

}  // namespace

int main(int argc, char** argv) {
  // Loopback benchmarks: unless told otherwise, discovery stays on loopback and shared memory.
  setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST", 0);
  const std::string json = bench::take_json_flag(argc, argv);
  std::size_t frames = 3000;
  double rate = 30.0;
  bool processes = false;
  std::string window = "both";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc)
      frames = std::stoul(argv[++i]);
    else if (a == "--rate" && i + 1 < argc)
      rate = std::stod(argv[++i]);
    else if (a == "--processes")
      processes = true;
    else if (a == "--window" && i + 1 < argc)
      window = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--frames N] [--rate HZ] [--processes] [--window both|on|off] [--json FILE]\n",
                   argv[0]);
      return 2;
    }
  }
  if (window != "both" && window != "on" && window != "off") {
    std::fprintf(stderr, "--window: both, on or off\n");
    return 2;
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

  // One measured run: the camera node and the pipeline under `ns`, window.enabled set to
  // `window_enabled` ("" = the parameter file's value).
  auto run = [&](const std::string& ns, const std::string& window_enabled) {
    RunResult r;
    rt::NodeOptions cam_options;
    cam_options.name = "bench_camera";
    cam_options.namespace_ = ns;
    auto camera = std::make_shared<rt::Node>(cam_options);
    auto image_pub = camera->create_publisher<sensor_msgs::msg::Image>("camera/image_raw", rt::QoS().keep_last(5));
    auto info_pub =
        camera->create_publisher<sensor_msgs::msg::CameraInfo>("camera/camera_info", rt::QoS().keep_last(5));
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
        nodes.push_back(load(plugin, name, ns, params, window_enabled));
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
    std::fprintf(
        stderr,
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

    for (const auto& [s, t] : times) {
      if (!t.published || !t.projected) continue;
      if (t.detected) r.detect_ms.push_back((t.detected - t.published) * 1e-6);
      if (t.detected && t.tracked) r.pose_ms.push_back((t.tracked - t.detected) * 1e-6);
      if (t.tracked) r.warp_ms.push_back((t.projected - t.tracked) * 1e-6);
      r.total_ms.push_back((t.projected - t.published) * 1e-6);
    }
    // Where each lost frame stopped, so a loss can be told from a start-up race.
    for (const auto& [s, t] : times) {
      if (!t.published || t.projected) continue;
      const char* stage = !t.detected ? "camera -> detector" : !t.tracked ? "detector -> pose" : "pose -> projection";
      r.lost.push_back("lost frame " + std::to_string(t.index) + " at " + stage);
    }
    r.projected = projected;
    r.warmup = warmup;
    return r;
  };

  // Composed: windowed detection off and on, one after the other (each its own nodes and
  // namespace); with processes, the launch file's parameters.
  std::vector<std::pair<std::string, std::string>> variants;  // label, window.enabled
  if (processes)
    variants = {{"", ""}};
  else if (window == "both")
    variants = {{"full frame", "false"}, {"windowed", "true"}};
  else
    variants = {{window == "on" ? "windowed" : "full frame", window == "on" ? "true" : "false"}};

  bench::JsonReport report(
      "mpar_planar_pipeline_bench",
      std::string("planar pipeline latency, ") + (processes ? "one process per component" : "composed") +
          ": camera message -> projector frame, 1280x720 -> 1920x1080, pre-rendered camera frames" +
          (processes ? "" : "; detection on the full frame and in windows around the predicted tags"));
  report.setting("variant", processes ? "processes" : "composed");
  report.setting("frames", frames);
  report.setting("rate_hz", rate);
  report.setting("executor_threads", 2);
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const auto& [label, enabled] = variants[v];
    const RunResult r = run(v == 0 ? "/bench" : "/bench_" + std::to_string(v), enabled);
    const std::string title =
        std::string(processes ? "planar pipeline, one process per component" : "planar pipeline, composed") +
        (label.empty() ? "" : ", detection " + label);
    std::printf("%s, 1280x720 camera -> 1920x1080 projector, %zu frames at %.0f Hz, 2 threads\n", title.c_str(), frames,
                rate);
    std::printf("%-34s %10s %10s %10s\n", "stage (ms)", "median", "p99", "max");
    auto& table = report.table(title, {"stage", "median ms", "p99 ms", "max ms", "n"});
    auto row = [&table](const char* name, const std::vector<double>& x) {
      const double max = x.empty() ? std::nan("") : *std::max_element(x.begin(), x.end());
      std::printf("%-34s %10.2f %10.2f %10.2f\n", name, pct(x, 0.5), pct(x, 0.99), x.empty() ? 0.0 : max);
      table.row({name, x.empty() ? std::nan("") : pct(x, 0.5), x.empty() ? std::nan("") : pct(x, 0.99), max, x.size()});
    };
    row("camera -> tags/detections", r.detect_ms);
    row("detections -> pose/tracking", r.pose_ms);
    row("pose/tracking -> projector/image", r.warp_ms);
    row("camera -> projector/image (total)", r.total_ms);
    std::printf("frames published %zu, projector frames %zu, lost between components %zu\n", frames, r.projected,
                frames - r.projected);
    const std::string key = label.empty() ? "" : label == "windowed" ? "_windowed" : "_full";
    report.setting("projector_frames" + key, r.projected);
    report.setting("warmup_frames" + key, r.warmup);
    const std::string suffix = label.empty() ? "" : " (" + label + ")";
    const double total_median = r.total_ms.empty() ? std::nan("") : pct(r.total_ms, 0.5);
    report.target("total median" + suffix, total_median, "<=", 15.0, "ms");
    if (label == "windowed") report.target("total median" + suffix + ", issue 15", total_median, "<=", 5.0, "ms");
    report.target("total p99" + suffix, r.total_ms.empty() ? std::nan("") : pct(r.total_ms, 0.99), "<=", 30.0, "ms");
    report.target("frames lost between components" + suffix, static_cast<double>(frames - r.projected), "==", 0.0,
                  "frames");
    for (const auto& lost : r.lost) {
      std::printf("  %s\n", lost.c_str());
      report.note(lost + suffix);
    }
  }
  return report.write(json) ? 0 : 1;
}
