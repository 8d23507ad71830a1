// SPDX-License-Identifier: Apache-2.0
#include "mpar/node_common/projection_node.hpp"

#include <cstring>

#include <mpar/conversions/geometry.hpp>
#include <mpar/node_common/camera_info_msg.hpp>
#include <mpar/runtime/component.hpp>

namespace mpar::node_common {
namespace {

// The tracker's verdict as it arrives: TrackingStatus carries a state and a reason, not the
// tracker's code, so a lost pose comes in as quality_gate (its pose is not to be used).
Outcome tracking_outcome(std::uint8_t state, const std::string& reason) {
  namespace C = mpar_msgs::msg::TrackingStatus_Constants;
  if (state == C::STATE_OK) return Outcome{Code::ok, reason};
  if (state == C::STATE_DEGRADED) return Outcome::failure(Code::degraded, reason);
  if (state == C::STATE_LOST) return Outcome::failure(Code::quality_gate, reason);
  return Outcome::failure(Code::invalid_input, "unknown TrackingStatus state " + std::to_string(state));
}

bool same_intrinsics(const planar_pose::CameraInfo& a, const planar_pose::CameraInfo& b) {
  return a.width_px == b.width_px && a.height_px == b.height_px && a.K == b.K && a.D == b.D &&
         a.distortion_model == b.distortion_model;
}

}  // namespace

ProjectionNode::ProjectionNode(const rt::NodeOptions& options)
    : rt::Node(options),
      node_settings_(*this, projection_planar::generator_node_parameters()),
      fail_safe_settings_(*this, projection_planar::fail_safe_parameters()) {
  const projection_planar::GeneratorNodeSettings n = node_settings_.current();
  projector_file_ = n.projector_info_file;
  projector_frame_ = n.projector_frame;
  watchdog_hz_ = n.watchdog_rate_hz;
  fail_safe_ = fail_safe_settings_.current();
  prediction_ = std::make_unique<PosePredictionInput>(*this, mutex_);
}

void ProjectionNode::start_io() {
  // Called under fail_safe_settings_' lock: never call its current() while holding mutex_.
  fail_safe_settings_.on_change([this](const projection_planar::FailSafeSettings& s) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (configured()) update_fail_safe(s);
    fail_safe_ = s;
  });
  // A change accepted before the callback existed (the derived node was still being built).
  const projection_planar::FailSafeSettings now_in_force = fail_safe_settings_.current();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fail_safe_ = now_in_force;
  }
  if (!projector_file_.empty()) start(planar_pose::load_camera_info(rt::resolve_share_path(projector_file_)));
  image_pub_ = create_publisher<sensor_msgs::msg::Image>("projector/image", rt::QoS().keep_last(2));
  status_pub_ = create_publisher<mpar_msgs::msg::ProjectionStatus>("projection/status", rt::QoS().keep_last(10));
  timing_pub_ =
      create_publisher<mpar_msgs::msg::ProjectorFrameTiming>("projection/frame_timing", rt::QoS().keep_last(50));
  info_sub_ = create_subscription<sensor_msgs::msg::CameraInfo>(
      "projector/camera_info", rt::QoS::transient_local(),
      [this](const std::shared_ptr<const sensor_msgs::msg::CameraInfo>& m) {
        const planar_pose::CameraInfo projector = from_camera_info_msg(*m);
        std::lock_guard<std::mutex> lock(mutex_);
        if (!projector_file_.empty()) return;  // the file given as a parameter wins
        if (configured()) {
          // A new calibration of the same projector (the closed-loop correction publishes one) is
          // used from the next frame; a different resolution is a different projector: refused.
          if (projector_ && same_intrinsics(*projector_, projector)) return;
          if (projector.width_px != width_ || projector.height_px != height_) {
            logger().error("projector/camera_info: %dx%d, but the projector in use is %dx%d: ignored",
                           projector.width_px, projector.height_px, width_, height_);
            return;
          }
          logger().info("projector calibration changed: fx %.2f fy %.2f cx %.2f cy %.2f px", projector.K(0, 0),
                        projector.K(1, 1), projector.K(0, 2), projector.K(1, 2));
        }
        start(projector);
        // A pose that came before the calibration still gets its frame (lock-step players wait for it).
        if (pose_.valid) publish_frame();
      });
  pose_sub_ = create_subscription<mpar_msgs::msg::TrackingStatus>(
      "pose/tracking", rt::QoS().keep_last(10), [this](const std::shared_ptr<const mpar_msgs::msg::TrackingStatus>& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        pose_.valid = true;
        pose_.stamp_s = rt::Time::from_msg(m->header().stamp()).seconds();
        pose_.outcome = tracking_outcome(m->state(), m->reason());
        pose_.T_world_projector = conv::from_pose_msg(m->world_projector());
        last_stamp_ = m->header().stamp();
        pose_received_s_ = now().seconds();
        prediction_->on_pose(*m, pose_);
        publish_frame();
      });
  // Without new poses, the watchdog turns a stale projection dark.
  watchdog_ = create_wall_timer(std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / watchdog_hz_)), [this] {
    std::lock_guard<std::mutex> lock(mutex_);
    if (showing_content_ && now().seconds() - pose_.stamp_s > fail_safe_.max_pose_age_s) publish_frame();
  });
}

