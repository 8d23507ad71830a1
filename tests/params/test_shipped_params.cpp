// SPDX-License-Identifier: Apache-2.0
// Every file shipped in params/ is loaded by the code that reads it, so code and files agree
// (unknown keys, wrong types and broken references fail here, not on a robot).
#include <gtest/gtest.h>

#include <dirent.h>
#include <sys/stat.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>
#include <opencv2/imgcodecs.hpp>

#include <mpar/bim_model/bim_model_file.hpp>
#include <mpar/planar_pose/camera_info.hpp>
#include <mpar/planar_pose/rig_extrinsics.hpp>
#include <mpar/planar_pose/tag_map.hpp>
#include <mpar/projection_planar/content.hpp>
#include <mpar/projection_planar/photon_timing.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/sim_rig/rig.hpp>
#include <mpar/sim_rig/scene.hpp>

using namespace mpar;

namespace {

const std::string kParams = MPAR_PARAMS_DIR;

std::vector<std::string> yaml_files(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      if (name.size() > 5 && name.substr(name.size() - 5) == ".yaml") out.push_back(name);
    }
    closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Node name in the parameter files -> component class.
const std::map<std::string, std::string> kNodes{
    {"sim_rig", "mpar::sim_rig::SimRigComponent"},
    {"apriltag_detector", "mpar::apriltag::AprilTagDetectorComponent"},
    {"planar_pose", "mpar::planar_pose::PlanarPoseComponent"},
    {"planar_pose_homography", "mpar::planar_pose::PlanarPoseComponent"},
    {"projection_planar", "mpar::projection_planar::ProjectionPlanarComponent"},
    {"projection_planar_vision", "mpar::projection_planar::ProjectionPlanarComponent"},
    {"projection_planar_off", "mpar::projection_planar::ProjectionPlanarComponent"},
    {"latency_calibration", "mpar::latency_calibration::LatencyCalibrationComponent"},
    {"projector_output", "mpar::projector_output::ProjectorOutputComponent"},
    {"projection_evaluator", "mpar::projection_evaluator::ProjectionEvaluatorComponent"},
    {"projection_evaluator_vision", "mpar::projection_evaluator::ProjectionEvaluatorComponent"},
    {"projection_evaluator_off", "mpar::projection_evaluator::ProjectionEvaluatorComponent"},
    {"camera_capture", "mpar::camera_capture::CameraCaptureComponent"},
    {"recorder", "mpar::bag::RecorderComponent"},
    {"icp_tracker", "mpar::icp::IcpTrackerComponent"},
    {"projection_render", "mpar::projection_render::ProjectionRenderComponent"},
    {"projection_render_off", "mpar::projection_render::ProjectionRenderComponent"},
    {"calibration", "mpar::calibration::CalibrationComponent"},
    {"projection_check", "mpar::projection_check::ProjectionCheckComponent"},
};

bool is_ros_parameter_file(const YAML::Node& root) {
  if (!root.IsMap()) return false;
  for (const auto& kv : root) {
    if (kv.second.IsMap() && kv.second["ros__parameters"]) return true;
  }
  return false;
}

}  // namespace

