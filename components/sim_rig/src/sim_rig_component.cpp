// SPDX-License-Identifier: Apache-2.0
// sim_rig component: the simulated camera–projector–depth rig as a node speaking the same
// topics as hardware. Closed loop: the camera sees the scene lit by the projector/image frames on
// the wall during its exposure (the time model: SimRig, ProjectorTimeline).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <mutex>

#include <opencv2/imgproc.hpp>

#include <mpar/conversions/geometry.hpp>
#include <mpar/conversions/image.hpp>
#include <mpar/conversions/point_cloud.hpp>
#include <mpar/msgs/mpar_msgs/ProjectorShown.hpp>
#include <mpar/msgs/nav_msgs/Odometry.hpp>
#include <mpar/msgs/rosgraph_msgs/Clock.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/sensor_msgs/Imu.hpp>
#include <mpar/msgs/sensor_msgs/PointCloud2.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/node_common/camera_info_msg.hpp>
#include <mpar/node_common/settings_parameters.hpp>
#include <mpar/node_common/sim_calibration_msgs.hpp>
#include <mpar/planar_pose/camera_info.hpp>
#include <mpar/planar_pose/rig_extrinsics.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/sim_rig/motion_sensors.hpp>
#include <mpar/sim_rig/node_settings.hpp>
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

std::int64_t to_ns(double t_s) { return static_cast<std::int64_t>(std::llround(t_s * 1e9)); }

geometry_msgs::msg::Vector3 vector_msg(const Eigen::Vector3d& v) {
  geometry_msgs::msg::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

geometry_msgs::msg::Quaternion quaternion_msg(const Eigen::Quaterniond& q) {
  geometry_msgs::msg::Quaternion m;
  m.x(q.x());
  m.y(q.y());
  m.z(q.z());
  m.w(q.w());
  return m;
}

}  // namespace

