// SPDX-License-Identifier: Apache-2.0
#include <mpar/renderer/camera_model.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mpar::render {

Eigen::Matrix3d PinholeIntrinsics::K() const {
  Eigen::Matrix3d k;
  k << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
  return k;
}

std::vector<std::string> PinholeIntrinsics::violations(const std::string& key_prefix) const {
  std::vector<std::string> out;
  auto rule = [&](bool ok, const char* key, const std::string& text, double value) {
    if (ok) return;
    std::ostringstream s;
    s << key_prefix << key << ": " << text << " (got " << value << ")";
    out.push_back(s.str());
  };
  rule(std::isfinite(fx) && fx > 0.0, "fx", "must be a finite focal length > 0 px", fx);
  rule(std::isfinite(fy) && fy > 0.0, "fy", "must be a finite focal length > 0 px", fy);
  rule(std::isfinite(cx), "cx", "must be finite", cx);
  rule(std::isfinite(cy), "cy", "must be finite", cy);
  rule(width > 0 && width <= 16384, "width", "must be in [1, 16384] px", width);
  rule(height > 0 && height <= 16384, "height", "must be in [1, 16384] px", height);
  rule(std::isfinite(near_m) && near_m > 0.0, "near_m", "must be > 0", near_m);
  rule(std::isfinite(far_m) && far_m > near_m, "far_m", "must be > near_m", far_m);
  return out;
}

std::optional<Eigen::Vector2d> project(const PinholeIntrinsics& k, const Eigen::Vector3d& p) {
  if (!(p.z() > 0.0)) return std::nullopt;
  return Eigen::Vector2d(k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy);
}

Eigen::Vector3d pixel_ray(const PinholeIntrinsics& k, const Eigen::Vector2d& uv) {
  return Eigen::Vector3d((uv.x() - k.cx) / k.fx, (uv.y() - k.cy) / k.fy, 1.0).normalized();
}

Eigen::Matrix4d gl_clip_from_camera(const PinholeIntrinsics& k) {
  // Window x = u + 0.5 (GL pixel i spans [i, i+1], OpenCV's spans [i-0.5, i+0.5]); window y = v + 0.5
  // so that window row v holds image row v. clip w = z (OpenCV z is forward).
  const double w = k.width;
  const double h = k.height;
  const double n = k.near_m;
  const double f = k.far_m;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = 2.0 * k.fx / w;
  m(0, 2) = 2.0 * (k.cx + 0.5) / w - 1.0;
  m(1, 1) = 2.0 * k.fy / h;
  m(1, 2) = 2.0 * (k.cy + 0.5) / h - 1.0;
  m(2, 2) = (f + n) / (f - n);
  m(2, 3) = -2.0 * f * n / (f - n);
  m(3, 2) = 1.0;
  return m;
}

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d forward = target - eye;
  if (!(forward.norm() > 1e-12)) throw std::invalid_argument("look_at: eye and target coincide");
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d x_raw = z.cross(up);
  if (!(x_raw.norm() > 1e-9)) throw std::invalid_argument("look_at: up is parallel to the viewing direction");
  const Eigen::Vector3d x = x_raw.normalized();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

}  // namespace mpar::render
