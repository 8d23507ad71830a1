// sim_rig component: the simulated camera–projector–depth rig as a node speaking the same
// topics as hardware. Closed loop: the camera sees the scene lit by the latest projector/image.
#include <atomic>
#include <cmath>
#include <mutex>

#include <opencv2/imgproc.hpp>

#include <mpar/conversions/geometry.hpp>
#include <mpar/conversions/image.hpp>
#include <mpar/conversions/point_cloud.hpp>
#include <mpar/msgs/rosgraph_msgs/Clock.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/sensor_msgs/PointCloud2.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/node_common/sim_calibration_msgs.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/sim_rig/sim_rig.hpp>

namespace mpar::sim_rig {

namespace {

geometry_msgs::msg::TransformStamped stamped(const Eigen::Isometry3d& T, const std::string& parent,
                                             const std::string& child, const builtin_interfaces::msg::Time& stamp) {
  geometry_msgs::msg::TransformStamped t;
  t.header().stamp(stamp);
  t.header().frame_id(parent);
  t.child_frame_id(child);
  t.transform(conv::to_transform_msg(T));
  return t;
}

}  // namespace

class SimRigComponent : public rt::Node {
 public:
  explicit SimRigComponent(const rt::NodeOptions& options) : rt::Node(options) {
    const std::string scene_file = rt::resolve_share_path(declare_parameter<std::string>("scene_file", "params/scene_planar_wall.yaml"));
    const std::string rig_file = rt::resolve_share_path(declare_parameter<std::string>("rig_file", "params/sim_rig.yaml"));
    rt::ParameterDescriptor mode;
    mode.choices = {"realtime", "lockstep"};
    mode.description = "realtime: step at rate_hz; lockstep: step when the pipeline answered the last frame";
    lockstep_ = declare_parameter<std::string>("mode", "realtime", mode) == "lockstep";
    rt::ParameterDescriptor rate;
    rate.min = 0.1;
    rate.max = 1000.0;
    rate_hz_ = declare_parameter<double>("rate_hz", 30.0, rate);
    rt::ParameterDescriptor timeout;
    timeout.min = 0.001;
    timeout.max = 60.0;
    lockstep_timeout_s_ = declare_parameter<double>("lockstep_timeout_s", 0.5, timeout);
    publish_depth_ = declare_parameter<bool>("publish_depth", true);
    rt::ParameterDescriptor steps;
    steps.min = 0;
    max_steps_ = declare_parameter<int>("max_steps", 0, steps);
    // A recorder in another process (or any listener) can ask the sim to hold the first step
    // until that many subscriptions on camera/image_raw have matched.
    wait_for_subscribers_ = declare_parameter<int>("wait_for_subscribers", 0, steps);
    world_frame_ = declare_parameter<std::string>("world_frame", "world");
    camera_frame_ = declare_parameter<std::string>("camera_frame", "camera_optical_frame");
    depth_frame_ = declare_parameter<std::string>("depth_frame", "depth_optical_frame");
    projector_frame_ = declare_parameter<std::string>("projector_frame", "projector_optical_frame");
    gt_suffix_ = declare_parameter<std::string>("ground_truth_suffix", "_gt");
    rt::ParameterDescriptor occlusion;
    occlusion.min = 0.0;
    occlusion.description = "[start, end, start, end, ...] sim-time intervals (s) in which the tags are covered";
    occlusion_s_ = declare_parameter<std::vector<double>>("occlusion_intervals_s", {}, occlusion);
    if (occlusion_s_.size() % 2 != 0) {
      throw rt::ParameterError("node '" + fully_qualified_name() +
                               "': parameter 'occlusion_intervals_s' must hold [start, end] pairs (got " +
                               std::to_string(occlusion_s_.size()) + " values)");
    }
    for (std::size_t i = 0; i + 1 < occlusion_s_.size(); i += 2) {
      if (occlusion_s_[i] >= occlusion_s_[i + 1]) {
        throw rt::ParameterError("node '" + fully_qualified_name() + "': parameter 'occlusion_intervals_s': interval " +
                                 std::to_string(i / 2) + " must have start < end");
      }
    }

    SimRigOptions sim_options;
    sim_options.render_depth = publish_depth_;
    sim_ = SimRig::from_files(scene_file, rig_file, sim_options);
    logger().info("scene %s, rig %s, renderer %s, %s at %.1f Hz", scene_file.c_str(), rig_file.c_str(),
                  sim_->renderer_description().c_str(), lockstep_ ? "lock-step" : "real time", rate_hz_);

    const auto& given = sim_->rig().given;
    camera_info_ = node_common::camera_info_msg(given.rgb_camera, camera_frame_);
    projector_info_ = node_common::camera_info_msg(given.projector, projector_frame_);

    image_pub_ = create_publisher<sensor_msgs::msg::Image>("camera/image_raw", rt::QoS().keep_last(5));
    info_pub_ = create_publisher<sensor_msgs::msg::CameraInfo>("camera/camera_info", rt::QoS().keep_last(5));
    projector_info_pub_ = create_publisher<sensor_msgs::msg::CameraInfo>("projector/camera_info", rt::QoS::transient_local());
    // The projector's true intrinsics of each step (they drift with distance, paper 4.3.2).
    true_projector_info_pub_ =
        create_publisher<sensor_msgs::msg::CameraInfo>("ground_truth/projector/camera_info", rt::QoS().keep_last(50));
    points_pub_ = create_publisher<sensor_msgs::msg::PointCloud2>("camera/depth/points", rt::QoS().keep_last(5));
    tf_pub_ = create_publisher<tf2_msgs::msg::TFMessage>("tf", rt::QoS().keep_last(100));
    tf_static_pub_ = create_publisher<tf2_msgs::msg::TFMessage>("tf_static", rt::QoS::transient_local());
    if (lockstep_) clock_pub_ = create_publisher<rosgraph_msgs::msg::Clock>("/clock", rt::QoS().keep_last(10));

    // The calibration the pipeline is given, latched.
    tf_static_pub_->publish(node_common::calibration_tf_static(given, camera_frame_, projector_frame_, depth_frame_));
    projector_info_pub_->publish(projector_info_);

    projector_sub_ = create_subscription<sensor_msgs::msg::Image>(
        "projector/image", rt::QoS().keep_last(2),
        [this](const std::shared_ptr<const sensor_msgs::msg::Image>& msg) { on_projector_image(msg); });
    const double period = lockstep_ ? lockstep_timeout_s_ : 1.0 / rate_hz_;
    timer_ = create_wall_timer(std::chrono::nanoseconds(static_cast<std::int64_t>(period * 1e9)), [this] { on_timer(); });
  }

