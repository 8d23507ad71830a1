// SPDX-License-Identifier: Apache-2.0
// icp_tracker component: hybrid tag + ICP tracking (paper §3.1.4). The tag pose (planar_pose on
// the tags in view) initialises registration of each depth frame against the BIM model cloud;
// then every frame is tracked from the previous pose. Publishes the rig pose like planar_pose
// (pose/tracking with both poses, pose/camera, tf), so the projection generators take either.
// Tracking needs the camera -> depth extrinsic only; the projector pose is added once the camera
// -> projector extrinsic is known.
#include <algorithm>
#include <chrono>
#include <mutex>
#include <optional>

#include <mpar/bim_model/bim_model_file.hpp>
#include <mpar/bim_model/model_cloud.hpp>
#include <mpar/conversions/geometry.hpp>
#include <mpar/conversions/point_cloud.hpp>
#include <mpar/icp_tracker/frames.hpp>
#include <mpar/icp_tracker/icp_tracker.hpp>
#include <mpar/msgs/diagnostic_msgs/DiagnosticArray.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/sensor_msgs/PointCloud2.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/node_common/pose_outputs.hpp>
#include <mpar/node_common/settings_parameters.hpp>
#include <mpar/runtime/component.hpp>

#include "icp_tracker_node_settings.hpp"

namespace mpar::icp {

class IcpTrackerComponent : public rt::Node {
 public:
  explicit IcpTrackerComponent(const rt::NodeOptions& options)
      : rt::Node(options), node_settings_(*this, icp_node_parameters()), icp_settings_(*this, icp_parameters()) {
    const IcpNodeSettings n = node_settings_.current();
    const auto file = bim::load_bim_model_file(rt::resolve_share_path(n.bim_file));
    const double spacing = n.model_sample_spacing_m > 0.0 ? n.model_sample_spacing_m : file.model.sample_spacing_m;
    world_frame_ = n.world_frame;
    camera_frame_ = n.camera_frame;
    depth_frame_ = n.depth_frame;
    projector_frame_ = n.projector_frame;
    max_tag_age_s_ = n.max_tag_pose_age_s;
    tag_sync_tolerance_s_ = n.tag_sync_tolerance_s;
    const double max_hold_s = n.max_hold_s;
    max_hold_ns_ = static_cast<std::int64_t>(max_hold_s * 1e9);
    tracker_.emplace(icp_settings_.current());
    // Live parameters (live() in the tables) are applied under the mutex the frames are processed
    // under: a change takes effect from the next frame, never in the middle of one.
    node_settings_.on_change([this](const IcpNodeSettings& s) {
      std::lock_guard<std::mutex> lock(mutex_);
      max_tag_age_s_ = s.max_tag_pose_age_s;
      tag_sync_tolerance_s_ = s.tag_sync_tolerance_s;
    });
    icp_settings_.on_change([this](const IcpSettings& s) {
      std::lock_guard<std::mutex> lock(mutex_);
      tracker_->update_live_settings(s);
    });
    const auto model = bim::load_bim_model(file.model);
    const auto cloud = bim::sample_model_cloud(model, spacing, file.model.sample_seed);
    tracker_->set_target(cloud.points_m, cloud.normals);
    logger().info("model %s: %zu points at %.1f mm for registration", file.source_file.c_str(), cloud.points_m.size(),
                  spacing * 1e3);

    outputs_.emplace(*this);
    quality_pub_ = create_publisher<diagnostic_msgs::msg::DiagnosticArray>("icp/quality", rt::QoS().keep_last(10));
    tf_static_sub_ = create_subscription<tf2_msgs::msg::TFMessage>(
        "tf_static", rt::QoS::transient_local().keep_last(10),
        [this](const std::shared_ptr<const tf2_msgs::msg::TFMessage>& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          for (const auto& t : m->transforms()) {
            if (t.header().frame_id() != camera_frame_) continue;
            if (t.child_frame_id() == projector_frame_) T_camera_projector_ = conv::from_transform_msg(t.transform());
            if (t.child_frame_id() == depth_frame_) T_camera_depth_ = conv::from_transform_msg(t.transform());
          }
          if (pending_ && ready_for(pending_->stamp_s)) answer_pending("");
        });
    tag_sub_ = create_subscription<mpar_msgs::msg::TrackingStatus>(
        "tag/pose/tracking", rt::QoS().keep_last(10),
        [this](const std::shared_ptr<const mpar_msgs::msg::TrackingStatus>& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          const double stamp_s = rt::Time::from_msg(m->header().stamp()).seconds();
          last_tag_status_s_ = std::max(last_tag_status_s_.value_or(stamp_s), stamp_s);
          if (m->state() != mpar_msgs::msg::TrackingStatus_Constants::STATE_LOST) {  // lost: no pose to initialise from
            tag_stamp_s_ = stamp_s;
            T_world_camera_tag_ = conv::from_pose_msg(m->world_camera());
          }
          if (pending_ && ready_for(pending_->stamp_s)) answer_pending("");
        });
    cloud_sub_ = create_subscription<sensor_msgs::msg::PointCloud2>(
        "camera/depth/points", rt::QoS::sensor_data(),
        [this](const std::shared_ptr<const sensor_msgs::msg::PointCloud2>& m) { on_cloud(*m); });
    // A held cloud is answered on its own deadline, not when the next message happens to come
    // (the last cloud of a stream has no next message). Wall time: in a lock-step replay sim
    // time stands still until the frame is answered.
    if (max_hold_ns_ > 0) {
      const auto period =
          std::chrono::nanoseconds(static_cast<std::int64_t>(std::clamp(max_hold_s / 4.0, 0.005, 0.05) * 1e9));
      hold_timer_ = create_wall_timer(period, [this] {
        std::lock_guard<std::mutex> lock(mutex_);
        if (pending_ && rt::steady_now_ns() >= pending_deadline_ns_) {
          answer_pending(T_camera_depth_ ? "no tag status of this frame within max_hold_s"
                                         : "no calibration within max_hold_s");
        }
      });
    }
  }

