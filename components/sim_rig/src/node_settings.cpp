// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/node_settings.hpp>

namespace mpar::sim_rig {

const params::Table<SimRigNodeSettings>& sim_rig_node_parameters() {
  using S = SimRigNodeSettings;
  static const params::Table<S> table = {
      params::field("scene_file", &S::scene_file, "",
                    "scene YAML (planes, boxes, tags, meshes); relative: the share directory"),
      params::field("rig_file", &S::rig_file, "",
                    "rig YAML (calibration, lighting, noise, trajectory, seed); relative: the share directory"),
      params::choice("mode", &S::mode, {{"realtime", StepMode::realtime}, {"lockstep", StepMode::lockstep}},
                     "realtime: step at rate_hz; lockstep: step when the pipeline answered the last frame"),
      params::field("rate_hz", &S::rate_hz, "Hz",
                    "steps per second of sim time (and of wall time in realtime); changes from the next step")
          .range(0.1, 1000.0)
          .live(),
      params::field("lockstep_timeout_s", &S::lockstep_timeout_s, "s",
                    "lockstep: step anyway (and count a timeout) after waiting this long for the answer")
          .range(0.001, 60.0)
          .live(),
      params::field("publish_depth", &S::publish_depth, "", "render the depth camera and publish camera/depth/points"),
      params::field("max_steps", &S::max_steps, "", "stop stepping after this many steps (0 = no limit)")
          .at_least(0)
          .live(),
      params::field("wait_for_subscribers", &S::wait_for_subscribers, "",
                    "hold the first step until camera/image_raw has this many subscriptions (0 = do not wait)")
          .at_least(0),
      params::field("world_frame", &S::world_frame, "", "parent frame of the ground-truth tf"),
      params::field("camera_frame", &S::camera_frame, "", "RGB camera optical frame (images, camera_info, tf_static)"),
      params::field("depth_frame", &S::depth_frame, "", "depth camera optical frame (points, tf_static)"),
      params::field("projector_frame", &S::projector_frame, "", "projector optical frame (camera_info, tf_static)"),
      params::field("ground_truth_suffix", &S::ground_truth_suffix, "",
                    "appended to the frame names of the ground-truth tf (world -> <frame><suffix>)"),
      params::field(
          "given_calibration_dir", &S::given_calibration_dir, "",
          "camera.yaml, projector.yaml, camera_projector_extrinsics.yaml told to the pipeline instead of the rig "
          "file's given_calibration (empty: the rig file's)"),
      params::field("occlusion_intervals_s", &S::occlusion_intervals_s, "s",
                    "[start, end, ...] sim-time intervals in which the tags are covered in the camera image")
          .at_least(0.0)
          .live(),
      params::field("camera_exposure_s", &S::camera_exposure_s, "s",
                    "camera exposure; the stamp is its middle; 0 = instantaneous; at most 1 / rate_hz")
          .range(0.0, 1.0),
      params::field("exposure_samples", &S::exposure_samples, "",
                    "renders averaged over the exposure (motion blur; render cost scales with it)")
          .range(1, 64),
      params::field("transfer_delay_s", &S::transfer_delay_s, "s",
                    "end of exposure -> camera/image_raw published (lockstep: in sim time; realtime: the "
                    "exposure ends this long before the timer tick)")
          .range(0.0, 1.0),
      params::field("projector_refresh_hz", &S::projector_refresh_hz, "Hz",
                    "projector refresh: a frame is latched at the first k / refresh_hz at or after it is published")
          .range(1.0, 1000.0),
      params::field("display_lag_s", &S::display_lag_s, "s", "latch -> light on the wall").range(0.0, 1.0),
      params::field("processing_delay_s", &S::processing_delay_s, "s",
                    "lockstep: modelled pipeline time from the camera frame's publish to the projector frame's "
                    "publish (realtime: the arrival time counts)")
          .range(0.0, 1.0),
      params::field("shown_samples", &S::shown_samples, "",
                    "true T_world_projector poses per ground_truth/projector/shown interval (1: its middle; "
                    "else evenly from shown_from to shown_until)")
          .range(1, 100),
      params::field("odom_frame", &S::odom_frame, "", "header.frame_id of odom (rig trajectory anchored at base)"),
      params::field("base_frame", &S::base_frame, "",
                    "child frame of odom, frame of imu, tf_static parent of camera_frame"),
  };
  return table;
}

bool SimRigNodeSettings::occluded(double t_s) const {
  for (std::size_t i = 0; i + 1 < occlusion_intervals_s.size(); i += 2) {
    if (t_s >= occlusion_intervals_s[i] && t_s < occlusion_intervals_s[i + 1]) return true;
  }
  return false;
}

void SimRigNodeSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(sim_rig_node_parameters(), *this);
  const std::string values = params::to_string(params::Value(occlusion_intervals_s));
  if (occlusion_intervals_s.size() % 2 != 0) {
    errors.push_back("occlusion_intervals_s = " + values + ": must hold [start, end] pairs (got " +
                     std::to_string(occlusion_intervals_s.size()) + " values)");
  }
  for (std::size_t i = 0; i + 1 < occlusion_intervals_s.size(); i += 2) {
    if (!(occlusion_intervals_s[i] < occlusion_intervals_s[i + 1])) {
      errors.push_back("occlusion_intervals_s = " + values + ": interval " + std::to_string(i / 2) +
                       " must have start < end");
    }
  }
  if (camera_exposure_s * rate_hz > 1.0 + 1e-9) {
    errors.push_back(
        "camera_exposure_s = " + params::to_string(params::Value(camera_exposure_s)) +
        ": must be at most one frame period, 1 / rate_hz = " + params::to_string(params::Value(1.0 / rate_hz)) + " s");
  }
  params::throw_if_any(source, errors);
}

double step_time_s(std::uint64_t step, std::uint64_t base_step, double base_time_s, double rate_hz) {
  return base_time_s + static_cast<double>(step - base_step) / rate_hz;
}

}  // namespace mpar::sim_rig
