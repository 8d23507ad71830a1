// SPDX-License-Identifier: Apache-2.0
// The camera_capture component composed in-process: a listener node receives what it publishes.
// Also checks that params/robot_planar.yaml and bringup/robot_planar.launch.yaml agree with the code.
#include <gtest/gtest.h>

#include <mpar_test/inbox.hpp>

#include <stdlib.h>

#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <set>

#include <yaml-cpp/yaml.h>

#include <mpar/camera_capture/capture_settings.hpp>
#include <mpar/conversions/image.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/planar_pose/camera_info.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>

#include "launch/launch_file.hpp"
#include "test_support.hpp"

using namespace mpar;
using namespace std::chrono_literals;
using camera_capture::test::frame_index;
using camera_capture::test::TempDir;
using camera_capture::test::write_numbered_png;
using camera_capture::test::write_text;

namespace {

constexpr const char* kClass = "mpar::camera_capture::CameraCaptureComponent";

// Relative parameter paths (params/...) resolve against the share directory: the source tree
// has the same layout. Set before any test (and any thread) runs.
const bool kShareDirSet = [] { return setenv("MPAR_SHARE_DIR", MPAR_SOURCE_DIR, 1) == 0; }();

template <class T>
using Inbox = mpar_test::Inbox<T>;

rt::NodeOptions capture_options(const std::string& ns, std::vector<std::pair<std::string, std::string>> overrides) {
  rt::NodeOptions o;
  o.name = "camera_capture";
  o.namespace_ = ns;
  o.parameter_overrides = std::move(overrides);
  return o;
}

std::shared_ptr<rt::Node> make_capture(const rt::NodeOptions& o) { return rt::make_component(kClass, o); }

// A directory of `n` numbered w x h PNGs plus a matching camera_info YAML.
struct Recording {
  TempDir dir;
  std::string images;
  std::string camera_yaml;
  Recording(int n, int w, int h, int info_w = 0, int info_h = 0) {
    images = dir.file("frames");
    std::filesystem::create_directory(images);
    for (int i = 0; i < n; ++i) write_numbered_png(images + "/frame_" + std::to_string(100 + i) + ".png", i, w, h);
    camera_yaml = dir.file("camera.yaml");
    write_text(camera_yaml, camera_capture::test::camera_info_yaml(info_w ? info_w : w, info_h ? info_h : h));
  }
};

// Expects construction to throw with every one of `parts` in the message.
void expect_construction_error(const rt::NodeOptions& o, const std::vector<std::string>& parts) {
  try {
    make_capture(o);
    ADD_FAILURE() << "construction succeeded";
  } catch (const std::exception& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " lacks " << p;
  }
}

}  // namespace