 private:
  node_common::SettingsParameters<IcpNodeSettings> node_settings_;
  node_common::SettingsParameters<IcpSettings> icp_settings_;

  struct Cloud {
    builtin_interfaces::msg::Time stamp;
    double stamp_s = 0;
    std::vector<Eigen::Vector3f> points;
  };

  void on_cloud(const sensor_msgs::msg::PointCloud2& m) {
    Cloud c;
    const cv::Mat xyz = conv::from_cloud_msg(m);  // throws on a malformed cloud: logged at the boundary
    c.points.reserve(xyz.total());
    for (auto it = xyz.begin<cv::Vec3f>(); it != xyz.end<cv::Vec3f>(); ++it)
      c.points.emplace_back((*it)[0], (*it)[1], (*it)[2]);
    c.stamp = m.header().stamp();
    c.stamp_s = rt::Time::from_msg(c.stamp).seconds();
    std::lock_guard<std::mutex> lock(mutex_);
    // An older cloud still waiting for its frame's tag status (or the calibration) gets none: it
    // is answered without.
    if (pending_) answer_pending("the next cloud came first");
    if (!ready_for(c.stamp_s) && max_hold_ns_ > 0) {
      pending_ = std::move(c);
      pending_deadline_ns_ = rt::steady_now_ns() + max_hold_ns_;
      return;
    }
    process(c, "");
  }

  void answer_pending(const std::string& why_unsynchronised) {
    const Cloud c = std::move(*pending_);
    pending_.reset();
    process(c, why_unsynchronised);
  }

  // The latched calibration can come after the first cloud; without tracking, the cloud needs its
  // own frame's tag pose, and the detector may still be on that image. Waiting for them (not
  // taking an older tag pose) makes the result independent of arrival order: replays are
  // deterministic.
  bool ready_for(double cloud_stamp_s) const {
    if (!T_camera_depth_) return false;
    if (tracker_->state() == TrackState::tracking) return true;
    return last_tag_status_s_ && *last_tag_status_s_ >= cloud_stamp_s - tag_sync_tolerance_s_;
  }

  // `note`: why the cloud was answered without its frame's tag status or the calibration, added
  // to the reason of a frame without a pose.
  void process(const Cloud& c, const std::string& note) {
    const std::int64_t t0 = rt::steady_now_ns();
    const double stamp_s = c.stamp_s;
    const auto& points = c.points;
    auto status = std::make_unique<mpar_msgs::msg::TrackingStatus>();
    status->header().stamp(c.stamp);
    status->header().frame_id(world_frame_);
    status->method("icp");
    status->world_projector(node_common::no_projector_pose());
    if (!T_camera_depth_) {
      status->state(mpar_msgs::msg::TrackingStatus_Constants::STATE_LOST);
      status->reason("waiting for the rig calibration (tf_static " + camera_frame_ + " -> " + depth_frame_ + ")" +
                     (note.empty() ? "" : ": " + note));
      outputs_->publish(std::move(status), false, camera_frame_);
      return;
    }
    std::optional<Eigen::Isometry3d> tag;
    if (T_world_camera_tag_ && std::abs(stamp_s - tag_stamp_s_) <= max_tag_age_s_) {
      tag = T_world_depth_from_camera(*T_world_camera_tag_, *T_camera_depth_);
    }
    const TrackResult r = tracker_->update(stamp_s, points, tag);
    const bool pose_valid = r.outcome.ok();
    status->state(node_common::tracking_state(r.outcome));
    std::string reason = r.outcome.detail;
    if (!pose_valid && !note.empty()) reason += " (" + note + ")";
    if (pose_valid && !T_camera_projector_) {
      reason = "camera pose only: no camera->projector calibration yet (tf_static " + camera_frame_ + " -> " +
               projector_frame_ + ")";
    }
    status->reason(reason);
    status->features_used(static_cast<std::uint32_t>(r.icp.source_points_used));
    status->reprojection_rms_px(0.0);  // a tag-pose figure (TrackingStatus.idl)
    // The RMSE of this frame's registration, also when it failed a gate (0 when none ran).
    status->registration_rmse_m(r.action == TrackAction::none ? 0.0 : r.icp.rmse_m);
    status->processing_time_ms(static_cast<double>(rt::steady_now_ns() - t0) * 1e-6);
    if (pose_valid) {
      const Eigen::Isometry3d T_world_camera = T_world_camera_from_depth(r.T_world_depth, *T_camera_depth_);
      status->world_camera(conv::to_pose_msg(T_world_camera));
      if (T_camera_projector_) {
        status->world_projector(
            conv::to_pose_msg(T_world_projector_from_depth(r.T_world_depth, *T_camera_depth_, *T_camera_projector_)));
      }
      for (int i = 0; i < 36; ++i) status->covariance()[static_cast<std::size_t>(i)] = r.icp.covariance(i / 6, i % 6);
    }
    publish_quality(c.stamp, r);
    if (r.state != last_state_) {
      if (pose_valid) {
        logger().info("tracking (%s): rmse %.2f mm, inliers %.0f %%",
                      r.action == TrackAction::initialised ? "initialised from the tag" : "tracked", r.icp.rmse_m * 1e3,
                      r.icp.inlier_ratio * 100.0);
      } else {
        logger().warn("tracking %s: %s", to_string(r.state), r.outcome.to_string().c_str());
      }
      last_state_ = r.state;
    }
    outputs_->publish(std::move(status), pose_valid, camera_frame_);
  }