void ProjectionNode::start(const planar_pose::CameraInfo& projector) {
  projector.validate("projector camera_info");
  configure(projector);
  projector_ = projector;
  width_ = projector.width_px;
  height_ = projector.height_px;
}

void ProjectionNode::publish_frame() {
  if (!configured()) return;
  const std::int64_t t0 = rt::steady_now_ns();
  auto msg = std::make_unique<sensor_msgs::msg::Image>();
  msg->width(static_cast<std::uint32_t>(width_));
  msg->height(static_cast<std::uint32_t>(height_));
  msg->encoding("bgr8");
  msg->step(static_cast<std::uint32_t>(width_ * 3));
  msg->data().resize(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 3);
  // Render straight into the message's buffer; copy only if the generator reallocated.
  cv::Mat frame(height_, width_, CV_8UC3, msg->data().data());
  const double now_s = now().seconds();
  const FramePose drawn = prediction_->frame_pose(pose_, now_s);
  const Outcome g = render(drawn.pose, now_s, frame);
  const bool shown = g.usable();
  if (frame.data != msg->data().data()) std::memcpy(msg->data().data(), frame.data, msg->data().size());
  msg->header().stamp(last_stamp_);
  msg->header().frame_id(projector_frame_);
  // Log each change between projecting and the fail-safe, with its reason.
  if (shown != showing_content_ || (!shown && g.detail != last_reason_)) {
    if (shown) {
      logger().info("projecting content");
    } else {
      logger().warn("fail-safe (%s frame): %s", fail_safe_.fallback.c_str(), g.to_string().c_str());
    }
  }
  last_reason_ = shown ? std::string() : g.detail;
  showing_content_ = shown;
  const double ms = static_cast<double>(rt::steady_now_ns() - t0) * 1e-6;
  auto status = std::make_unique<mpar_msgs::msg::ProjectionStatus>();
  status->header(msg->header());
  status->projecting(shown);
  status->reason(g.detail);
  status->pose_age_s(now().seconds() - pose_.stamp_s);
  status->render_time_ms(ms);
  if (timing_pub_->subscription_count() > 0) {
    auto timing = std::make_unique<mpar_msgs::msg::ProjectorFrameTiming>();
    timing->header(msg->header());
    timing->content(shown);
    PosePredictionInput::fill_timing(drawn, *timing);
    timing->pose_received_s(pose_received_s_ - pose_.stamp_s);
    timing->published_s(now().seconds() - pose_.stamp_s);
    timing->render_s(ms * 1e-3);
    timing_pub_->publish(std::move(timing));
  }
  image_pub_->publish(std::move(msg));
  status_pub_->publish(std::move(status));
}

}  // namespace mpar::node_common