TEST(CameraCaptureNode, PublishesEveryFrameWithItsCalibration) {
  ASSERT_TRUE(kShareDirSet);
  constexpr int kFrames = 6, kW = 64, kH = 48;
  Recording rec(kFrames, kW, kH);
  rt::NodeOptions lo;
  lo.name = "listener";
  lo.namespace_ = "/cc_frames";
  auto listener = std::make_shared<rt::Node>(lo);
  Inbox<sensor_msgs::msg::Image> images;
  Inbox<sensor_msgs::msg::CameraInfo> infos;
  // Reliable and deep enough for the whole sequence: this test counts frames, it must not lose any.
  auto image_sub = listener->create_subscription<sensor_msgs::msg::Image>("camera/image_raw", rt::QoS().keep_last(50),
                                                                          [&](const auto& m) { images.push(m); });
  auto info_sub = listener->create_subscription<sensor_msgs::msg::CameraInfo>(
      "camera/camera_info", rt::QoS().keep_last(50), [&](const auto& m) { infos.push(m); });
  rt::Executor executor(2);
  executor.add_node(listener);
  executor.start();

  // Subscriptions exist before the component starts capturing, so no frame goes unseen.
  auto capture = make_capture(capture_options(
      "/cc_frames",
      {{"source", "images"}, {"path", rec.images}, {"camera_info_file", rec.camera_yaml}, {"rate_hz", "200.0"}}));
  executor.add_node(capture);
  ASSERT_TRUE(images.wait_for(kFrames, 20s)) << images.snapshot().size() << " images";
  ASSERT_TRUE(infos.wait_for(kFrames, 20s)) << infos.snapshot().size() << " camera_infos";
  executor.stop();
  capture.reset();  // joins the capture thread

  const auto got = images.snapshot();
  const auto got_info = infos.snapshot();
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kFrames)) << "the sequence does not loop";
  std::set<std::pair<std::int32_t, std::uint32_t>> image_stamps, info_stamps;
  for (int i = 0; i < kFrames; ++i) {
    const auto& m = *got[static_cast<std::size_t>(i)];
    EXPECT_EQ(m.width(), static_cast<std::uint32_t>(kW));
    EXPECT_EQ(m.height(), static_cast<std::uint32_t>(kH));
    EXPECT_EQ(m.encoding(), "bgr8");
    EXPECT_EQ(m.step(), static_cast<std::uint32_t>(kW * 3));
    EXPECT_EQ(m.header().frame_id(), "camera_optical_frame");
    EXPECT_EQ(frame_index(conv::view(m)), i) << "frames out of order";
    EXPECT_GT(m.header().stamp().sec() + m.header().stamp().nanosec(), 0u) << "stamp not set";
    image_stamps.insert({m.header().stamp().sec(), m.header().stamp().nanosec()});
    if (i > 0) {
      const auto& p = got[static_cast<std::size_t>(i - 1)]->header().stamp();
      EXPECT_LT(std::make_pair(p.sec(), p.nanosec()),
                std::make_pair(m.header().stamp().sec(), m.header().stamp().nanosec()));
    }
  }
  for (const auto& i : got_info) info_stamps.insert({i->header().stamp().sec(), i->header().stamp().nanosec()});
  EXPECT_EQ(image_stamps, info_stamps) << "every image has a camera_info of the same stamp";

  const planar_pose::CameraInfo yaml = planar_pose::load_camera_info(rec.camera_yaml);
  for (const auto& info : got_info) {
    EXPECT_EQ(info->width(), static_cast<std::uint32_t>(yaml.width_px));
    EXPECT_EQ(info->height(), static_cast<std::uint32_t>(yaml.height_px));
    EXPECT_EQ(info->header().frame_id(), "camera_optical_frame");
    EXPECT_EQ(info->distortion_model(), yaml.distortion_model);
    EXPECT_EQ(info->d(), yaml.D);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_DOUBLE_EQ(info->k()[static_cast<std::size_t>(r * 3 + c)], yaml.K(r, c));
        EXPECT_DOUBLE_EQ(info->r()[static_cast<std::size_t>(r * 3 + c)], yaml.R(r, c));
      }
      for (int c = 0; c < 4; ++c) EXPECT_DOUBLE_EQ(info->p()[static_cast<std::size_t>(r * 4 + c)], yaml.P(r, c));
    }
  }
}

TEST(CameraCaptureNode, LoopsAndPublishesMono8WithItsFrameId) {
  constexpr int kW = 40, kH = 30;
  Recording rec(2, kW, kH);
  rt::NodeOptions lo;
  lo.name = "listener";
  lo.namespace_ = "/cc_loop";
  auto listener = std::make_shared<rt::Node>(lo);
  Inbox<sensor_msgs::msg::Image> images;
  // What the detector asks for: best effort, keep last 5.
  auto sub = listener->create_subscription<sensor_msgs::msg::Image>("camera/image_raw", rt::QoS::sensor_data(),
                                                                    [&](const auto& m) { images.push(m); });
  rt::Executor executor(2);
  executor.add_node(listener);
  executor.start();
  auto capture = make_capture(capture_options("/cc_loop", {{"source", "images"},
                                                           {"path", rec.images},
                                                           {"camera_info_file", rec.camera_yaml},
                                                           {"rate_hz", "500.0"},
                                                           {"loop", "true"},
                                                           {"encoding", "mono8"},
                                                           {"frame_id", "cam0_optical"}}));
  constexpr std::size_t kWanted = 8;  // four passes over a two-frame sequence
  ASSERT_TRUE(images.wait_for(kWanted, 20s)) << images.snapshot().size() << " images";
  executor.stop();
  capture.reset();
  for (const auto& m : images.snapshot()) {
    EXPECT_EQ(m->encoding(), "mono8");
    EXPECT_EQ(m->step(), static_cast<std::uint32_t>(kW));
    EXPECT_EQ(m->data().size(), static_cast<std::size_t>(kW * kH));
    EXPECT_EQ(m->header().frame_id(), "cam0_optical");
  }
}

