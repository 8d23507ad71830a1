// SPDX-License-Identifier: Apache-2.0
#include "mpar/bag/msg_definitions.hpp"

#include <functional>
#include <map>
#include <set>
#include <sstream>

namespace mpar::bag {
namespace {

// Field order and types as in the ROS 2 packages (Humble..Rolling); comments dropped.
const std::map<std::string, std::string>& table() {
  static const std::map<std::string, std::string> t = {
      {"builtin_interfaces/msg/Time", "int32 sec\nuint32 nanosec\n"},
      {"std_msgs/msg/Header", "builtin_interfaces/Time stamp\nstring frame_id\n"},
      {"sensor_msgs/msg/Image",
       "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\n"
       "uint32 step\nuint8[] data\n"},
      {"sensor_msgs/msg/CompressedImage", "std_msgs/Header header\nstring format\nuint8[] data\n"},
      {"sensor_msgs/msg/RegionOfInterest",
       "uint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify\n"},
      {"sensor_msgs/msg/CameraInfo",
       "std_msgs/Header header\nuint32 height\nuint32 width\nstring distortion_model\nfloat64[] d\n"
       "float64[9] k\nfloat64[9] r\nfloat64[12] p\nuint32 binning_x\nuint32 binning_y\n"
       "RegionOfInterest roi\n"},
      {"sensor_msgs/msg/PointField",
       "uint8 INT8    = 1\nuint8 UINT8   = 2\nuint8 INT16   = 3\nuint8 UINT16  = 4\n"
       "uint8 INT32   = 5\nuint8 UINT32  = 6\nuint8 FLOAT32 = 7\nuint8 FLOAT64 = 8\n"
       "string name\nuint32 offset\nuint8 datatype\nuint32 count\n"},
      {"sensor_msgs/msg/PointCloud2",
       "std_msgs/Header header\nuint32 height\nuint32 width\nPointField[] fields\nbool is_bigendian\n"
       "uint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n"},
      {"geometry_msgs/msg/Point", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/msg/Quaternion", "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"},
      {"geometry_msgs/msg/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/msg/Pose", "Point position\nQuaternion orientation\n"},
      {"geometry_msgs/msg/PoseStamped", "std_msgs/Header header\nPose pose\n"},
      {"geometry_msgs/msg/PoseWithCovariance", "Pose pose\nfloat64[36] covariance\n"},
      {"geometry_msgs/msg/PoseWithCovarianceStamped", "std_msgs/Header header\nPoseWithCovariance pose\n"},
      {"geometry_msgs/msg/Twist", "Vector3 linear\nVector3 angular\n"},
      {"geometry_msgs/msg/TwistWithCovariance", "Twist twist\nfloat64[36] covariance\n"},
      {"geometry_msgs/msg/Transform", "Vector3 translation\nQuaternion rotation\n"},
      {"geometry_msgs/msg/TransformStamped", "std_msgs/Header header\nstring child_frame_id\nTransform transform\n"},
      {"nav_msgs/msg/Odometry",
       "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
       "geometry_msgs/TwistWithCovariance twist\n"},
      {"sensor_msgs/msg/Imu",
       "std_msgs/Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n"
       "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n"
       "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n"},
      {"tf2_msgs/msg/TFMessage", "geometry_msgs/TransformStamped[] transforms\n"},
      {"rosgraph_msgs/msg/Clock", "builtin_interfaces/Time clock\n"},
      {"diagnostic_msgs/msg/KeyValue", "string key\nstring value\n"},
      {"diagnostic_msgs/msg/DiagnosticStatus",
       "byte OK=0\nbyte WARN=1\nbyte ERROR=2\nbyte STALE=3\nbyte level\nstring name\nstring message\n"
       "string hardware_id\nKeyValue[] values\n"},
      {"diagnostic_msgs/msg/DiagnosticArray", "std_msgs/Header header\nDiagnosticStatus[] status\n"},
      {"apriltag_msgs/msg/Point", "float64 x\nfloat64 y\n"},
      {"apriltag_msgs/msg/AprilTagDetection",
       "string family\nint32 id\nint32 hamming\nfloat32 goodness\nfloat32 decision_margin\n"
       "Point centre\nPoint[4] corners\nfloat64[9] homography\n"},
      {"apriltag_msgs/msg/AprilTagDetectionArray", "std_msgs/Header header\nAprilTagDetection[] detections\n"},
      // MPAR's own messages (idl/mpar_msgs), in .msg form.
      {"mpar_msgs/msg/TrackingStatus",
       "uint8 STATE_OK=0\nuint8 STATE_DEGRADED=1\nuint8 STATE_LOST=2\n"
       "std_msgs/Header header\nuint8 state\nstring reason\nstring method\nuint32 features_used\n"
       "float64 reprojection_rms_px\nfloat64 processing_time_ms\ngeometry_msgs/Pose world_camera\n"
       "geometry_msgs/Pose world_projector\nfloat64[36] covariance\nfloat64 registration_rmse_m\n"},
      {"mpar_msgs/msg/ProjectionStatus",
       "std_msgs/Header header\nbool projecting\nstring reason\nfloat64 pose_age_s\nfloat64 render_time_ms\n"},
      {"mpar_msgs/msg/ProjectionError",
       "std_msgs/Header header\ngeometry_msgs/Point[] planned\ngeometry_msgs/Point[] landed\nfloat64[] error_m\n"
       "float64 median_m\nfloat64 p95_m\n"},
      {"mpar_msgs/msg/ProjectionCheck",
       "uint8 KIND_DOT=0\nuint8 KIND_TAG_CORNER=1\nuint8 MAPPING_HOMOGRAPHY=0\nuint8 MAPPING_RAY_CAST=1\n"
       "uint8 OUTCOME_OK=0\nuint8 OUTCOME_DEGRADED=1\nuint8 OUTCOME_INVALID_INPUT=2\nuint8 "
       "OUTCOME_INSUFFICIENT_DATA=3\n"
       "uint8 OUTCOME_NOT_INITIALISED=4\nuint8 OUTCOME_NOT_CONVERGED=5\nuint8 OUTCOME_DIVERGED=6\n"
       "uint8 OUTCOME_DEGENERATE=7\nuint8 OUTCOME_QUALITY_GATE=8\nuint8 OUTCOME_STALE=9\n"
       "uint8 OUTCOME_NOT_CALIBRATED=10\nuint8 OUTCOME_INTERNAL_ERROR=11\n"
       "std_msgs/Header header\nstring run\nuint32 check\nstring[] surface\nuint8[] mapping\nuint8[] kind\n"
       "uint32[] mark\ngeometry_msgs/Point[] planned\ngeometry_msgs/Point[] measured\nfloat64[] error_x_m\n"
       "float64[] error_y_m\nuint8[] outcome\nstring[] reason\nfloat64[] truth_error_x_m\nfloat64[] truth_error_y_m\n"
       "uint32 planned_marks\nuint32 measured_marks\nfloat64 median_m\nfloat64 rms_m\nfloat64 max_m\n"
       "float64 mean_x_m\nfloat64 mean_y_m\nfloat64 distance_m\nfloat64 angle_deg\n"},
      {"mpar_msgs/msg/ProjectorCorrection",
       "uint8 STATE_COLLECTING=0\nuint8 STATE_VERIFYING=1\nuint8 STATE_ACCEPTED=2\nuint8 STATE_ROLLED_BACK=3\n"
       "std_msgs/Header header\nuint8 state\nstring reason\nsensor_msgs/CameraInfo projector\n"
       "geometry_msgs/Transform camera_projector\nuint32 corrections_applied\nuint32 rollbacks\n"
       "uint32 window_checks\nfloat64 rms_before_m\nfloat64 rms_after_m\n"},
      {"mpar_msgs/msg/ProjectorFrameTiming",
       "uint8 SOURCE_NONE=0\nuint8 SOURCE_VISION=1\nuint8 SOURCE_ODOMETRY=2\n"
       "std_msgs/Header header\nbool content\nbuiltin_interfaces/Time photon_time\ngeometry_msgs/Pose world_projector\n"
       "uint8 source\nfloat64 prediction_horizon_s\nfloat64 position_sigma_m\nfloat64 pose_received_s\n"
       "float64 published_s\nfloat64 render_s\nfloat64 publish_to_photon_s\n"},
      {"mpar_msgs/msg/ProjectorShown",
       "std_msgs/Header header\nbuiltin_interfaces/Time shown_from\nbuiltin_interfaces/Time shown_until\n"
       "builtin_interfaces/Time published\nstring phase\nbuiltin_interfaces/Time[] sample_times\n"
       "geometry_msgs/Pose[] world_projector\nfloat64 fx_px\nfloat64 fy_px\n"},
  };
  return t;
}

const std::set<std::string>& primitives() {
  static const std::set<std::string> p = {"bool",   "byte",  "char",   "float32", "float64",
                                          "int8",   "uint8", "int16",  "uint16",  "int32",
                                          "uint32", "int64", "uint64", "string",  "wstring"};
  return p;
}

// "pkg/Type" or "pkg/msg/Type" -> "pkg/msg/Type"; "" if not of that form.
std::string canonical(const std::string& name) {
  const auto a = name.find('/');
  if (a == std::string::npos || a == 0) return {};
  const auto b = name.find('/', a + 1);
  if (b == std::string::npos) return name.substr(0, a) + "/msg/" + name.substr(a + 1);
  if (name.substr(a + 1, b - a - 1) != "msg" || name.find('/', b + 1) != std::string::npos) return {};
  return name;
}

// Field types the text refers to, as written ("pkg/Type"), in rosbag2's (sorted) order.
std::set<std::string> dependencies(const std::string& text, const std::string& package) {
  std::set<std::string> deps;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream ls(line);
    std::string type;
    std::string name;
    if (!(ls >> type >> name)) continue;
    type = type.substr(0, type.find('['));
    type = type.substr(0, type.find("<="));
    if (primitives().count(type) != 0u) continue;
    deps.insert(type.find('/') == std::string::npos ? package + "/" + type : type);
  }
  return deps;
}

}  // namespace

std::optional<std::string> msg_text(const std::string& type_name) {
  auto it = table().find(canonical(type_name));
  if (it == table().end()) return std::nullopt;
  return it->second;
}

std::vector<std::string> known_msg_types() {
  std::vector<std::string> v;
  for (const auto& [k, text] : table()) v.push_back(k);
  return v;
}

std::optional<std::string> full_schema_text(const std::string& type_name) {
  const std::string root = canonical(type_name);
  if (table().count(root) == 0u) return std::nullopt;
  std::set<std::string> seen;
  bool missing = false;
  std::function<std::string(const std::string&)> append = [&](const std::string& canon) {
    const std::string& text = table().at(canon);
    std::string out = text;
    const std::string package = canon.substr(0, canon.find('/'));
    for (const auto& dep : dependencies(text, package)) {
      const std::string dc = canonical(dep);
      if (table().count(dc) == 0u) {
        missing = true;
        continue;
      }
      if (!seen.insert(dc).second) continue;
      out += "\n" + std::string(80, '=') + "\nMSG: " + dep + "\n" + append(dc);
    }
    return out;
  };
  std::string result = append(root);
  if (missing) return std::nullopt;
  return result;
}

}  // namespace mpar::bag
