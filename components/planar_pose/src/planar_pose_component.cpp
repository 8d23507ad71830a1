// planar_pose component: tag detections -> T_world_camera and T_world_projector (paper eq. 2-5,
// or the refined method), on tf, a covariance pose topic and a tracking status with reasons.
#include <mutex>
#include <optional>

#include <mpar/conversions/geometry.hpp>
#include <mpar/msgs/apriltag_msgs/AprilTagDetectionArray.hpp>
#include <mpar/msgs/geometry_msgs/PoseWithCovarianceStamped.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/planar_pose/camera_info.hpp>
#include <mpar/planar_pose/camera_info_msg.hpp>
#include <mpar/planar_pose/pose_estimator.hpp>
#include <mpar/planar_pose/rig_extrinsics.hpp>
#include <mpar/planar_pose/tag_map.hpp>
#include <mpar/planar_pose/pose_outputs.hpp>
#include <mpar/runtime/component.hpp>

namespace mpar::planar_pose {

class PlanarPoseComponent : public rt::Node {
 public:
  explicit PlanarPoseComponent(const rt::NodeOptions& options) : rt::Node(options) {
    map_ = load_tag_map(rt::resolve_share_path(declare_parameter<std::string>("tag_map_file", "params/tag_map_wall.yaml")));
    const std::string extrinsics = declare_parameter<std::string>("extrinsics_file", "");
    camera_frame_ = declare_parameter<std::string>("camera_frame", "camera_optical_frame");
    projector_frame_ = declare_parameter<std::string>("projector_frame", "projector_optical_frame");
    settings_.method = declare_parameter<std::string>("method", settings_.method, rt::ParameterDescriptor::one_of({"refined", "homography"}));
    settings_.min_tags = declare_parameter<int>("min_tags", settings_.min_tags, rt::ParameterDescriptor::in_range(1, 1000));
    settings_.min_tags_ok = declare_parameter<int>("min_tags_ok", settings_.min_tags_ok, rt::ParameterDescriptor::in_range(1, 1000));
    settings_.max_rms_px = declare_parameter<double>("max_rms_px", settings_.max_rms_px, rt::ParameterDescriptor::in_range(0.0, 1000.0));
    settings_.warn_rms_px = declare_parameter<double>("warn_rms_px", settings_.warn_rms_px, rt::ParameterDescriptor::in_range(0.0, 1000.0));
    settings_.max_jump_m = declare_parameter<double>("max_jump_m", settings_.max_jump_m, rt::ParameterDescriptor::in_range(0.0, 100.0));
    settings_.max_jump_rad = declare_parameter<double>("max_jump_rad", settings_.max_jump_rad, rt::ParameterDescriptor::in_range(0.0, 7.0));
    settings_.jump_window_s = declare_parameter<double>("jump_window_s", settings_.jump_window_s, rt::ParameterDescriptor::in_range(0.0, 100.0));
    settings_.validate("node '" + fully_qualified_name() + "'");
    if (!extrinsics.empty()) {
      const RigExtrinsics e = load_rig_extrinsics(rt::resolve_share_path(extrinsics));
      T_camera_projector_ = e.T_parent_child;
    }

    outputs_.emplace(*this);
    info_sub_ = create_subscription<sensor_msgs::msg::CameraInfo>(
        "camera/camera_info", rt::QoS().keep_last(1), [this](const std::shared_ptr<const sensor_msgs::msg::CameraInfo>& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (estimator_) return;
          CameraInfo c = planar_pose::from_camera_info_msg(*m);
          c.validate("camera/camera_info");  // throws: logged and dropped at the callback boundary
          camera_ = c;
          try_start();
        });
    tf_static_sub_ = create_subscription<tf2_msgs::msg::TFMessage>(
        "tf_static", rt::QoS::transient_local().keep_last(10), [this](const std::shared_ptr<const tf2_msgs::msg::TFMessage>& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          for (const auto& t : m->transforms()) {
            if (t.header().frame_id() == camera_frame_ && t.child_frame_id() == projector_frame_ && !T_camera_projector_) {
              T_camera_projector_ = conv::from_transform_msg(t.transform());
              try_start();
            }
          }
        });
    detections_sub_ = create_subscription<apriltag_msgs::msg::AprilTagDetectionArray>(
        "tags/detections", rt::QoS().keep_last(10),
        [this](const std::shared_ptr<const apriltag_msgs::msg::AprilTagDetectionArray>& m) { on_detections(*m); });
  }

 private:
  void try_start() {
    if (estimator_ || !camera_ || !T_camera_projector_) return;
    estimator_.emplace(map_, *camera_, *T_camera_projector_, settings_);
    logger().info("tracking with %zu tags, method %s", map_.tags.size(), settings_.method.c_str());
  }

  void on_detections(const apriltag_msgs::msg::AprilTagDetectionArray& m) {
    const std::int64_t t0 = rt::steady_now_ns();
    std::lock_guard<std::mutex> lock(mutex_);
    auto status = std::make_unique<mpar_msgs::msg::TrackingStatus>();
    status->header().stamp(m.header().stamp());
    status->header().frame_id(map_.frame_id);
    if (!estimator_) {
      status->state(2);
      status->reason(!camera_ ? "waiting for camera/camera_info" : "waiting for the camera->projector calibration (tf_static)");
      outputs_->publish(std::move(status), false, camera_frame_);
      return;
    }
    std::vector<TagObservation> observations;
    for (const auto& d : m.detections()) {
      TagObservation o;
      o.id = d.id();
      o.family = d.family();
      for (std::size_t i = 0; i < 4; ++i) o.corners_px[i] = Eigen::Vector2d(d.corners()[i].x(), d.corners()[i].y());
      observations.push_back(o);
    }
    const PoseResult r = estimator_->estimate(observations, rt::Time::from_msg(m.header().stamp()).seconds());
    status->state(r.status == TrackingStatus::ok ? 0 : r.status == TrackingStatus::degraded ? 1 : 2);
    status->reason(r.reason);
    status->method(to_string(r.method));
    status->features_used(static_cast<std::uint32_t>(r.corners_used));
    status->reprojection_rms_px(r.rms_px);
    status->world_camera(conv::to_pose_msg(r.T_world_camera));
    status->world_projector(conv::to_pose_msg(r.T_world_projector));
    for (int i = 0; i < 36; ++i) status->covariance()[static_cast<std::size_t>(i)] = r.covariance(i / 6, i % 6);
    status->processing_time_ms(static_cast<double>(rt::steady_now_ns() - t0) * 1e-6);
    outputs_->publish(std::move(status), r.has_pose(), camera_frame_);
  }

  TagMap map_;
  PoseSettings settings_;
  std::string camera_frame_, projector_frame_;
  std::mutex mutex_;
  std::optional<CameraInfo> camera_;
  std::optional<Eigen::Isometry3d> T_camera_projector_;
  std::optional<PoseEstimator> estimator_;
  std::optional<PoseOutputs> outputs_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::CameraInfo>> info_sub_;
  std::shared_ptr<rt::Subscription<tf2_msgs::msg::TFMessage>> tf_static_sub_;
  std::shared_ptr<rt::Subscription<apriltag_msgs::msg::AprilTagDetectionArray>> detections_sub_;
};

}  // namespace mpar::planar_pose

MPAR_REGISTER_COMPONENT(mpar::planar_pose::PlanarPoseComponent)
