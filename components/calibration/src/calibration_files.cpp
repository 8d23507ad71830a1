// SPDX-License-Identifier: Apache-2.0
#include "mpar/calibration/calibration_files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace mpar::calibration {

namespace {

// The shortest %g form that reads back to the same double, so a round trip is exact.
std::string number(double v) {
  char buffer[40];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, v);
    if (std::strtod(buffer, nullptr) == v) break;
  }
  std::string s = buffer;
  // YAML reads "1" as an integer, which the loaders accept, but a float is what it is.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string list(const std::vector<double>& values) {
  std::string s = "[";
  for (std::size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + number(values[i]);
  return s + "]";
}

template <class M>
std::string matrix(const char* key, const M& m) {
  std::vector<double> data;
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) data.push_back(m(r, c));
  return std::string(key) + ":\n  rows: " + std::to_string(m.rows()) + "\n  cols: " + std::to_string(m.cols()) +
         "\n  data: " + list(data) + "\n";
}

std::string comment(const std::string& header) {
  if (header.empty()) return "";
  std::string out;
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);) out += line.empty() ? "#\n" : "# " + line + "\n";
  return out;
}

std::string errno_text(const std::string& what, const std::string& path) {
  return what + " " + path + ": " + std::strerror(errno);
}

// Writes all of `text` to a new temp file next to `target`, fsyncs and closes it. Empty on
// success (the temp path in `temp`), else the failure.
std::string write_temp(const std::string& target, const std::string& text, std::string& temp) {
  std::string pattern = target + ".tmp.XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) return errno_text("cannot create a temp file for", target);
  temp = name.data();
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string error = errno_text("cannot write", temp);
      ::close(fd);
      ::unlink(temp.c_str());
      return error;
    }
    done += static_cast<std::size_t>(n);
  }
  // mkstemp makes the file 0600; a calibration is read by other users' processes too.
  if (::fchmod(fd, 0644) != 0 || ::fsync(fd) != 0) {
    const std::string error = errno_text("cannot fsync", temp);
    ::close(fd);
    ::unlink(temp.c_str());
    return error;
  }
  if (::close(fd) != 0) {
    const std::string error = errno_text("cannot close", temp);
    ::unlink(temp.c_str());
    return error;
  }
  return "";
}

bool read_all(const std::string& path, std::string& out) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  char buffer[65536];
  out.clear();
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      ::close(fd);
      return false;
    }
    if (n == 0) break;
    out.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return true;
}

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

// Durability of the renames: the folder entry must reach the disk too.
void fsync_folder(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// Replaces `target` by `text`: temp file, fsync, rename. Empty on success, else the failure.
std::string replace_atomically(const std::string& target, const std::string& text) {
  std::string temp;
  const std::string error = write_temp(target, text, temp);
  if (!error.empty()) return error;
  if (::rename(temp.c_str(), target.c_str()) != 0) {
    const std::string rename_error = errno_text("cannot rename " + temp + " to", target);
    ::unlink(temp.c_str());
    return rename_error;
  }
  return "";
}

}  // namespace

DeviceIntrinsics device_intrinsics_of(const planar_pose::CameraInfo& info) {
  DeviceIntrinsics d;
  d.width_px = info.width_px;
  d.height_px = info.height_px;
  d.K = info.K;
  for (std::size_t i = 0; i < d.D.size() && i < info.D.size(); ++i) d.D[i] = info.D[i];
  return d;
}

planar_pose::CameraInfo camera_info_of(const DeviceIntrinsics& device, const std::string& camera_name) {
  planar_pose::CameraInfo info;
  info.camera_name = camera_name;
  info.width_px = device.width_px;
  info.height_px = device.height_px;
  info.K = device.K;
  info.distortion_model = "plumb_bob";
  info.D.assign(device.D.begin(), device.D.end());
  info.R = Eigen::Matrix3d::Identity();
  info.P.setZero();
  info.P.leftCols<3>() = device.K;
  return info;
}

