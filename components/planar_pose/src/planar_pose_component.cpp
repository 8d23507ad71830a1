// SPDX-License-Identifier: Apache-2.0
// planar_pose component: tag detections -> T_world_camera and T_world_projector (paper eq. 2-5,
// or the refined method), on tf, a covariance pose topic and a tracking status with reasons.
// The camera pose needs only camera_info; the projector pose is added once the camera ->
// projector extrinsic is known (tf_static or extrinsics_file).
#include <algorithm>
#include <chrono>
#include <mutex>
#include <optional>

#include <mpar/conversions/geometry.hpp>
#include <mpar/msgs/apriltag_msgs/AprilTagDetectionArray.hpp>
#include <mpar/msgs/geometry_msgs/PoseWithCovarianceStamped.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/node_common/camera_info_msg.hpp>
#include <mpar/node_common/pose_outputs.hpp>
#include <mpar/node_common/settings_parameters.hpp>
#include <mpar/planar_pose/camera_info.hpp>
#include <mpar/planar_pose/camera_info_matcher.hpp>
#include <mpar/planar_pose/node_settings.hpp>
#include <mpar/planar_pose/pose_estimator.hpp>
#include <mpar/planar_pose/rig_extrinsics.hpp>
#include <mpar/planar_pose/tag_map.hpp>
#include <mpar/runtime/component.hpp>

namespace mpar::planar_pose {

class PlanarPoseComponent : public rt::Node {
 public:
  explicit PlanarPoseComponent(const rt::NodeOptions& options)
      : rt::Node(options),
        node_settings_(*this, planar_pose_node_parameters()),
        pose_settings_(*this, pose_parameters()) {
    const PlanarPoseNodeSettings n = node_settings_.current();
    settings_ = pose_settings_.current();
    camera_frame_ = n.camera_frame;
    projector_frame_ = n.projector_frame;
    map_ = load_tag_map(rt::resolve_share_path(n.tag_map_file));
    const double wait_s = n.camera_info_wait_s;
    if (!n.extrinsics_file.empty()) {
      const RigExtrinsics e = load_rig_extrinsics(rt::resolve_share_path(n.extrinsics_file));
      T_camera_projector_ = e.T_parent_child;
      extrinsics_from_file_ = true;
    }
    // Quality gates and outlier settings change between frames (live() in pose_parameters());
    // the method needs a restart. Called under pose_settings_' lock: never call its current()
    // while holding mutex_.
    pose_settings_.on_change([this](const PoseSettings& s) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (estimator_) estimator_->update_live_settings(s);
      settings_ = s;
    });
    matcher_.emplace(static_cast<std::int64_t>(wait_s * 1e9));

    outputs_.emplace(*this);
    info_sub_ = create_subscription<sensor_msgs::msg::CameraInfo>(
        "camera/camera_info", rt::QoS().keep_last(1),
        [this](const std::shared_ptr<const sensor_msgs::msg::CameraInfo>& m) {
          CameraInfo c = node_common::from_camera_info_msg(*m);
          c.validate("camera/camera_info");  // throws: logged and dropped at the callback boundary
          std::lock_guard<std::mutex> lock(mutex_);
          answer(matcher_->add_camera_info(rt::Time::from_msg(m->header().stamp()).ns, c));
        });
    tf_static_sub_ = create_subscription<tf2_msgs::msg::TFMessage>(
        "tf_static", rt::QoS::transient_local().keep_last(10),
        [this](const std::shared_ptr<const tf2_msgs::msg::TFMessage>& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (extrinsics_from_file_) return;  // the file given as a parameter wins
          for (const auto& t : m->transforms()) {
            if (t.header().frame_id() != camera_frame_ || t.child_frame_id() != projector_frame_) continue;
            const Eigen::Isometry3d T = conv::from_transform_msg(t.transform());
            if (!T.matrix().allFinite()) {
              logger().warn("tf_static %s -> %s is not finite: ignored", camera_frame_.c_str(),
                            projector_frame_.c_str());
              continue;
            }
            if (!T_camera_projector_)
              logger().info("camera -> projector calibration received: publishing the projector pose");
            T_camera_projector_ = T;
            if (estimator_) estimator_->set_T_camera_projector(T);
          }
        });
    detections_sub_ = create_subscription<apriltag_msgs::msg::AprilTagDetectionArray>(
        "tags/detections", rt::QoS().keep_last(10),
        [this](const std::shared_ptr<const apriltag_msgs::msg::AprilTagDetectionArray>& m) { on_detections(*m); });
    // Held frames end on their own deadline, not on the next message.
    if (wait_s > 0.0) {
      const auto period =
          std::chrono::nanoseconds(static_cast<std::int64_t>(std::clamp(wait_s / 4.0, 0.005, 0.05) * 1e9));
      expiry_timer_ = create_wall_timer(period, [this] {
        std::lock_guard<std::mutex> lock(mutex_);
        if (matcher_->held() > 0) answer(matcher_->expire(rt::steady_now_ns()));
      });
    }
  }