namespace {

// Mean period in ms between the stamps of images [first, last] (stamps are taken right after
// each read, on the node's schedule).
double mean_period_ms(const std::vector<std::shared_ptr<const sensor_msgs::msg::Image>>& images, std::size_t first,
                      std::size_t last) {
  const auto ns = [](const sensor_msgs::msg::Image& m) {
    return static_cast<double>(m.header().stamp().sec()) * 1e9 + static_cast<double>(m.header().stamp().nanosec());
  };
  return (ns(*images[last]) - ns(*images[first])) * 1e-6 / static_cast<double>(last - first);
}

}  // namespace

TEST(CameraCaptureNode, LivePlaybackRateChangesThePeriodAndRestartOnlySettingsAreRefused) {
  Recording rec(3, 32, 24);
  rt::NodeOptions lo;
  lo.name = "listener";
  lo.namespace_ = "/cc_live_rate";
  auto listener = std::make_shared<rt::Node>(lo);
  Inbox<sensor_msgs::msg::Image> images;
  auto sub = listener->create_subscription<sensor_msgs::msg::Image>("camera/image_raw", rt::QoS().keep_last(100),
                                                                    [&](const auto& m) { images.push(m); });
  rt::Executor executor(2);
  executor.add_node(listener);
  executor.start();
  auto capture = make_capture(capture_options("/cc_live_rate", {{"source", "images"},
                                                                {"path", rec.images},
                                                                {"camera_info_file", rec.camera_yaml},
                                                                {"rate_hz", "20.0"},
                                                                {"loop", "true"}}));
  constexpr std::size_t kBefore = 10;
  ASSERT_TRUE(images.wait_for(kBefore, 20s)) << images.size() << " images";
  // Restart-only settings are refused while it runs and stay as they were.
  const auto refused = capture->try_set_parameter("encoding", std::string("mono8"));
  EXPECT_FALSE(refused.successful);
  EXPECT_EQ(capture->get_parameter<std::string>("encoding"), "bgr8");
  const auto r = capture->try_set_parameter("rate_hz", 50.0);
  ASSERT_TRUE(r.successful) << r.reason;
  const std::size_t changed_at = images.size();
  constexpr std::size_t kAfter = 16;
  ASSERT_TRUE(images.wait_for(changed_at + kAfter, 20s)) << images.size() << " images";
  executor.stop();
  capture.reset();
  const auto got = images.snapshot();
  // The first frame may come on the old schedule; the next ones skip the one in flight.
  const double before_ms = mean_period_ms(got, 1, kBefore - 1);
  const double after_ms = mean_period_ms(got, changed_at + 2, changed_at + kAfter - 1);
  std::printf("capture period at 20 Hz: %.2f ms, after a live change to 50 Hz: %.2f ms\n", before_ms, after_ms);
  // Measured 49.88..49.99 / 20.00..20.01 ms over 3 runs (the schedule is absolute, so only the
  // end frames' lateness moves the mean); 1 ms allows one end frame ~8 ms late on a loaded machine.
  EXPECT_NEAR(before_ms, 50.0, 1.0);
  EXPECT_NEAR(after_ms, 20.0, 1.0);
  for (const auto& m : got) EXPECT_EQ(m->encoding(), "bgr8");
}

