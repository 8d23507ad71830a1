// SPDX-License-Identifier: Apache-2.0
// Bad input to the running planar pipeline (detector, pose, projection composed in this
// process): a frame of the wrong encoding, a camera_info with zero focal length, and
// components given a tag map with duplicate ids or non-planar / self-intersecting content.
// Each gives a clear error and the pipeline keeps running.
#include <gtest/gtest.h>

#include <condition_variable>
#include <fstream>
#include <map>
#include <mutex>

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

const std::string kParams = MPAR_PARAMS_DIR;

std::shared_ptr<rt::Node> make(const std::string& plugin, const std::string& name,
                               std::vector<std::pair<std::string, std::string>> overrides = {}) {
  rt::NodeOptions o;
  o.name = name;
  o.namespace_ = "/bad_input";
  o.parameter_files = {kParams + "/sim_planar.yaml"};
  overrides.emplace_back("use_sim_time", "false");
  o.parameter_overrides = overrides;
  return rt::make_component(plugin, o);
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// What the test saw, keyed by stamp (seconds).
struct Seen {
  std::mutex m;
  std::condition_variable cv;
  std::map<std::int64_t, std::size_t> detections;  // stamp (ns) -> number of tags
  std::map<std::int64_t, int> tracking;            // stamp -> state
  std::map<std::int64_t, bool> projected;          // stamp -> frame has content (not all black)
  template <class F>
  bool wait(F done) {
    std::unique_lock<std::mutex> l(m);
    return cv.wait_for(l, 20s, done);
  }
};

}  // namespace