  std::uint64_t steps() const { return steps_.load(); }

 private:
  void on_projector_image(const std::shared_ptr<const sensor_msgs::msg::Image>& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    cv::Mat bgr = conv::view(*msg);
    if (msg->encoding() == "rgb8") cv::cvtColor(bgr, bgr, cv::COLOR_RGB2BGR);
    else if (msg->encoding() != "bgr8") throw conv::ImageError("projector/image must be bgr8 or rgb8, got '" + msg->encoding() + "'");
    sim_->set_projector_image(bgr);
    // Lock-step: the pipeline answered the frame we are waiting for; take the next step now.
    if (lockstep_ && waiting_ && rt::Time::from_msg(msg->header().stamp()) == last_stamp_) {
      waiting_ = false;
      step_locked();
    }
  }

  void on_timer() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (lockstep_ && waiting_) {
      const double waited = static_cast<double>(rt::steady_now_ns() - last_step_ns_) * 1e-9;
      if (waited < lockstep_timeout_s_) return;
      ++timeouts_;
      logger().warn("lock-step: no answer to frame %llu within %.3f s; stepping on (%llu timeouts)",
                    static_cast<unsigned long long>(steps_.load()), lockstep_timeout_s_,
                    static_cast<unsigned long long>(timeouts_));
    }
    step_locked();
  }

