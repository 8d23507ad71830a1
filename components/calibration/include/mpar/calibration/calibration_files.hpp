// SPDX-License-Identifier: Apache-2.0
#pragma once

// Writers of the calibration files the pipeline reads: ROS camera_info YAML for camera and
// projector (read by planar_pose::load_camera_info) and camera_projector_extrinsics.yaml (read by
// planar_pose::load_rig_extrinsics). Each write is atomic (a temp file in the same folder, fsync,
// rename, fsync of the folder) and keeps the previous file as `<name>.bak`, so a failed or
// interrupted write never leaves a half-written calibration and a worse run can be undone.

#include <string>

#include <Eigen/Geometry>

#include <mpar/calibration/rig_solver.hpp>
#include <mpar/outcome/outcome.hpp>
#include <mpar/planar_pose/camera_info.hpp>

namespace mpar::calibration {

/// A camera_info for a solved device: plumb_bob D, R = identity, P = [K | 0] (monocular).
planar_pose::CameraInfo camera_info_of(const DeviceIntrinsics& device, const std::string& camera_name);

/// The other way: a loaded camera_info as the solver's and the check's device (plumb_bob, the
/// first five coefficients; R and P are not part of the model).
DeviceIntrinsics device_intrinsics_of(const planar_pose::CameraInfo& info);

/// The camera_info YAML text (image_width, image_height, camera_name, camera_matrix,
/// distortion_model, distortion_coefficients, rectification_matrix, projection_matrix), numbers
/// written so that they read back exactly. `header` lines are written first as `# ` comments.
std::string camera_info_yaml(const planar_pose::CameraInfo& info, const std::string& header = "");

/// The rig_extrinsics YAML text (parent_frame, child_frame, translation_m, rotation_xyzw).
std::string rig_extrinsics_yaml(const Eigen::Isometry3d& T_parent_child, const std::string& parent_frame,
                                const std::string& child_frame, const std::string& header = "");

/// Writes `text` to `path` atomically; an existing file is first copied to `<path>.bak`
/// (replacing an older backup). ok, or internal_error naming the step and errno when the folder
/// is missing or unwritable, the backup cannot be made, or a write/fsync/rename fails: then the
/// previous file is untouched and no temp file is left. Never throws.
Outcome write_file_atomically(const std::string& path, const std::string& text);

/// camera_info YAML of `info` to `path` (atomic, with backup). invalid_input when `info` does not
/// pass CameraInfo::validate (nothing is written); otherwise as write_file_atomically.
Outcome write_camera_info_yaml(const std::string& path, const planar_pose::CameraInfo& info,
                               const std::string& header = "");

/// camera_projector_extrinsics.yaml to `path` (atomic, with backup): T_camera_projector maps
/// projector optical frame coordinates into the camera optical frame. invalid_input for a
/// non-finite or non-rigid transform (nothing is written); otherwise as write_file_atomically.
Outcome write_rig_extrinsics_yaml(const std::string& path, const Eigen::Isometry3d& T_camera_projector,
                                  const std::string& header = "",
                                  const std::string& parent_frame = "camera_optical_frame",
                                  const std::string& child_frame = "projector_optical_frame");

}  // namespace mpar::calibration