TEST(PipelineBadInput, ClearErrorsAndThePipelineKeepsRunning) {
  setenv("MPAR_SHARE_DIR", MPAR_SHARE_DIR, 1);
  auto sim = sim_rig::SimRig::from_files(kParams + "/scene_planar_wall.yaml", kParams + "/sim_rig_experiment3.yaml");
  const cv::Mat view = sim->step(2.7).image_bgr.clone();  // sweep pose 13: 1.0 m, head-on
  const auto& given = sim->rig().given;

  rt::NodeOptions o;
  o.name = "bad_input_probe";
  o.namespace_ = "/bad_input";
  auto probe = std::make_shared<rt::Node>(o);
  auto image_pub = probe->create_publisher<sensor_msgs::msg::Image>("camera/image_raw", rt::QoS().keep_last(5));
  auto info_pub = probe->create_publisher<sensor_msgs::msg::CameraInfo>("camera/camera_info", rt::QoS().keep_last(5));
  auto pinfo_pub =
      probe->create_publisher<sensor_msgs::msg::CameraInfo>("projector/camera_info", rt::QoS::transient_local());
  auto static_pub = probe->create_publisher<tf2_msgs::msg::TFMessage>("tf_static", rt::QoS::transient_local());
  Seen seen;
  auto det_sub = probe->create_subscription<apriltag_msgs::msg::AprilTagDetectionArray>(
      "tags/detections", rt::QoS().keep_last(10), [&](const auto& d) {
        std::lock_guard<std::mutex> l(seen.m);
        seen.detections[rt::Time::from_msg(d->header().stamp()).ns] = d->detections().size();
        seen.cv.notify_all();
      });
  auto track_sub = probe->create_subscription<mpar_msgs::msg::TrackingStatus>(
      "pose/tracking", rt::QoS().keep_last(10), [&](const auto& t) {
        std::lock_guard<std::mutex> l(seen.m);
        seen.tracking[rt::Time::from_msg(t->header().stamp()).ns] = t->state();
        seen.cv.notify_all();
      });
  auto proj_sub = probe->create_subscription<sensor_msgs::msg::Image>(
      "projector/image", rt::QoS().keep_last(10), [&](const auto& p) {
        const bool lit = cv::countNonZero(conv::to_mono8(*p)) > 0;
        std::lock_guard<std::mutex> l(seen.m);
        seen.projected[rt::Time::from_msg(p->header().stamp()).ns] = lit;
        seen.cv.notify_all();
      });

  std::vector<std::shared_ptr<rt::Node>> nodes{
      probe, make("mpar::apriltag::AprilTagDetectorComponent", "apriltag_detector"),
      make("mpar::planar_pose::PlanarPoseComponent", "planar_pose"),
      make("mpar::projection_planar::ProjectionPlanarComponent", "projection_planar")};
  rt::Executor executor(2);
  for (auto& n : nodes) executor.add_node(n);
  executor.start();

  const auto statics = node_common::calibration_tf_static(given, "camera_optical_frame", "projector_optical_frame",
                                                          "depth_optical_frame");
  static_pub->publish(statics);
  pinfo_pub->publish(node_common::camera_info_msg(given.projector, "projector_optical_frame"));
  auto camera_info = node_common::camera_info_msg(given.rgb_camera, "camera_optical_frame");
  // Frames are stamped now (the fail-safe checks their age); returns the stamp.
  auto publish_frame = [&](const std::string& encoding) {
    const rt::Time stamp{rt::system_now_ns()};
    auto img = conv::to_image_msg(view, "bgr8");
    img->encoding(encoding);
    img->header().stamp(stamp.to_msg());
    img->header().frame_id("camera_optical_frame");
    image_pub->publish(std::move(img));
    return stamp.ns;
  };

  // 1. A camera_info with zero focal length is refused: tracking reports why, nothing crashes.
  auto bad_info = camera_info;
  bad_info.k()[0] = 0.0;
  info_pub->publish(bad_info);
  const auto s1 = publish_frame("bgr8");
  ASSERT_TRUE(seen.wait([&] { return seen.tracking.count(s1) > 0; }));
  EXPECT_EQ(seen.tracking[s1], mpar_msgs::msg::TrackingStatus_Constants::STATE_LOST)
      << "a pose from a camera with zero focal length";
  EXPECT_EQ(seen.detections[s1], 14u);

  // 2. A frame of an encoding the detector does not take is dropped; the next frame is fine.
  info_pub->publish(camera_info);
  const auto s2 = publish_frame("yuv422");
  const auto s3 = publish_frame("bgr8");
  ASSERT_TRUE(seen.wait([&] { return seen.projected.count(s3) > 0; }));
  EXPECT_EQ(seen.detections.count(s2), 0u) << "the yuv422 frame produced detections";
  EXPECT_EQ(seen.tracking[s3], mpar_msgs::msg::TrackingStatus_Constants::STATE_OK)
      << "tracking did not recover with a valid camera_info";
  EXPECT_TRUE(seen.projected[s3]) << "no content projected for a good frame";

  // 3. Components given broken files fail at construction with the file and the rule named.
  const std::string dup = write("dup_tags.yaml", R"(tag_map:
  name: dup
  family: tag36h11
  frame_id: world
  tags:
    - {id: 0, size_m: 0.10, position_m: [0.0, 0.0, 0.0], orientation_xyzw: [0.0, 0.0, 0.0, 1.0]}
    - {id: 0, size_m: 0.10, position_m: [0.2, 0.0, 0.0], orientation_xyzw: [0.0, 0.0, 0.0, 1.0]}
)");
  try {
    make("mpar::planar_pose::PlanarPoseComponent", "planar_pose_dup", {{"tag_map_file", dup}});
    ADD_FAILURE() << "duplicate tag ids accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(dup), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("duplicate"), std::string::npos) << e.what();
  }
  const std::string item = R"(    - name: bad
      pattern: {type: checkerboard, width_px: 100, height_px: 100, cell_px: 10}
      corners_world_m: CORNERS
)";
  for (const auto& [name, corners] : std::vector<std::pair<std::string, std::string>>{
           {"non_planar", "[[0.0, 0.2, 0.0], [0.2, 0.2, 0.05], [0.2, 0.4, 0.0], [0.0, 0.4, 0.0]]"},
           {"bow_tie", "[[0.0, 0.2, 0.0], [0.2, 0.4, 0.0], [0.2, 0.2, 0.0], [0.0, 0.4, 0.0]]"}}) {
    std::string text = "content:\n  frame_id: world\n  items:\n" + item;
    text.replace(text.find("CORNERS"), 7, corners);
    const std::string file = write("content_" + name + ".yaml", text);
    try {
      make("mpar::projection_planar::ProjectionPlanarComponent", "projection_" + name, {{"content_file", file}});
      ADD_FAILURE() << name << " content accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad"), std::string::npos) << e.what();
    }
  }

  // 4. ... and the pipeline that was running still runs.
  const auto s4 = publish_frame("bgr8");
  ASSERT_TRUE(seen.wait([&] { return seen.projected.count(s4) > 0; }));
  EXPECT_EQ(seen.tracking[s4], mpar_msgs::msg::TrackingStatus_Constants::STATE_OK);
  EXPECT_TRUE(seen.projected[s4]);
  executor.stop();
}
