// SPDX-License-Identifier: Apache-2.0
// Non-planar pipeline latency benchmark, composed in one process: depth frame (640x576) ->
// ICP pose/tracking -> rendered projector/image (1920x1080, textured BIM model), with the tag
// detector and tag pose on the 1280x720 camera alongside, on the executor with 2 threads.
// Frames of a smooth random path in front of the corner are rendered by the simulator
// beforehand (rendering is not measured) and published at a fixed rate, forwards then
// backwards so the motion stays continuous. Prints per-stage and end-to-end latency and the
// frames lost between components.
//
//   mpar_corner_pipeline_bench [--frames N] [--rate HZ] [--render-scale S] [--json FILE]
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include <mpar/bench/json_report.hpp>
#include <mpar/conversions/image.hpp>
#include <mpar/conversions/point_cloud.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/sensor_msgs/PointCloud2.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/node_common/sim_calibration_msgs.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>
#include <mpar/sim_rig/sim_rig.hpp>

using namespace mpar;
using namespace std::chrono_literals;

namespace {

struct Times {
  std::int64_t published = 0, tracked = 0, projected = 0;
  bool tracked_ok = false;
};

double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

std::shared_ptr<rt::Node> load(const std::string& plugin, const std::string& name, const std::string& params,
                               std::map<std::string, std::string> remaps = {},
                               std::vector<std::pair<std::string, std::string>> overrides = {}) {
  rt::NodeOptions o;
  o.name = name;
  o.namespace_ = "/bench";
  o.parameter_files = {params};
  o.parameter_overrides = std::move(overrides);
  o.parameter_overrides.emplace_back("use_sim_time", "false");  // real time: stamps are wall-clock
  o.remaps = std::move(remaps);
  return rt::make_component(plugin, o);
}

}  // namespace

