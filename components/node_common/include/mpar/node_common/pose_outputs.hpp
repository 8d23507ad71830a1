// SPDX-License-Identifier: Apache-2.0
#pragma once
// The rig-pose outputs every tracker node publishes (planar_pose from tags, icp_tracker from
// depth): pose/tracking with the verdict and both poses, and, when there is a pose, pose/camera
// and the world -> camera transform on tf. Nodes only (it needs the runtime).

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include <mpar/conversions/geometry.hpp>
#include <mpar/msgs/geometry_msgs/PoseWithCovarianceStamped.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/outcome/outcome.hpp>
#include <mpar/runtime/node.hpp>

namespace mpar::node_common {

/// The world_projector of a TrackingStatus that carries the camera pose only (no camera ->
/// projector extrinsic known): every field NaN. Consumers (the projection generators) then have
/// no projector pose and stay dark. Set field by field: NaN must not go through a rotation
/// decomposition.
inline geometry_msgs::msg::Pose no_projector_pose() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  geometry_msgs::msg::Pose p;
  p.position().x(nan);
  p.position().y(nan);
  p.position().z(nan);
  p.orientation().x(nan);
  p.orientation().y(nan);
  p.orientation().z(nan);
  p.orientation().w(nan);
  return p;
}

/// True when a TrackingStatus world_projector is a pose (not the no_projector_pose marker).
inline bool has_projector_pose(const geometry_msgs::msg::Pose& p) {
  const auto& q = p.orientation();
  return std::isfinite(p.position().x()) && std::isfinite(p.position().y()) && std::isfinite(p.position().z()) &&
         std::isfinite(q.x()) && std::isfinite(q.y()) && std::isfinite(q.z()) && std::isfinite(q.w());
}

/// TrackingStatus.state for a core's per-frame outcome: ok -> STATE_OK, degraded ->
/// STATE_DEGRADED, any other code -> STATE_LOST (the poses are not to be used).
inline std::uint8_t tracking_state(const Outcome& outcome) {
  namespace C = mpar_msgs::msg::TrackingStatus_Constants;
  if (outcome.ok()) return C::STATE_OK;
  return outcome.usable() ? C::STATE_DEGRADED : C::STATE_LOST;
}

class PoseOutputs {
 public:
  explicit PoseOutputs(rt::Node& node)
      : tf_pub_(node.create_publisher<tf2_msgs::msg::TFMessage>("tf", rt::QoS().keep_last(100))),
        pose_pub_(node.create_publisher<geometry_msgs::msg::PoseWithCovarianceStamped>("pose/camera",
                                                                                       rt::QoS().keep_last(10))),
        status_pub_(node.create_publisher<mpar_msgs::msg::TrackingStatus>("pose/tracking", rt::QoS().keep_last(10))) {}

  /// Publishes `status` (header: stamp, world frame); with `has_pose`, also its world_camera as
  /// pose/camera (with the covariance) and as the transform world -> `camera_frame`.
  void publish(std::unique_ptr<mpar_msgs::msg::TrackingStatus> status, bool has_pose, const std::string& camera_frame) {
    if (has_pose) {
      tf2_msgs::msg::TFMessage tf;
      geometry_msgs::msg::TransformStamped t;
      t.header(status->header());
      t.child_frame_id(camera_frame);
      t.transform(conv::to_transform_msg(conv::from_pose_msg(status->world_camera())));
      tf.transforms().push_back(t);
      tf_pub_->publish(tf);
      auto pose = std::make_unique<geometry_msgs::msg::PoseWithCovarianceStamped>();
      pose->header(status->header());
      pose->pose().pose(status->world_camera());
      pose->pose().covariance(status->covariance());
      pose_pub_->publish(std::move(pose));
    }
    status_pub_->publish(std::move(status));
  }

 private:
  std::shared_ptr<rt::Publisher<tf2_msgs::msg::TFMessage>> tf_pub_;
  std::shared_ptr<rt::Publisher<geometry_msgs::msg::PoseWithCovarianceStamped>> pose_pub_;
  std::shared_ptr<rt::Publisher<mpar_msgs::msg::TrackingStatus>> status_pub_;
};

}  // namespace mpar::node_common
