// SPDX-License-Identifier: Apache-2.0
#include "frustum.hpp"

#include <algorithm>

namespace mpar::projection_render::detail {

Frustum::Frustum(const render::PinholeIntrinsics& k, double margin_px) {
  // u >= -0.5 - m  <=>  fx x + (cx + 0.5 + m) z >= 0, and likewise for the other borders.
  const double left = k.cx + 0.5 + margin_px;
  const double right = k.width - 0.5 + margin_px - k.cx;
  const double top = k.cy + 0.5 + margin_px;
  const double bottom = k.height - 0.5 + margin_px - k.cy;
  planes_ = {Eigen::Vector4d(0, 0, 1, -k.near_m), Eigen::Vector4d(0, 0, -1, k.far_m),
             Eigen::Vector4d(k.fx, 0, left, 0),   Eigen::Vector4d(-k.fx, 0, right, 0),
             Eigen::Vector4d(0, k.fy, top, 0),    Eigen::Vector4d(0, -k.fy, bottom, 0)};
}

bool Frustum::contains(const Eigen::Vector3d& p) const {
  return std::all_of(planes_.begin(), planes_.end(),
                     [&](const Eigen::Vector4d& h) { return h.head<3>().dot(p) + h.w() >= 0.0; });
}

std::optional<std::pair<double, double>> Frustum::clip(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  double t0 = 0.0;
  double t1 = 1.0;
  for (const Eigen::Vector4d& h : planes_) {
    const double fa = h.head<3>().dot(a) + h.w();
    const double fb = h.head<3>().dot(b) + h.w();
    if (fa < 0.0 && fb < 0.0) return std::nullopt;
    if (fa < 0.0) t0 = std::max(t0, fa / (fa - fb));
    if (fb < 0.0) t1 = std::min(t1, fa / (fa - fb));
    if (t0 > t1) return std::nullopt;
  }
  return std::make_pair(t0, t1);
}

}  // namespace mpar::projection_render::detail