std::string camera_info_yaml(const planar_pose::CameraInfo& info, const std::string& header) {
  std::string out = comment(header);
  out += "image_width: " + std::to_string(info.width_px) + "\n";
  out += "image_height: " + std::to_string(info.height_px) + "\n";
  out += "camera_name: " + (info.camera_name.empty() ? std::string("camera") : info.camera_name) + "\n";
  out += matrix("camera_matrix", info.K);
  out += "distortion_model: " + info.distortion_model + "\n";
  out += "distortion_coefficients:\n  rows: 1\n  cols: " + std::to_string(info.D.size()) + "\n  data: " + list(info.D) +
         "\n";
  out += matrix("rectification_matrix", info.R);
  out += matrix("projection_matrix", info.P);
  return out;
}

std::string rig_extrinsics_yaml(const Eigen::Isometry3d& T_parent_child, const std::string& parent_frame,
                                const std::string& child_frame, const std::string& header) {
  const Eigen::Quaterniond q(T_parent_child.linear());
  const Eigen::Vector3d t = T_parent_child.translation();
  std::string out = comment(header);
  out += "rig_extrinsics:\n";
  out += "  parent_frame: " + parent_frame + "\n";
  out += "  child_frame: " + child_frame + "\n";
  out += "  translation_m: " + list({t.x(), t.y(), t.z()}) + "\n";
  out += "  rotation_xyzw: " + list({q.x(), q.y(), q.z(), q.w()}) + "\n";
  return out;
}

Outcome write_file_atomically(const std::string& path, const std::string& text) {
  if (path.empty()) return Outcome::failure(Code::invalid_input, "empty calibration file path");
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists && !S_ISREG(st.st_mode)) {
    return Outcome::failure(Code::internal_error, path + " exists and is not a regular file");
  }
  // Write the new content first: if that fails nothing else has been touched.
  std::string temp;
  std::string error = write_temp(path, text, temp);
  if (!error.empty()) return Outcome::failure(Code::internal_error, error);
  if (exists) {
    std::string previous;
    if (!read_all(path, previous)) {
      error = errno_text("cannot read the previous", path);
    } else {
      error = replace_atomically(path + ".bak", previous);
    }
    if (!error.empty()) {
      ::unlink(temp.c_str());
      return Outcome::failure(Code::internal_error, "no backup of the previous file, so it was kept: " + error);
    }
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    error = errno_text("cannot rename " + temp + " to", path);
    ::unlink(temp.c_str());
    return Outcome::failure(Code::internal_error, error);
  }
  fsync_folder(folder_of(path));
  return Outcome::success();
}

Outcome write_camera_info_yaml(const std::string& path, const planar_pose::CameraInfo& info,
                               const std::string& header) {
  try {
    info.validate(path);
  } catch (const std::invalid_argument& e) {
    return Outcome::failure(Code::invalid_input, e.what());
  }
  return write_file_atomically(path, camera_info_yaml(info, header));
}

Outcome write_rig_extrinsics_yaml(const std::string& path, const Eigen::Isometry3d& T_camera_projector,
                                  const std::string& header, const std::string& parent_frame,
                                  const std::string& child_frame) {
  const Eigen::Matrix3d R = T_camera_projector.linear();
  if (!T_camera_projector.matrix().allFinite()) {
    return Outcome::failure(Code::invalid_input, path + ": T_camera_projector is not finite");
  }
  if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || !(R.determinant() > 0.0)) {
    return Outcome::failure(Code::invalid_input, path + ": T_camera_projector's rotation is not a rotation");
  }
  if (parent_frame.empty() || child_frame.empty() || parent_frame == child_frame) {
    return Outcome::failure(Code::invalid_input, path + ": parent and child frames must be non-empty and differ");
  }
  return write_file_atomically(path, rig_extrinsics_yaml(T_camera_projector, parent_frame, child_frame, header));
}

}  // namespace mpar::calibration