TEST(CameraCaptureNode, ConstructionErrorsNameTheCause) {
  Recording rec(2, 64, 48, 80, 60);
  const std::string ns = "/cc_errors";
  // Image size against calibration: both sizes and the calibration file are named.
  expect_construction_error(
      capture_options(ns, {{"source", "images"}, {"path", rec.images}, {"camera_info_file", rec.camera_yaml}}),
      {"64x48", "80x60", rec.camera_yaml});
  const std::string missing = rec.dir.file("nothing_here");
  expect_construction_error(
      capture_options(ns, {{"source", "images"}, {"path", missing}, {"camera_info_file", rec.camera_yaml}}),
      {missing, "does not exist"});
  const std::string empty = rec.dir.file("empty");
  std::filesystem::create_directory(empty);
  expect_construction_error(
      capture_options(ns, {{"source", "images"}, {"path", empty}, {"camera_info_file", rec.camera_yaml}}),
      {empty, "no PNG or JPG"});
  expect_construction_error(
      capture_options(ns, {{"source", "v4l2"}, {"device", "/dev/video99"}, {"camera_info_file", rec.camera_yaml}}),
      {"V4L2 device '/dev/video99'"});
  // An explicit V4L2 resolution is checked against the calibration before the device is opened.
  expect_construction_error(capture_options(ns, {{"source", "v4l2"},
                                                 {"device", "/dev/video99"},
                                                 {"width_px", "640"},
                                                 {"height_px", "480"},
                                                 {"camera_info_file", rec.camera_yaml}}),
                            {"640x480", "80x60"});
  const std::string no_yaml = rec.dir.file("missing.yaml");
  expect_construction_error(
      capture_options(ns, {{"source", "images"}, {"path", rec.images}, {"camera_info_file", no_yaml}}), {no_yaml});
  expect_construction_error(capture_options(ns, {{"source", "images"}, {"path", rec.images}}), {"camera_info_file"});
  expect_construction_error(capture_options(ns, {{"source", "usb"}, {"camera_info_file", rec.camera_yaml}}),
                            {"source", "usb"});
  // A key the node does not declare (a typo of rate_hz) fails finalize_parameters().
  Recording good(2, 32, 24);
  expect_construction_error(
      capture_options(
          ns, {{"source", "images"}, {"path", good.images}, {"camera_info_file", good.camera_yaml}, {"rate", "5.0"}}),
      {"'rate'"});
}

TEST(RobotPlanarParams, CameraCaptureAcceptsTheHardwareParameterFile) {
  // camera.yaml is 1280x720; the V4L2 source is swapped for an image sequence of that size.
  Recording rec(2, 1280, 720);
  rt::NodeOptions o = capture_options("/robot1", {{"source", "images"}, {"path", rec.images}, {"rate_hz", "1000.0"}});
  o.parameter_files = {std::string(MPAR_PARAMS_DIR) + "/robot_planar.yaml"};
  std::shared_ptr<rt::Node> node;
  ASSERT_NO_THROW(node = make_capture(o));  // make_capture also rejects keys the node does not declare
  EXPECT_EQ(node->get_parameter<std::string>("camera_info_file"), "params/calibration/camera.yaml");
  EXPECT_EQ(node->get_parameter<std::string>("frame_id"), "camera_optical_frame");

  // The hardware file captures from the camera: it leaves source at its default, v4l2.
  const YAML::Node file = YAML::LoadFile(std::string(MPAR_PARAMS_DIR) + "/robot_planar.yaml");
  const YAML::Node source = file["camera_capture"]["ros__parameters"]["source"];
  EXPECT_EQ(source ? source.as<std::string>() : camera_capture::CaptureSettings{}.source, "v4l2");
}