  // Registration quality of each frame: fitness (rmse), inlier ratio, iterations, points, and
  // whether the geometry constrains every direction.
  void publish_quality(const builtin_interfaces::msg::Time& stamp, const TrackResult& r) {
    if (quality_pub_->subscription_count() == 0) return;
    diagnostic_msgs::msg::DiagnosticArray a;
    a.header().stamp(stamp);
    diagnostic_msgs::msg::DiagnosticStatus d;
    d.name(fully_qualified_name());
    d.level(r.outcome.ok() ? diagnostic_msgs::msg::DiagnosticStatus_Constants::OK
                           : diagnostic_msgs::msg::DiagnosticStatus_Constants::ERROR);
    d.message(r.outcome.ok() ? to_string(r.state) : r.outcome.detail);
    auto kv = [&](const std::string& k, const std::string& v) {
      diagnostic_msgs::msg::KeyValue x;
      x.key(k);
      x.value(v);
      d.values().push_back(x);
    };
    kv("state", to_string(r.state));
    kv("outcome", code_name(r.outcome.code));
    kv("action", r.action == TrackAction::initialised ? "initialised"
                 : r.action == TrackAction::tracked   ? "tracked"
                                                      : "none");
    kv("rmse_m", std::to_string(r.icp.rmse_m));
    kv("inlier_ratio", std::to_string(r.icp.inlier_ratio));
    kv("iterations", std::to_string(r.icp.iterations));
    kv("points_used", std::to_string(r.icp.source_points_used));
    kv("degenerate", r.icp.degenerate ? "true" : "false");
    kv("eigenvalue_ratio", std::to_string(r.icp.eigenvalue_ratio));
    kv("time_ms", std::to_string(r.time_ms));
    a.status().push_back(d);
    quality_pub_->publish(a);
  }

  std::string world_frame_, camera_frame_, depth_frame_, projector_frame_;
  double max_tag_age_s_ = 0.1;
  double tag_sync_tolerance_s_ = 0.005;
  std::optional<double> last_tag_status_s_;  ///< newest stamp of any tag status (ok or lost)
  std::optional<Cloud> pending_;             ///< a cloud waiting for the calibration or its frame's tag status
  std::int64_t pending_deadline_ns_ = 0;     ///< steady time at which pending_ is answered without
  std::int64_t max_hold_ns_ = 0;
  std::mutex mutex_;
  std::optional<IcpTracker> tracker_;
  std::optional<Eigen::Isometry3d> T_camera_depth_, T_camera_projector_, T_world_camera_tag_;
  double tag_stamp_s_ = 0.0;
  TrackState last_state_ = TrackState::uninitialised;
  std::optional<node_common::PoseOutputs> outputs_;
  std::shared_ptr<rt::Publisher<diagnostic_msgs::msg::DiagnosticArray>> quality_pub_;
  std::shared_ptr<rt::Subscription<tf2_msgs::msg::TFMessage>> tf_static_sub_;
  std::shared_ptr<rt::Subscription<mpar_msgs::msg::TrackingStatus>> tag_sub_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::PointCloud2>> cloud_sub_;
  std::shared_ptr<rt::Timer> hold_timer_;
};

}  // namespace mpar::icp

MPAR_REGISTER_COMPONENT(mpar::icp::IcpTrackerComponent)