class SimRigComponent : public rt::Node {
 public:
  explicit SimRigComponent(const rt::NodeOptions& options)
      : rt::Node(options),
        settings_(*this, sim_rig_node_parameters()),
        renderer_settings_(*this, render::renderer_parameters(), "renderer.") {
    const SimRigNodeSettings s = settings_.current();
    live_ = s;
    const std::string scene_file = rt::resolve_share_path(s.scene_file);
    const std::string rig_file = rt::resolve_share_path(s.rig_file);
    lockstep_ = s.mode == StepMode::lockstep;
    publish_depth_ = s.publish_depth;
    wait_for_subscribers_ = s.wait_for_subscribers;
    world_frame_ = s.world_frame;
    camera_frame_ = s.camera_frame;
    depth_frame_ = s.depth_frame;
    projector_frame_ = s.projector_frame;
    gt_suffix_ = s.ground_truth_suffix;
    odom_frame_ = s.odom_frame;
    base_frame_ = s.base_frame;
    camera_timing_ = s.camera_timing();
    processing_delay_s_ = s.processing_delay_s;
    shown_samples_ = static_cast<int>(s.shown_samples);

    SimRigOptions sim_options;
    sim_options.renderer = renderer_settings_.current();
    sim_options.render_depth = publish_depth_;
    sim_options.camera = camera_timing_;
    sim_options.projector = s.projector_timing();
    sim_ = SimRig::from_files(scene_file, rig_file, sim_options);
    logger().info(
        "scene %s, rig %s, renderer %s, %s at %.1f Hz; exposure %.4f s (%d samples), transfer %.4f s, "
        "projector %.1f Hz + %.4f s lag%s",
        scene_file.c_str(), rig_file.c_str(), sim_->renderer_description().c_str(),
        lockstep_ ? "lock-step" : "real time", s.rate_hz, camera_timing_.exposure_s, camera_timing_.exposure_samples,
        camera_timing_.transfer_delay_s, s.projector_refresh_hz, s.display_lag_s,
        lockstep_ ? "" : " (processing_delay_s unused: arrival times count)");
    // Odometry and IMU of the robot base exist when the trajectory moves the base.
    if (sim_->rig().trajectory.anchor == TrajectoryAnchor::base) {
      motion_sensors_ = std::make_unique<MotionSensorModel>(sim_->rig().odometry, sim_->rig().imu, sim_->rig().seed,
                                                            sim_->trajectory());
    }
    RigCalibration given = sim_->rig().given;
    camera_info_ = node_common::camera_info_msg(given.rgb_camera, camera_frame_);
    projector_info_ = node_common::camera_info_msg(given.projector, projector_frame_);
    if (!s.given_calibration_dir.empty()) tell_calibration_files(s.given_calibration_dir, given);

    image_pub_ = create_publisher<sensor_msgs::msg::Image>("camera/image_raw", rt::QoS().keep_last(5));
    info_pub_ = create_publisher<sensor_msgs::msg::CameraInfo>("camera/camera_info", rt::QoS().keep_last(5));
    projector_info_pub_ =
        create_publisher<sensor_msgs::msg::CameraInfo>("projector/camera_info", rt::QoS::transient_local());
    // The projector's true intrinsics of each step (they drift with distance, paper 4.3.2).
    true_projector_info_pub_ =
        create_publisher<sensor_msgs::msg::CameraInfo>("ground_truth/projector/camera_info", rt::QoS().keep_last(50));
    points_pub_ = create_publisher<sensor_msgs::msg::PointCloud2>("camera/depth/points", rt::QoS().keep_last(5));
    tf_pub_ = create_publisher<tf2_msgs::msg::TFMessage>("tf", rt::QoS().keep_last(100));
    tf_static_pub_ = create_publisher<tf2_msgs::msg::TFMessage>("tf_static", rt::QoS::transient_local());
    if (lockstep_) clock_pub_ = create_publisher<rosgraph_msgs::msg::Clock>("/clock", rt::QoS().keep_last(10));
    // Photon-time ground truth: each projector frame's interval on the wall (debug output).
    shown_pub_ =
        create_publisher<mpar_msgs::msg::ProjectorShown>("ground_truth/projector/shown", rt::QoS().keep_last(50));
    if (motion_sensors_) {
      odom_pub_ = create_publisher<nav_msgs::msg::Odometry>("odom", rt::QoS().keep_last(100));
      imu_pub_ = create_publisher<sensor_msgs::msg::Imu>("imu", rt::QoS().keep_last(200));
    }

    // The calibration the pipeline is given, latched, and where the camera sits on the base.
    auto tf_static = node_common::calibration_tf_static(given, camera_frame_, projector_frame_, depth_frame_);
    tf_static.transforms().push_back(stamped(sim_->rig().T_base_camera, base_frame_, camera_frame_,
                                             tf_static.transforms().front().header().stamp()));
    tf_static_pub_->publish(tf_static);
    projector_info_pub_->publish(projector_info_);

    projector_sub_ = create_subscription<sensor_msgs::msg::Image>(
        "projector/image", rt::QoS().keep_last(2),
        [this](const std::shared_ptr<const sensor_msgs::msg::Image>& msg) { on_projector_image(msg); });
    timer_ = make_timer(s);
    // Real time: the IMU's rate paces odometry and IMU output (lock-step publishes them per step).
    if (motion_sensors_ && !lockstep_) {
      const auto period = std::chrono::nanoseconds(to_ns(1.0 / sim_->rig().imu.rate_hz));
      sensor_timer_ = create_wall_timer(period, [this] {
        std::lock_guard<std::mutex> lock(mutex_);
        if (started_) publish_motion_sensors(sim_now_s());
      });
    }
    // rate_hz, lockstep_timeout_s, max_steps and occlusion_intervals_s apply from the next step;
    // a new period re-arms the timer.
    settings_.on_change([this](const SimRigNodeSettings& next) {
      bool new_period = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        new_period = timer_period_s(next) != timer_period_s(live_);
        if (next.rate_hz != live_.rate_hz && steps_.load() > 0) {
          // The next step comes one new period after the last one: sim time stays monotonic.
          base_step_ = steps_.load() - 1;
          base_time_s_ = last_t_s_;
        }
        live_ = next;
      }
      // Outside mutex_: the executor may hold the node's timer list while on_timer waits for it.
      if (new_period) timer_->set_period(timer_period(next));
    });
  }

  std::uint64_t steps() const { return steps_.load(); }

 private:
  // Real time steps at rate_hz; lock-step wakes every lockstep_timeout_s to step past a missing answer.
  double timer_period_s(const SimRigNodeSettings& s) const {
    return lockstep_ ? s.lockstep_timeout_s : 1.0 / s.rate_hz;
  }

  std::chrono::nanoseconds timer_period(const SimRigNodeSettings& s) const {
    return std::chrono::nanoseconds(static_cast<std::int64_t>(timer_period_s(s) * 1e9));
  }

  // The calibration files stand in for the rig file's given calibration (what a driver would
  // publish from them); sizes must be the rig's, since the sim renders at the true ones.
  void tell_calibration_files(const std::string& dir, RigCalibration& given) {
    const auto camera = planar_pose::load_camera_info(dir + "/camera.yaml");
    const auto projector = planar_pose::load_camera_info(dir + "/projector.yaml");
    const auto extrinsics = planar_pose::load_rig_extrinsics(dir + "/camera_projector_extrinsics.yaml");
    auto check_size = [&](const planar_pose::CameraInfo& c, const render::PinholeIntrinsics& rig, const char* file) {
      if (c.width_px != rig.width || c.height_px != rig.height)
        throw std::invalid_argument("given_calibration_dir: " + dir + "/" + file + " is " + std::to_string(c.width_px) +
                                    "x" + std::to_string(c.height_px) + " px, the simulated device " +
                                    std::to_string(rig.width) + "x" + std::to_string(rig.height));
    };
    check_size(camera, given.rgb_camera, "camera.yaml");
    check_size(projector, given.projector, "projector.yaml");
    camera_info_ = node_common::to_camera_info_msg(camera, camera_frame_);
    projector_info_ = node_common::to_camera_info_msg(projector, projector_frame_);
    given.T_camera_projector = extrinsics.T_parent_child;
    logger().info("telling the pipeline the calibration in %s (the sim renders with the true one)", dir.c_str());
  }

  std::shared_ptr<rt::Timer> make_timer(const SimRigNodeSettings& s) {
    return create_wall_timer(timer_period(s), [this] { on_timer(); });
  }

  void on_projector_image(const std::shared_ptr<const sensor_msgs::msg::Image>& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    cv::Mat bgr = conv::view(*msg);
    if (msg->encoding() == "rgb8")
      cv::cvtColor(bgr, bgr, cv::COLOR_RGB2BGR);
    else if (msg->encoding() != "bgr8")
      throw conv::ImageError("projector/image must be bgr8 or rgb8, got '" + msg->encoding() + "'");
    const rt::Time stamp = rt::Time::from_msg(msg->header().stamp());
    // Lock-step: the answer to the frame stamped t counts as published t + exposure / 2 + transfer +
    // processing later; real time: when it arrived. Never before what was already rendered or
    // submitted (a late answer after a timeout, a frame with an old stamp).
    double published_s = lockstep_ ? stamp.seconds() + 0.5 * camera_timing_.exposure_s +
                                         camera_timing_.transfer_delay_s + processing_delay_s_
                                   : (started_ ? sim_now_s() : 0.0);
    published_s = std::max({published_s, newest_rendered_s_, sim_->projector_timeline().last_published_s()});
    const std::uint64_t key = next_key_++;
    const SubmitResult r = sim_->submit_projector_image(key, bgr, published_s);
    if (r.replaced_key) shown_headers_.erase(*r.replaced_key);
    shown_headers_[key] = msg->header().stamp();
    // Bounded even if intervals were forgotten unreported: keys older than the timeline's are gone.
    while (shown_headers_.size() > 1 && !sim_->projector_timeline().holds(shown_headers_.begin()->first))
      shown_headers_.erase(shown_headers_.begin());
    // Lock-step: the pipeline answered the frame we are waiting for; take the next step now.
    if (lockstep_ && waiting_ && stamp == last_stamp_) {
      waiting_ = false;
      step_locked();
    }
  }

  // Real time: sim time since the first step, offset so that the first frame's exposure is
  // centred on 0 (its tick came exposure / 2 + transfer after that).
  double sim_now_s() const {
    return static_cast<double>(rt::steady_now_ns() - start_steady_ns_) * 1e-9 + realtime_offset_s();
  }
  double realtime_offset_s() const { return 0.5 * camera_timing_.exposure_s + camera_timing_.transfer_delay_s; }
  // The stamp of sim time t_s: sim time itself in lock-step, the ROS time of it in real time.
  rt::Time stamp_of(double t_s) const { return rt::Time{(lockstep_ ? 0 : start_stamp_ns_) + to_ns(t_s)}; }

  void publish_shown(double now_s) {
    const std::vector<ShownInterval> finished = sim_->take_shown(now_s);
    const bool wanted = shown_pub_->subscription_count() > 0;
    for (const ShownInterval& iv : finished) {
      const auto header = shown_headers_.find(iv.key);
      if (wanted && header != shown_headers_.end()) {
        auto m = std::make_unique<mpar_msgs::msg::ProjectorShown>();
        m->header().stamp(header->second);
        m->header().frame_id(world_frame_);
        m->shown_from(stamp_of(iv.shown_from_s).to_msg());
        m->shown_until(stamp_of(iv.shown_until_s).to_msg());
        m->published(stamp_of(iv.published_s).to_msg());
        m->phase(sim_->trajectory().phase(iv.shown_from_s));
        const double span_s = iv.shown_until_s - iv.shown_from_s;
        for (int i = 0; i < shown_samples_; ++i) {
          const double t = shown_samples_ == 1 ? iv.shown_from_s + 0.5 * span_s
                                               : iv.shown_from_s + span_s * i / (shown_samples_ - 1);
          Eigen::Isometry3d T_wc, T_wd, T_wp;
          sim_->true_poses(t, T_wc, T_wd, T_wp);
          m->sample_times().push_back(stamp_of(t).to_msg());
          m->world_projector().push_back(conv::to_pose_msg(T_wp));
        }
        // One focal length per interval: the one in effect at its middle (it drifts with distance).
        const render::PinholeIntrinsics k = sim_->true_projector_intrinsics(iv.shown_from_s + 0.5 * span_s);
        m->fx_px(k.fx);
        m->fy_px(k.fy);
        shown_pub_->publish(std::move(m));
      }
      if (header != shown_headers_.end()) shown_headers_.erase(header);
    }
  }

  // Odometry and IMU readings stamped up to sim time t_s.
  void publish_motion_sensors(double t_s) {
    if (!motion_sensors_) return;
    for (const OdometrySample& o : motion_sensors_->odometry_until(t_s)) {
      auto m = std::make_unique<nav_msgs::msg::Odometry>();
      m->header().stamp(stamp_of(o.stamp_s).to_msg());
      m->header().frame_id(odom_frame_);
      m->child_frame_id(base_frame_);
      m->pose().pose(conv::to_pose_msg(o.T_odom_base));
      m->pose().covariance(o.pose_covariance);
      m->twist().twist().linear(vector_msg(o.linear_base_mps));
      m->twist().twist().angular(vector_msg(o.angular_base_rps));
      m->twist().covariance(o.twist_covariance);
      odom_pub_->publish(std::move(m));
    }
    for (const ImuSample& i : motion_sensors_->imu_until(t_s)) {
      auto m = std::make_unique<sensor_msgs::msg::Imu>();
      m->header().stamp(stamp_of(i.stamp_s).to_msg());
      m->header().frame_id(base_frame_);
      m->orientation(quaternion_msg(i.q_odom_base));
      m->angular_velocity(vector_msg(i.angular_base_rps));
      m->angular_velocity_covariance(i.angular_velocity_covariance);
      m->linear_acceleration(vector_msg(i.linear_accel_base_mps2));
      m->linear_acceleration_covariance(i.linear_acceleration_covariance);
      imu_pub_->publish(std::move(m));
    }
  }

  void on_timer() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (lockstep_ && waiting_) {
      const double waited = static_cast<double>(rt::steady_now_ns() - last_step_ns_) * 1e-9;
      if (waited < live_.lockstep_timeout_s) return;
      ++timeouts_;
      logger().warn("lock-step: no answer to frame %llu within %.3f s; stepping on (%llu timeouts)",
                    static_cast<unsigned long long>(steps_.load()), live_.lockstep_timeout_s,
                    static_cast<unsigned long long>(timeouts_));
    }
    step_locked();
  }

  void step_locked() {
    if (live_.max_steps > 0 && steps_.load() >= static_cast<std::uint64_t>(live_.max_steps)) return;
    if (steps_.load() == 0 && image_pub_->subscription_count() < static_cast<std::size_t>(wait_for_subscribers_))
      return;
    const bool first = !started_;
    if (first) {
      // Real time: sim time 0 is the first frame's mid-exposure, its ROS time start_stamp_ns_.
      start_steady_ns_ = rt::steady_now_ns();
      start_stamp_ns_ = now().ns - to_ns(realtime_offset_s());
      started_ = true;
    }
    // Lock-step: k / rate_hz. Real time: the exposure that ended transfer_delay_s before now.
    const double t_s = lockstep_ ? step_time_s(steps_.load(), base_step_, base_time_s_, live_.rate_hz)
                       : first   ? 0.0
                                 : std::max(last_t_s_, sim_now_s() - realtime_offset_s());
    const SimFrame frame = sim_->step(t_s);
    newest_rendered_s_ = std::max(newest_rendered_s_, frame.sample_times_s.back());
    const rt::Time stamp = stamp_of(t_s);
    const auto s = stamp.to_msg();
    if (clock_pub_) {
      // Sim time when the camera delivers the frame (the stamp without exposure and transfer).
      rosgraph_msgs::msg::Clock c;
      c.clock(stamp_of(frame.available_s).to_msg());
      clock_pub_->publish(c);
    }
    publish_shown(lockstep_ ? newest_rendered_s_ : sim_now_s());
    if (lockstep_) publish_motion_sensors(frame.available_s);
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
    if (live_.occluded(t_s)) shown = cover_tags(frame);
    auto image = conv::to_image_msg(shown, "bgr8");
    image->header().stamp(s);
    image->header().frame_id(camera_frame_);
    last_stamp_ = stamp;
    last_t_s_ = t_s;
    last_step_ns_ = rt::steady_now_ns();
    waiting_ = true;
    image_pub_->publish(std::move(image));
    steps_.fetch_add(1);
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

  node_common::SettingsParameters<SimRigNodeSettings> settings_;
  node_common::SettingsParameters<render::RendererSettings> renderer_settings_;
  std::unique_ptr<SimRig> sim_;
  bool lockstep_ = false;
  bool publish_depth_ = true;
  std::int64_t wait_for_subscribers_ = 0;
  std::string world_frame_, camera_frame_, depth_frame_, projector_frame_, gt_suffix_, odom_frame_, base_frame_;
  CameraTiming camera_timing_;
  double processing_delay_s_ = 0.0;
  int shown_samples_ = 5;
  std::unique_ptr<MotionSensorModel> motion_sensors_;
  sensor_msgs::msg::CameraInfo camera_info_, projector_info_;

  std::mutex mutex_;             // the sim and its GL context are used from one callback at a time; guards live_
  SimRigNodeSettings live_;      // the live fields are read per step
  std::uint64_t base_step_ = 0;  // steps from base_step_ on are 1 / rate_hz apart from base_time_s_
  double base_time_s_ = 0.0;
  double last_t_s_ = 0.0;
  std::atomic<std::uint64_t> steps_{0};
  std::uint64_t timeouts_ = 0;
  bool waiting_ = false;
  rt::Time last_stamp_;
  std::int64_t last_step_ns_ = 0;
  bool started_ = false;                                                  // the first step was taken
  std::int64_t start_steady_ns_ = 0;                                      // real time: steady clock at the first step
  std::int64_t start_stamp_ns_ = 0;                                       // real time: ROS time of sim time 0
  double newest_rendered_s_ = -1e300;                                     // the latest sample time rendered
  std::uint64_t next_key_ = 0;                                            // names the submitted projector frames
  std::map<std::uint64_t, builtin_interfaces::msg::Time> shown_headers_;  // key -> the image's stamp

  std::shared_ptr<rt::Publisher<sensor_msgs::msg::Image>> image_pub_;
  std::shared_ptr<rt::Publisher<sensor_msgs::msg::CameraInfo>> info_pub_, projector_info_pub_, true_projector_info_pub_;
  std::shared_ptr<rt::Publisher<sensor_msgs::msg::PointCloud2>> points_pub_;
  std::shared_ptr<rt::Publisher<tf2_msgs::msg::TFMessage>> tf_pub_, tf_static_pub_;
  std::shared_ptr<rt::Publisher<rosgraph_msgs::msg::Clock>> clock_pub_;
  std::shared_ptr<rt::Publisher<mpar_msgs::msg::ProjectorShown>> shown_pub_;
  std::shared_ptr<rt::Publisher<nav_msgs::msg::Odometry>> odom_pub_;
  std::shared_ptr<rt::Publisher<sensor_msgs::msg::Imu>> imu_pub_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::Image>> projector_sub_;
  std::shared_ptr<rt::Timer> timer_, sensor_timer_;
};

}  // namespace mpar::sim_rig

MPAR_REGISTER_COMPONENT(mpar::sim_rig::SimRigComponent)