int main(int argc, char** argv) {
  setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST", 0);
  const std::string json = bench::take_json_flag(argc, argv);
  std::size_t frames = 900;
  double rate = 15.0;
  std::string render_scale;  // "" = as params/sim_corner.yaml says
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc)
      frames = std::stoul(argv[++i]);
    else if (a == "--rate" && i + 1 < argc)
      rate = std::stod(argv[++i]);
    else if (a == "--render-scale" && i + 1 < argc)
      render_scale = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--frames N] [--rate HZ] [--render-scale S] [--json FILE]\n", argv[0]);
      return 2;
    }
  }
  const std::string share = rt::share_dir();
  const std::string params = share + "/params/sim_corner.yaml";

  // The corner rig on its smooth random path (the shipped file sweeps between fixed poses).
  std::ifstream in(share + "/params/sim_rig_corner.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string rig = text.str();
  rig.replace(rig.find("type: sweep"), 11, "type: random");
  const std::string rig_file = "/tmp/mpar_corner_bench_rig_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(rig_file) << rig;
  std::fprintf(stderr, "rendering 150 camera and depth frames...\n");
  auto sim = sim_rig::SimRig::from_files(share + "/params/scene_corner.yaml", rig_file);
  std::remove(rig_file.c_str());
  std::vector<cv::Mat> images, clouds;
  for (int k = 0; k < 150; ++k) {
    const auto f = sim->step(k / rate);
    images.push_back(f.image_bgr.clone());
    clouds.push_back(f.depth_points_xyz.clone());
  }
  const auto& given = sim->rig().given;

  rt::NodeOptions cam_options;
  cam_options.name = "bench_camera";
  cam_options.namespace_ = "/bench";
  auto camera = std::make_shared<rt::Node>(cam_options);
  auto image_pub = camera->create_publisher<sensor_msgs::msg::Image>("camera/image_raw", rt::QoS().keep_last(5));
  auto info_pub = camera->create_publisher<sensor_msgs::msg::CameraInfo>("camera/camera_info", rt::QoS().keep_last(5));
  auto cloud_pub =
      camera->create_publisher<sensor_msgs::msg::PointCloud2>("camera/depth/points", rt::QoS().keep_last(5));
  auto projector_info_pub =
      camera->create_publisher<sensor_msgs::msg::CameraInfo>("projector/camera_info", rt::QoS::transient_local());
  auto tf_static_pub = camera->create_publisher<tf2_msgs::msg::TFMessage>("tf_static", rt::QoS::transient_local());

  std::mutex m;
  std::condition_variable cv;
  std::map<std::int64_t, Times> times;
  std::size_t projected = 0, answered = 0;
  auto stamp_ns = [](const builtin_interfaces::msg::Time& t) { return rt::Time::from_msg(t).ns; };
  auto track_sub = camera->create_subscription<mpar_msgs::msg::TrackingStatus>(
      "pose/tracking", rt::QoS().keep_last(10), [&](const auto& t) {
        std::lock_guard<std::mutex> l(m);
        if (auto it = times.find(stamp_ns(t->header().stamp())); it != times.end()) {
          it->second.tracked = rt::steady_now_ns();
          it->second.tracked_ok = t->state() == mpar_msgs::msg::TrackingStatus_Constants::STATE_OK;
        }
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

  std::vector<std::shared_ptr<rt::Node>> nodes{
      camera, load("mpar::apriltag::AprilTagDetectorComponent", "apriltag_detector", params),
      load("mpar::planar_pose::PlanarPoseComponent", "planar_pose", params,
           {{"pose/tracking", "tag/pose/tracking"}, {"pose/camera", "tag/pose/camera"}, {"tf", "tag/tf"}}),
      load("mpar::icp::IcpTrackerComponent", "icp_tracker", params),
      load("mpar::projection_render::ProjectionRenderComponent", "projection_render", params, {},
           render_scale.empty()
               ? std::vector<std::pair<std::string, std::string>>{}
               : std::vector<std::pair<std::string, std::string>>{{"textured_render_scale", render_scale}})};
  rt::Executor executor(2);
  for (auto& n : nodes) executor.add_node(n);
  executor.start();
  tf_static_pub->publish(node_common::calibration_tf_static(given, "camera_optical_frame", "projector_optical_frame",
                                                            "depth_optical_frame"));
  projector_info_pub->publish(node_common::camera_info_msg(given.projector, "projector_optical_frame"));
  const auto cinfo = node_common::camera_info_msg(given.rgb_camera, "camera_optical_frame");

  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate));
  auto next = std::chrono::steady_clock::now();
  auto publish_frame = [&](std::size_t i, bool measured) {
    const std::size_t n = images.size();
    const std::size_t k = (i / n) % 2 == 0 ? i % n : n - 1 - i % n;  // forwards, then backwards
    const auto stamp = rt::Time{rt::system_now_ns()}.to_msg();
    auto info = std::make_unique<sensor_msgs::msg::CameraInfo>(cinfo);
    info->header().stamp(stamp);
    info_pub->publish(std::move(info));
    auto img = conv::to_image_msg(images[k], "bgr8");
    img->header().stamp(stamp);
    img->header().frame_id("camera_optical_frame");
    image_pub->publish(std::move(img));
    auto cloud = conv::to_cloud_msg(clouds[k]);
    cloud->header().stamp(stamp);
    cloud->header().frame_id("depth_optical_frame");
    if (measured) {
      std::lock_guard<std::mutex> l(m);
      times[rt::Time::from_msg(stamp).ns].published = rt::steady_now_ns();
    }
    cloud_pub->publish(std::move(cloud));
    next += period;
    std::this_thread::sleep_until(next);  // the depth camera's frame rate
  };
  // Warm-up as in the planar bench: until the chain answers (tracking initialised), plus 1 s.
  std::size_t warmup = 0, first_answer = 0;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  for (;;) {
    {
      std::lock_guard<std::mutex> l(m);
      if (answered > 0 && first_answer == 0) first_answer = warmup;
      if (first_answer > 0 && warmup >= first_answer + static_cast<std::size_t>(rate)) break;
    }
    if (std::chrono::steady_clock::now() > deadline) break;
    publish_frame(warmup++, false);
  }
  std::fprintf(stderr, "warm-up: %zu frames; publishing %zu frames at %.0f Hz...\n", warmup, frames, rate);
  for (std::size_t i = 0; i < frames; ++i) publish_frame(warmup + i, true);
  {
    // The last frames' answers (a frame the pipeline dropped never comes: bounded wait).
    std::unique_lock<std::mutex> l(m);
    cv.wait_for(l, 2s, [&] { return projected >= frames; });
  }
  executor.stop();

  std::vector<double> track, render, total;
  std::size_t ok = 0;
  for (const auto& [s, t] : times) {
    if (!t.published || !t.projected) continue;
    if (t.tracked) track.push_back((t.tracked - t.published) * 1e-6);
    if (t.tracked && t.projected > t.tracked) render.push_back((t.projected - t.tracked) * 1e-6);
    total.push_back((t.projected - t.published) * 1e-6);
    ok += t.tracked_ok ? 1 : 0;
  }
  std::printf(
      "corner pipeline, composed, 640x576 depth + 1280x720 camera -> 1920x1080 textured render, %zu frames at %.0f Hz, "
      "2 threads\n",
      frames, rate);
  std::printf("%-38s %10s %10s %10s\n", "stage (ms)", "median", "p99", "max");
  bench::JsonReport report(
      "mpar_corner_pipeline_bench",
      "corner pipeline latency, composed: depth frame -> ICP -> textured 1920x1080 render, with the tag "
      "detector and tag pose alongside, pre-rendered frames");
  report.setting("frames", frames);
  report.setting("rate_hz", rate);
  report.setting("textured_render_scale",
                 render_scale.empty() ? std::string("as params/sim_corner.yaml") : render_scale);
  report.setting("warmup_frames", warmup);
  report.setting("executor_threads", 2);
  auto& table = report.table("corner pipeline, composed", {"stage", "median ms", "p99 ms", "max ms", "n"});
  auto row = [&table](const char* name, const std::vector<double>& v) {
    const double max = v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end());
    std::printf("%-38s %10.2f %10.2f %10.2f\n", name, pct(v, 0.5), pct(v, 0.99), v.empty() ? 0.0 : max);
    table.row({name, v.empty() ? std::nan("") : pct(v, 0.5), v.empty() ? std::nan("") : pct(v, 0.99), max, v.size()});
  };
  row("depth frame -> pose/tracking (ICP)", track);
  row("pose/tracking -> projector/image", render);
  row("depth frame -> projector/image (total)", total);
  std::printf("frames published %zu, projector frames %zu, tracked ok %zu, lost between components %zu\n", frames,
              projected, ok, frames - projected);
  report.setting("projector_frames", projected);
  report.setting("tracked_ok", ok);
  report.target("total median", total.empty() ? std::nan("") : pct(total, 0.5), "<=", 50.0, "ms");
  return report.write(json) ? 0 : 1;
}
