// SPDX-License-Identifier: Apache-2.0
#include "mpar/node_common/pose_prediction_input.hpp"

#include <cmath>

#include <mpar/conversions/geometry.hpp>
#include <mpar/runtime/component.hpp>

namespace mpar::node_common {
namespace {

namespace pp = pose_prediction;
namespace C = mpar_msgs::msg::TrackingStatus_Constants;

Eigen::Vector3d vec(const geometry_msgs::msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

PosePredictionInput::PosePredictionInput(rt::Node& node, std::mutex& mutex)
    : node_(node),
      mutex_(mutex),
      timing_parameters_(node, projection_planar::photon_timing_parameters(), "prediction."),
      settings_(timing_parameters_.current()),
      log_(node.logger()) {
  // Declared in every mode so that a parameter file names the same parameters whatever the mode.
  predictor_parameters_ =
      std::make_unique<SettingsParameters<pp::PredictorSettings>>(node, pp::predictor_parameters(), "prediction.");
  if (!settings_.latency_file.empty()) {
    const std::string file = rt::resolve_share_path(settings_.latency_file);
    settings_.publish_to_photon_s = projection_planar::load_publish_to_photon_s(file);
    node.logger().info("display latency %.1f ms from %s", settings_.publish_to_photon_s * 1e3, file.c_str());
  }
  if (!enabled()) return;
  predictor_ = std::make_unique<pp::PosePredictor>(predictor_parameters_->current());
  if (settings_.latency_file.empty() && settings_.publish_to_photon_s == 0.0)
    node.logger().warn(
        "prediction: no display latency measured (prediction.latency_file empty, "
        "publish_to_photon_s 0): predicting to the publish time only; run latency_calibration");
  node.logger().info(
      "predicting the pose to photon time (%s): display latency %.1f ms, pipeline at least %.1f ms",
      settings_.mode == projection_planar::PredictionMode::odometry ? "vision + odometry" : "vision only",
      settings_.publish_to_photon_s * 1e3, settings_.min_pipeline_latency_s * 1e3);
  if (settings_.mode != projection_planar::PredictionMode::odometry) return;
  // Robot stacks publish odometry reliable or best effort: a best-effort subscription takes both.
  odom_sub_ = node.create_subscription<nav_msgs::msg::Odometry>(
      "odom", rt::QoS::sensor_data().keep_last(20),
      [this](const std::shared_ptr<const nav_msgs::msg::Odometry>& m) { on_odometry(*m); });
  imu_sub_ = node.create_subscription<sensor_msgs::msg::Imu>(
      "imu", rt::QoS::sensor_data().keep_last(40),
      [this](const std::shared_ptr<const sensor_msgs::msg::Imu>& m) { on_imu(*m); });
  tf_static_sub_ = node.create_subscription<tf2_msgs::msg::TFMessage>(
      "tf_static", rt::QoS::transient_local().keep_last(10),
      [this](const std::shared_ptr<const tf2_msgs::msg::TFMessage>& m) { on_tf_static(*m); });
}

void PosePredictionInput::on_pose(const mpar_msgs::msg::TrackingStatus& msg, const projection_planar::PoseInput& pose) {
  if (!predictor_) return;
  if (msg.state() == C::STATE_LOST || !pose.outcome.usable()) {
    predictor_->reset();
    interval_.reset();
    return;
  }
  interval_.add(pose.stamp_s);
  pp::VisionSample v;
  v.stamp_s = pose.stamp_s;
  v.T_world_camera = conv::from_pose_msg(msg.world_camera());
  // The camera -> projector of the tracker's own result: prediction moves the camera, the
  // projector follows rigidly.
  T_camera_projector_ = v.T_world_camera.inverse() * pose.T_world_projector;
  const Outcome o = predictor_->add_vision(v, node_.now().seconds());
  if (!o.ok()) log_.warn("vision", "prediction: pose/tracking sample refused: " + o.to_string());
}

FramePose PosePredictionInput::frame_pose(const projection_planar::PoseInput& measured, double now_s) {
  FramePose fp;
  fp.pose = measured;
  const double interval_s = settings_.frame_interval_s > 0.0 ? settings_.frame_interval_s : interval_.interval_s();
  fp.photon = projection_planar::expected_photon_time(settings_, measured.stamp_s, now_s, interval_s);
  if (!predictor_ || !measured.valid || !measured.outcome.usable()) return fp;
  const pp::Prediction p =
      predictor_->predict_projector(fp.photon.middle_s, fp.photon.published_s, T_camera_projector_);
  fp.source = p.source;
  fp.horizon_s = p.horizon_s;
  if (!p.outcome.usable()) {
    // No prediction within the bounds: the fail-safe shows its dark frame rather than a guess.
    fp.pose.outcome = Outcome::failure(p.outcome.code, "prediction: " + p.outcome.detail);
    return fp;
  }
  if (p.outcome.code == Code::degraded) log_.warn("degraded", "prediction: " + p.outcome.detail);
  fp.pose.T_world_projector = p.T_world_camera;
  fp.position_sigma_m = std::sqrt(std::max(0.0, p.covariance.bottomRightCorner<3, 3>().trace()));
  return fp;
}

void PosePredictionInput::fill_timing(const FramePose& fp, mpar_msgs::msg::ProjectorFrameTiming& msg) {
  namespace T = mpar_msgs::msg::ProjectorFrameTiming_Constants;
  msg.photon_time(rt::Time{static_cast<std::int64_t>(std::llround(fp.photon.middle_s * 1e9))}.to_msg());
  msg.world_projector(conv::to_pose_msg(fp.pose.T_world_projector));
  msg.source(fp.source == pp::PredictionSource::odometry ? T::SOURCE_ODOMETRY
             : fp.source == pp::PredictionSource::vision ? T::SOURCE_VISION
                                                         : T::SOURCE_NONE);
  msg.prediction_horizon_s(fp.horizon_s);
  msg.position_sigma_m(fp.position_sigma_m);
  msg.publish_to_photon_s(fp.photon.middle_s - fp.photon.published_s);
}

void PosePredictionInput::on_odometry(const nav_msgs::msg::Odometry& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (msg.child_frame_id() != settings_.base_frame) {
    log_.warn("odom_frame", "odom: child_frame_id '" + msg.child_frame_id() + "' is not prediction.base_frame '" +
                                settings_.base_frame + "': sample ignored");
    return;
  }
  if (!have_base_camera_) {
    log_.warn("odom_extrinsics", "odom: no tf_static " + settings_.base_frame + " -> " + settings_.camera_frame +
                                     " yet: odometry not used (vision-only prediction)");
    return;
  }
  pp::OdometrySample s;
  s.stamp_s = rt::Time::from_msg(msg.header().stamp()).seconds();
  s.T_odom_base = conv::from_pose_msg(msg.pose().pose());
  s.linear_base_mps = vec(msg.twist().twist().linear());
  s.angular_base_rps = vec(msg.twist().twist().angular());
  const Outcome o = predictor_->add_odometry(s, node_.now().seconds());
  if (!o.ok()) log_.warn("odom", "odom: " + o.to_string());
}

void PosePredictionInput::on_imu(const sensor_msgs::msg::Imu& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!msg.header().frame_id().empty() && msg.header().frame_id() != settings_.base_frame) {
    log_.warn("imu_frame", "imu: frame_id '" + msg.header().frame_id() + "' is not prediction.base_frame '" +
                               settings_.base_frame + "' (the IMU is taken in base axes): sample ignored");
    return;
  }
  pp::ImuSample s;
  s.stamp_s = rt::Time::from_msg(msg.header().stamp()).seconds();
  s.angular_base_rps = vec(msg.angular_velocity());
  s.linear_accel_base_mps2 = vec(msg.linear_acceleration());
  const Outcome o = predictor_->add_imu(s, node_.now().seconds());
  if (!o.ok()) log_.warn("imu", "imu: " + o.to_string());
}

void PosePredictionInput::on_tf_static(const tf2_msgs::msg::TFMessage& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& t : msg.transforms()) {
    if (t.header().frame_id() != settings_.base_frame || t.child_frame_id() != settings_.camera_frame) continue;
    const Eigen::Isometry3d T = conv::from_transform_msg(t.transform());
    if (!T.matrix().allFinite()) {
      log_.warn("tf_static",
                "tf_static " + settings_.base_frame + " -> " + settings_.camera_frame + " is not finite: ignored");
      continue;
    }
    predictor_->set_T_base_camera(T);
    if (!have_base_camera_)
      node_.logger().info("odometry fusion: %s -> %s from tf_static", settings_.base_frame.c_str(),
                          settings_.camera_frame.c_str());
    have_base_camera_ = true;
  }
}

}  // namespace mpar::node_common