 private:
  void on_detections(const apriltag_msgs::msg::AprilTagDetectionArray& m) {
    CameraInfoMatcher::Frame frame;
    frame.stamp_ns = rt::Time::from_msg(m.header().stamp()).ns;
    for (const auto& d : m.detections()) {
      TagObservation o;
      o.id = d.id();
      o.family = d.family();
      for (std::size_t i = 0; i < 4; ++i) o.corners_px[i] = Eigen::Vector2d(d.corners()[i].x(), d.corners()[i].y());
      frame.observations.push_back(o);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    answer(matcher_->add_frame(std::move(frame), rt::steady_now_ns()));
  }

  void answer(std::vector<CameraInfoMatcher::Ready> ready) {
    for (auto& r : ready) process(r);
  }

  // A calibration that differs from the one in use (new resolution, new K or distortion)
  // re-initialises the pose core (the pose-jump history does not carry over).
  void use_camera(const CameraInfo& camera) {
    if (estimator_ && same_calibration(estimator_->camera(), camera)) return;
    const bool changed = estimator_.has_value();
    estimator_.emplace(map_, camera, T_camera_projector_, settings_);
    logger().info("%s: %dx%d, fx %.1f; tracking with %zu tags, method %s",
                  changed ? "camera_info changed" : "camera_info received", camera.width_px, camera.height_px,
                  camera.K(0, 0), map_.tags.size(), settings_.method.c_str());
  }

  void process(const CameraInfoMatcher::Ready& ready) {
    const std::int64_t t0 = rt::steady_now_ns();
    auto status = std::make_unique<mpar_msgs::msg::TrackingStatus>();
    status->header().stamp(rt::Time{ready.frame.stamp_ns}.to_msg());
    status->header().frame_id(map_.frame_id);
    status->method(settings_.method);
    status->world_projector(node_common::no_projector_pose());
    // Tag poses have no registration residual.
    status->registration_rmse_m(0.0);
    if (!ready.camera) {
      const Outcome waiting =
          Outcome::failure(Code::not_calibrated, "waiting for camera/camera_info (none within camera_info_wait_s)");
      status->state(node_common::tracking_state(waiting));
      status->reason(waiting.detail);
      outputs_->publish(std::move(status), false, camera_frame_);
      return;
    }
    use_camera(*ready.camera);
    const PoseResult r =
        estimator_->estimate(ready.frame.observations, static_cast<double>(ready.frame.stamp_ns) * 1e-9);
    std::string reason = r.outcome.detail;
    auto note = [&](const std::string& n) { reason += (reason.empty() ? "" : "; ") + n; };
    if (ready.timed_out) note("no camera_info of this stamp within camera_info_wait_s: used the newest");
    if (r.has_pose() && !r.has_projector_pose) {
      note("camera pose only: no camera->projector calibration yet (tf_static " + camera_frame_ + " -> " +
           projector_frame_ + " or extrinsics_file)");
    }
    status->state(node_common::tracking_state(r.outcome));
    status->reason(reason);
    status->method(to_string(r.method));
    status->features_used(static_cast<std::uint32_t>(r.corners_used));
    status->reprojection_rms_px(r.rms_px);
    status->world_camera(conv::to_pose_msg(r.T_world_camera));
    // No extrinsic: the projector pose stays all NaN, which consumers take as "no projector pose".
    if (r.has_projector_pose) status->world_projector(conv::to_pose_msg(r.T_world_projector));
    for (int i = 0; i < 36; ++i) status->covariance()[static_cast<std::size_t>(i)] = r.covariance(i / 6, i % 6);
    status->processing_time_ms(static_cast<double>(rt::steady_now_ns() - t0) * 1e-6);
    outputs_->publish(std::move(status), r.has_pose(), camera_frame_);
  }

  node_common::SettingsParameters<PlanarPoseNodeSettings> node_settings_;
  node_common::SettingsParameters<PoseSettings> pose_settings_;
  TagMap map_;
  PoseSettings settings_;  // the live settings, under mutex_ (new estimators start with them)
  std::string camera_frame_, projector_frame_;
  std::mutex mutex_;
  bool extrinsics_from_file_ = false;
  std::optional<Eigen::Isometry3d> T_camera_projector_;
  std::optional<CameraInfoMatcher> matcher_;
  std::optional<PoseEstimator> estimator_;
  std::optional<node_common::PoseOutputs> outputs_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::CameraInfo>> info_sub_;
  std::shared_ptr<rt::Subscription<tf2_msgs::msg::TFMessage>> tf_static_sub_;
  std::shared_ptr<rt::Subscription<apriltag_msgs::msg::AprilTagDetectionArray>> detections_sub_;
  std::shared_ptr<rt::Timer> expiry_timer_;
};

}  // namespace mpar::planar_pose

MPAR_REGISTER_COMPONENT(mpar::planar_pose::PlanarPoseComponent)