TEST(RobotPlanarParams, LaunchFileComposesTheHardwarePipelineFromThatFile) {
  const YAML::Node launch = YAML::LoadFile(std::string(MPAR_SOURCE_DIR) + "/bringup/robot_planar.launch.yaml");
  const YAML::Node params = YAML::LoadFile(std::string(MPAR_PARAMS_DIR) + "/robot_planar.yaml");
  std::map<std::string, std::string> plugin_of;
  bool params_arg = false;
  for (const auto& entry : launch["launch"]) {
    if (entry["arg"] && entry["arg"]["name"].as<std::string>() == "params") {
      params_arg = entry["arg"]["default"].as<std::string>().find("params/robot_planar.yaml") != std::string::npos;
    }
    if (!entry["node_container"]) continue;
    for (const auto& c : entry["node_container"]["composable_node"])
      plugin_of[c["name"].as<std::string>()] = c["plugin"].as<std::string>();
  }
  EXPECT_TRUE(params_arg) << "the params argument defaults to params/robot_planar.yaml";
  const std::map<std::string, std::string> expected = {
      {"camera_capture", "mpar::camera_capture::CameraCaptureComponent"},
      {"apriltag_detector", "mpar::apriltag::AprilTagDetectorComponent"},
      {"planar_pose", "mpar::planar_pose::PlanarPoseComponent"},
      {"projection_planar", "mpar::projection_planar::ProjectionPlanarComponent"},
      {"projection_check", "mpar::projection_check::ProjectionCheckComponent"},
      {"projector_output", "mpar::projector_output::ProjectorOutputComponent"}};
  EXPECT_EQ(plugin_of, expected);
  for (const auto& [name, plugin] : expected) EXPECT_TRUE(params[name]["ros__parameters"]) << name << " has no section";
  EXPECT_EQ(params["projector_output"]["ros__parameters"]["sink"].as<std::string>(), "window");
  // Every calibration file the hardware pipeline names exists and is a valid camera_info where it is one.
  for (const auto& [node, key] :
       std::vector<std::pair<std::string, std::string>>{{"camera_capture", "camera_info_file"},
                                                        {"projection_planar", "projector_info_file"},
                                                        {"planar_pose", "extrinsics_file"},
                                                        {"planar_pose", "tag_map_file"},
                                                        {"projection_planar", "content_file"},
                                                        {"projection_check", "projector_info_file"},
                                                        {"projection_check", "extrinsics_file"}}) {
    // A key the file leaves out takes the node's default (checked by that component's tests).
    const YAML::Node value = params[node]["ros__parameters"][key];
    if (!value) continue;
    const std::string rel = value.as<std::string>();
    EXPECT_TRUE(std::filesystem::exists(std::string(MPAR_SOURCE_DIR) + "/" + rel))
        << node << "." << key << " = " << rel;
  }
  EXPECT_NO_THROW(planar_pose::load_camera_info(
      std::string(MPAR_SOURCE_DIR) + "/" +
      params["projection_planar"]["ros__parameters"]["projector_info_file"].as<std::string>()));
}

TEST(RobotPlanarParams, LauncherReadsTheLaunchFile) {
  TempDir scratch;
  launch::LaunchEnvironment env;
  env.bin_dir = scratch.file("bin");
  env.share_dir = MPAR_SOURCE_DIR;
  env.scratch_dir = scratch.path();
  const launch::LaunchPlan plan = launch::load_launch_file(
      std::string(MPAR_SOURCE_DIR) + "/bringup/robot_planar.launch.yaml", {{"device", "/dev/video4"}}, env);
  ASSERT_EQ(plan.processes.size(), 1u) << "one container";
  const std::string& spec = plan.processes[0].spec_content;
  for (const char* plugin :
       {"mpar::camera_capture::CameraCaptureComponent", "mpar::apriltag::AprilTagDetectorComponent",
        "mpar::planar_pose::PlanarPoseComponent", "mpar::projection_planar::ProjectionPlanarComponent",
        "mpar::projector_output::ProjectorOutputComponent"}) {
    EXPECT_NE(spec.find(plugin), std::string::npos) << plugin << " missing from\n" << spec;
  }
  EXPECT_NE(spec.find("/dev/video4"), std::string::npos) << "device:= reaches camera_capture\n" << spec;
  EXPECT_NE(spec.find(std::string(MPAR_SOURCE_DIR) + "/params/robot_planar.yaml"), std::string::npos) << spec;
}