  void step_locked() {
    if (max_steps_ > 0 && steps_.load() >= static_cast<std::uint64_t>(max_steps_)) return;
    if (steps_.load() == 0 && image_pub_->subscription_count() < static_cast<std::size_t>(wait_for_subscribers_)) return;
    const double t_s = static_cast<double>(steps_.load()) / rate_hz_;
    const SimFrame frame = sim_->step(t_s);
    const rt::Time sim_stamp{static_cast<std::int64_t>(std::llround(t_s * 1e9))};
    const rt::Time stamp = lockstep_ ? sim_stamp : now();
    const auto s = stamp.to_msg();
    if (clock_pub_) {
      rosgraph_msgs::msg::Clock c;
      c.clock(s);
      clock_pub_->publish(c);
    }
    tf2_msgs::msg::TFMessage tf;
    tf.transforms().push_back(stamped(frame.T_world_camera, world_frame_, camera_frame_ + gt_suffix_, s));
    tf.transforms().push_back(stamped(frame.T_world_projector, world_frame_, projector_frame_ + gt_suffix_, s));
    tf.transforms().push_back(stamped(frame.T_world_depth, world_frame_, depth_frame_ + gt_suffix_, s));
    tf_pub_->publish(tf);

    if (true_projector_info_pub_->subscription_count() > 0) {
      auto truth = std::make_unique<sensor_msgs::msg::CameraInfo>(
          node_common::camera_info_msg(frame.projector_intrinsics_true, projector_frame_ + gt_suffix_));
      truth->header().stamp(s);
      true_projector_info_pub_->publish(std::move(truth));
    }
    auto info = std::make_unique<sensor_msgs::msg::CameraInfo>(camera_info_);
    info->header().stamp(s);
    info_pub_->publish(std::move(info));
    if (publish_depth_ && !frame.depth_points_xyz.empty() && points_pub_->subscription_count() > 0) {
      auto cloud = conv::to_cloud_msg(frame.depth_points_xyz);
      cloud->header().stamp(s);
      cloud->header().frame_id(depth_frame_);
      points_pub_->publish(std::move(cloud));
    }
    cv::Mat shown = frame.image_bgr;
    if (occluded(t_s)) shown = cover_tags(frame);
    auto image = conv::to_image_msg(shown, "bgr8");
    image->header().stamp(s);
    image->header().frame_id(camera_frame_);
    last_stamp_ = stamp;
    last_step_ns_ = rt::steady_now_ns();
    waiting_ = true;
    image_pub_->publish(std::move(image));
    steps_.fetch_add(1);
  }

  bool occluded(double t_s) const {
    for (std::size_t i = 0; i + 1 < occlusion_s_.size(); i += 2) {
      if (t_s >= occlusion_s_[i] && t_s < occlusion_s_[i + 1]) return true;
    }
    return false;
  }

  // Covers every tag (with a margin for its white border) in a copy of the camera image with a
  // flat grey, as a hand or a passer-by would: the detector then finds nothing.
  cv::Mat cover_tags(const SimFrame& frame) const {
    cv::Mat out = frame.image_bgr.clone();
    const Eigen::Isometry3d T_camera_world = frame.T_world_camera.inverse();
    for (const auto& [id, corners] : sim_->tag_map()) {
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (const auto& c : corners) centre += c / 4.0;
      std::vector<cv::Point> quad;
      for (const auto& c : corners) {
        const auto uv = render::project(sim_->rig().truth.rgb_camera, T_camera_world * (centre + 1.4 * (c - centre)));
        if (uv) quad.emplace_back(static_cast<int>(std::lround(uv->x())), static_cast<int>(std::lround(uv->y())));
      }
      if (quad.size() == 4) cv::fillConvexPoly(out, quad, cv::Scalar(110, 110, 110));
    }
    return out;
  }

  std::vector<double> occlusion_s_;
  std::unique_ptr<SimRig> sim_;
  bool lockstep_ = false;
  double rate_hz_ = 30.0;
  double lockstep_timeout_s_ = 0.5;
  bool publish_depth_ = true;
  std::int64_t max_steps_ = 0;
  std::int64_t wait_for_subscribers_ = 0;
  std::string world_frame_, camera_frame_, depth_frame_, projector_frame_, gt_suffix_;
  sensor_msgs::msg::CameraInfo camera_info_, projector_info_;

  std::mutex mutex_;  // the sim and its GL context are used from one callback at a time
  std::atomic<std::uint64_t> steps_{0};
  std::uint64_t timeouts_ = 0;
  bool waiting_ = false;
  rt::Time last_stamp_;
  std::int64_t last_step_ns_ = 0;

  std::shared_ptr<rt::Publisher<sensor_msgs::msg::Image>> image_pub_;
  std::shared_ptr<rt::Publisher<sensor_msgs::msg::CameraInfo>> info_pub_, projector_info_pub_, true_projector_info_pub_;
  std::shared_ptr<rt::Publisher<sensor_msgs::msg::PointCloud2>> points_pub_;
  std::shared_ptr<rt::Publisher<tf2_msgs::msg::TFMessage>> tf_pub_, tf_static_pub_;
  std::shared_ptr<rt::Publisher<rosgraph_msgs::msg::Clock>> clock_pub_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::Image>> projector_sub_;
  std::shared_ptr<rt::Timer> timer_;
};

}  // namespace mpar::sim_rig

MPAR_REGISTER_COMPONENT(mpar::sim_rig::SimRigComponent)