TEST(ShippedParams, EveryFileLoads) {
  setenv("MPAR_SHARE_DIR", MPAR_SHARE_DIR, 1);
  std::set<std::string> covered;
  for (const auto& name : yaml_files(kParams)) {
    const std::string path = kParams + "/" + name;
    SCOPED_TRACE(path);
    const YAML::Node root = YAML::LoadFile(path);
    if (is_ros_parameter_file(root)) {
      for (const auto& kv : root) {
        const std::string node = kv.first.as<std::string>();
        if (node == "/**") continue;
        auto plugin = kNodes.find(node);
        ASSERT_NE(plugin, kNodes.end()) << "no component known for node '" << node << "' in " << name;
        try {
          rt::load_component_library(plugin->second);
        } catch (const std::exception& e) {
          ADD_FAILURE() << e.what();
          continue;
        }
        rt::NodeOptions o;
        o.name = node;
        o.namespace_ = "/params_test";
        o.parameter_files = {path};
        // The window sink needs a display and the capture a device: the rest of their
        // parameters are still checked against the code.
        if (node == "projector_output") o.parameter_overrides = {{"sink", "null"}};
        if (node == "recorder")
          o.parameter_overrides = {{"output", "\"" + ::testing::TempDir() + "shipped_params.mcap\""}};
        if (node == "camera_capture") {
          // No camera here: one frame of the calibration's size stands in for the device.
          const auto info = planar_pose::load_camera_info(kParams + "/calibration/camera.yaml");
          const std::string dir = ::testing::TempDir() + "shipped_params_frames";
          mkdir(dir.c_str(), 0755);
          cv::imwrite(dir + "/frame_0000.png",
                      cv::Mat(info.height_px, info.width_px, CV_8UC3, cv::Scalar(128, 128, 128)));
          o.parameter_overrides = {{"source", "images"}, {"path", dir}};
        }
        try {
          auto component = rt::make_component(plugin->second, o);
          // A default lives in its settings struct only; a shipped file sets what differs.
          for (const auto& restated : component->overrides_equal_to_defaults()) {
            ADD_FAILURE() << "node '" << node << "': " << restated
                          << " restates the default: remove it from the file (the default is in the settings struct)";
          }
        } catch (const std::exception& e) {
          ADD_FAILURE() << name << ": node '" << node << "': " << e.what();
        }
      }
    } else if (name.rfind("scene_", 0) == 0) {
      EXPECT_NO_THROW(sim_rig::load_scene(path));
    } else if (name.rfind("sim_rig", 0) == 0) {
      EXPECT_NO_THROW(sim_rig::load_rig(path));
    } else if (name.rfind("tag_map_", 0) == 0) {
      EXPECT_NO_THROW(planar_pose::load_tag_map(path));
    } else if (name.rfind("content_", 0) == 0) {
      EXPECT_NO_THROW(projection_planar::load_content(path));
    } else if (name.rfind("latency_", 0) == 0) {
      EXPECT_NO_THROW(projection_planar::load_publish_to_photon_s(path));
    } else if (name.rfind("bim_", 0) == 0) {
      EXPECT_NO_THROW(bim::load_bim_model_file(path));
    } else {
      ADD_FAILURE() << "no loader is known for params/" << name << ": add it to this test";
    }
    covered.insert(name);
  }
  EXPECT_GE(covered.size(), 8u);
  // Overlays (params/overrides/) go on top of a base file and may set a value back to its
  // default, so they are built on their base, params/sim_motion.yaml (the only one today).
  for (const auto& name : yaml_files(kParams + "/overrides")) {
    const std::string path = kParams + "/overrides/" + name;
    SCOPED_TRACE(path);
    const YAML::Node root = YAML::LoadFile(path);
    ASSERT_TRUE(is_ros_parameter_file(root));
    for (const auto& kv : root) {
      const std::string node = kv.first.as<std::string>();
      if (node == "/**") continue;
      ASSERT_NE(kNodes.find(node), kNodes.end()) << "no component known for node '" << node << "' in " << name;
      rt::NodeOptions o;
      o.name = node;
      o.namespace_ = "/params_test";
      o.parameter_files = {kParams + "/sim_motion.yaml", path};
      if (node == "projector_output") o.parameter_overrides = {{"sink", "null"}};
      EXPECT_NO_THROW(rt::make_component(kNodes.at(node), o)) << name << ": node '" << node << "'";
    }
  }
  for (const auto& name : yaml_files(kParams + "/calibration")) {
    const std::string path = kParams + "/calibration/" + name;
    SCOPED_TRACE(path);
    if (name.find("extrinsics") != std::string::npos) {
      EXPECT_NO_THROW(planar_pose::load_rig_extrinsics(path));
    } else {
      EXPECT_NO_THROW(planar_pose::load_camera_info(path));
    }
  }
}

class SimulatedTagsAgreeWithTheTagMap : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(SimulatedTagsAgreeWithTheTagMap, CornerByCorner) {
  const auto scene = sim_rig::load_scene(kParams + "/" + GetParam().first);
  const auto map = planar_pose::load_tag_map(kParams + "/" + GetParam().second);
  const auto truth = sim_rig::tag_map(scene);
  ASSERT_EQ(truth.size(), map.tags.size());
  for (const auto& tag : map.tags) {
    ASSERT_TRUE(truth.count(tag.id)) << "tag " << tag.id;
    for (int c = 0; c < 4; ++c) {
      EXPECT_LT(
          (truth.at(tag.id)[static_cast<std::size_t>(c)] - tag.corners_world_m[static_cast<std::size_t>(c)]).norm(),
          1e-9)
          << "tag " << tag.id << " corner " << c;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(ShippedParams, SimulatedTagsAgreeWithTheTagMap,
                         ::testing::Values(std::make_pair("scene_planar_wall.yaml", "tag_map_wall.yaml"),
                                           std::make_pair("scene_corner.yaml", "tag_map_corner.yaml")));
