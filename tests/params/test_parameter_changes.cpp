// SPDX-License-Identifier: Apache-2.0
// Run-time parameter changes on the shipped components: a parameter marked live in its settings'
// table takes the new value (and the component applies it), any other is refused as read-only
// with the reason, and a value outside the rule is refused and leaves the old one.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <opencv2/imgcodecs.hpp>

#include <mpar/planar_pose/camera_info.hpp>

#include <mpar/runtime/component.hpp>

using namespace mpar;

namespace {

struct ChangeCase {
  const char* component;                                       ///< class name
  std::vector<std::pair<std::string, std::string>> overrides;  ///< to build it without hardware
  const char* read_only_name;
  rt::ParameterValue read_only_value;
  const char* live_name;
  rt::ParameterValue live_value;
  rt::ParameterValue out_of_rule_value;
};

std::string print(const ChangeCase& c) { return c.component; }

// tests/data (the recorded bags), next to this file's folder.
std::string bag_test_data_dir() {
  const std::string file = __FILE__;
  return file.substr(0, file.rfind('/')) + "/../data";
}

// No camera here: a folder with one frame of the shipped calibration's size stands in for the
// device (written by FrameFolder before any test runs).
std::string camera_frames_dir() { return ::testing::TempDir() + "parameter_changes_frames"; }
const std::string kCameraInfo = std::string(MPAR_PARAMS_DIR) + "/calibration/camera.yaml";

class FrameFolder : public ::testing::Environment {
 public:
  void SetUp() override {
    const auto info = planar_pose::load_camera_info(kCameraInfo);
    mkdir(camera_frames_dir().c_str(), 0755);
    ASSERT_TRUE(cv::imwrite(camera_frames_dir() + "/frame_0000.png",
                            cv::Mat(info.height_px, info.width_px, CV_8UC3, cv::Scalar(128, 128, 128))));
  }
};
const auto* const kFrameFolder = ::testing::AddGlobalTestEnvironment(new FrameFolder);

class ParameterChanges : public ::testing::TestWithParam<ChangeCase> {};

TEST_P(ParameterChanges, LiveTakesEffectReadOnlyAndOutOfRuleAreRefused) {
  const ChangeCase& c = GetParam();
  rt::load_component_library(c.component);
  rt::NodeOptions o;
  o.name = "changes";
  o.namespace_ = "/parameter_changes_test";
  o.parameter_overrides = c.overrides;
  auto node = rt::make_component(c.component, o);

  const rt::ParameterValue before = node->get_parameter_value(c.read_only_name);
  auto r = node->try_set_parameter(c.read_only_name, c.read_only_value);
  EXPECT_FALSE(r.successful);
  EXPECT_NE(r.reason.find(std::string("parameter '") + c.read_only_name + "' is read-only"), std::string::npos)
      << r.reason;
  EXPECT_EQ(node->get_parameter_value(c.read_only_name), before);

  r = node->try_set_parameter(c.live_name, c.live_value);
  EXPECT_TRUE(r.successful) << r.reason;
  EXPECT_EQ(node->get_parameter_value(c.live_name), c.live_value);

  r = node->try_set_parameter(c.live_name, c.out_of_rule_value);
  EXPECT_FALSE(r.successful);
  EXPECT_NE(r.reason.find(c.live_name), std::string::npos) << r.reason;
  EXPECT_EQ(node->get_parameter_value(c.live_name), c.live_value);

  r = node->try_set_parameter("no_such_parameter", 1.0);
  EXPECT_FALSE(r.successful);
  EXPECT_NE(r.reason.find("is not declared"), std::string::npos) << r.reason;
}

INSTANTIATE_TEST_SUITE_P(Components, ParameterChanges,
                         ::testing::Values(ChangeCase{"mpar::apriltag::AprilTagDetectorComponent",
                                                      {},
                                                      "family",
                                                      std::string("tag25h9"),
                                                      "min_decision_margin",
                                                      12.5,
                                                      -1.0},
                                           ChangeCase{"mpar::sim_rig::SimRigComponent",
                                                      {{"publish_depth", "false"}},
                                                      "scene_file",
                                                      std::string("params/scene_corner.yaml"),
                                                      "rate_hz",
                                                      10.0,
                                                      0.0},
                                           ChangeCase{"mpar::camera_capture::CameraCaptureComponent",
                                                      {{"source", "images"},
                                                       {"path", "\"" + camera_frames_dir() + "\""},
                                                       {"camera_info_file", "\"" + kCameraInfo + "\""}},
                                                      "encoding",
                                                      std::string("mono8"),
                                                      "rate_hz",
                                                      50.0,
                                                      -1.0},
                                           ChangeCase{"mpar::projector_output::ProjectorOutputComponent",
                                                      {{"sink", "null"}},
                                                      "sink",
                                                      std::string("file"),
                                                      "file_every_n",
                                                      std::int64_t{3},
                                                      std::int64_t{0}},
                                           ChangeCase{"mpar::projection_evaluator::ProjectionEvaluatorComponent",
                                                      {},
                                                      "frames",
                                                      std::int64_t{5},
                                                      "status_period_s",
                                                      0.5,
                                                      -1.0},
                                           ChangeCase{
                                               "mpar::bag::RecorderComponent",
                                               {{"output", "\"" + ::testing::TempDir() + "parameter_changes.mcap\""},
                                                {"topics", "[parameter_changes_nothing]"}},
                                               "compression",
                                               std::string("lz4"),
                                               "max_messages",
                                               std::int64_t{1000},
                                               std::int64_t{-1}},
                                           ChangeCase{"mpar::bag::PlayerComponent",
                                                      {{"bag", "\"" + bag_test_data_dir() + "/planar_wall.mcap\""},
                                                       {"topics", "[/mpar/tf]"},
                                                       {"shutdown_when_done", "false"}},
                                                      "start_offset_s",
                                                      1.0,
                                                      "rate",
                                                      2.0,
                                                      0.0},
                                           ChangeCase{"mpar::icp::IcpTrackerComponent",
                                                      {},
                                                      "tracking.method",
                                                      std::string("gicp"),
                                                      "tracking.max_rmse_m",
                                                      0.02,
                                                      -1.0},
                                           ChangeCase{"mpar::planar_pose::PlanarPoseComponent",
                                                      {},
                                                      "method",
                                                      std::string("homography"),
                                                      "warn_rms_px",
                                                      2.0,
                                                      -1.0},
                                           ChangeCase{"mpar::projection_planar::ProjectionPlanarComponent",
                                                      {},
                                                      "content_file",
                                                      std::string("params/content_planar.yaml"),
                                                      "max_pose_age_s",
                                                      0.3,
                                                      0.0},
                                           ChangeCase{"mpar::projection_render::ProjectionRenderComponent",
                                                      {},
                                                      "mode",
                                                      std::string("line_pattern"),
                                                      "line_thickness_px",
                                                      std::int64_t{5},
                                                      std::int64_t{0}}),
                         [](const auto& info) {
                           std::string n = print(info.param);
                           std::string out;
                           for (char ch : n) out += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
                           return out;
                         });

}  // namespace
