#include "mpar/node_common/projection_node.hpp"

#include <cstring>

#include <mpar/conversions/geometry.hpp>
#include <mpar/node_common/camera_info_msg.hpp>
#include <mpar/runtime/component.hpp>

namespace mpar::node_common {

ProjectionNode::ProjectionNode(const rt::NodeOptions& options) : rt::Node(options) {
  projector_file_ = declare_parameter<std::string>("projector_info_file", "");
  projector_frame_ = declare_parameter<std::string>("projector_frame", "projector_optical_frame");
  fail_safe_.max_pose_age_s = declare_parameter<double>("max_pose_age_s", fail_safe_.max_pose_age_s, rt::ParameterDescriptor::in_range(0.001, 10.0));
  fail_safe_.allow_degraded = declare_parameter<bool>("allow_degraded", fail_safe_.allow_degraded);
  fail_safe_.min_content_depth_m =
      declare_parameter<double>("min_content_depth_m", fail_safe_.min_content_depth_m, rt::ParameterDescriptor::in_range(0.0, 100.0));
  fail_safe_.max_content_depth_m =
      declare_parameter<double>("max_content_depth_m", fail_safe_.max_content_depth_m, rt::ParameterDescriptor::in_range(0.0, 100.0));
  fail_safe_.fallback = declare_parameter<std::string>("fallback", fail_safe_.fallback, rt::ParameterDescriptor::one_of({"dark", "marker"}));
  fail_safe_.validate("node '" + fully_qualified_name() + "'");
  watchdog_hz_ = declare_parameter<double>("watchdog_rate_hz", 30.0, rt::ParameterDescriptor::in_range(1.0, 1000.0));
}

void ProjectionNode::start_io() {
  if (!projector_file_.empty()) start(planar_pose::load_camera_info(rt::resolve_share_path(projector_file_)));
  image_pub_ = create_publisher<sensor_msgs::msg::Image>("projector/image", rt::QoS().keep_last(2));
  status_pub_ = create_publisher<mpar_msgs::msg::ProjectionStatus>("projection/status", rt::QoS().keep_last(10));
  info_sub_ = create_subscription<sensor_msgs::msg::CameraInfo>(
      "projector/camera_info", rt::QoS::transient_local(), [this](const std::shared_ptr<const sensor_msgs::msg::CameraInfo>& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (configured()) return;
        start(from_camera_info_msg(*m));
        // A pose that came before the calibration still gets its frame (lock-step players wait for it).
        if (pose_.valid) publish_frame();
      });
  pose_sub_ = create_subscription<mpar_msgs::msg::TrackingStatus>(
      "pose/tracking", rt::QoS().keep_last(10), [this](const std::shared_ptr<const mpar_msgs::msg::TrackingStatus>& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        pose_.valid = true;
        pose_.stamp_s = rt::Time::from_msg(m->header().stamp()).seconds();
        pose_.status = m->state() == 0   ? planar_pose::TrackingStatus::ok
                       : m->state() == 1 ? planar_pose::TrackingStatus::degraded
                                         : planar_pose::TrackingStatus::lost;
        pose_.reason = m->reason();
        pose_.T_world_projector = conv::from_pose_msg(m->world_projector());
        last_stamp_ = m->header().stamp();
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
  const Frame g = render(pose_, now().seconds(), frame);
  if (frame.data != msg->data().data()) std::memcpy(msg->data().data(), frame.data, msg->data().size());
  msg->header().stamp(last_stamp_);
  msg->header().frame_id(projector_frame_);
  // Log each change between projecting and the fail-safe, with its reason.
  if (g.content_shown != showing_content_ || (!g.content_shown && g.reason != last_reason_)) {
    if (g.content_shown) {
      logger().info("projecting content");
    } else {
      logger().warn("fail-safe (%s frame): %s", fail_safe_.fallback.c_str(), g.reason.c_str());
    }
  }
  last_reason_ = g.content_shown ? std::string() : g.reason;
  showing_content_ = g.content_shown;
  const double ms = static_cast<double>(rt::steady_now_ns() - t0) * 1e-6;
  auto status = std::make_unique<mpar_msgs::msg::ProjectionStatus>();
  status->header(msg->header());
  status->projecting(g.content_shown);
  status->reason(g.reason);
  status->pose_age_s(now().seconds() - pose_.stamp_s);
  status->render_time_ms(ms);
  image_pub_->publish(std::move(msg));
  status_pub_->publish(std::move(status));
}

}  // namespace mpar::node_common
