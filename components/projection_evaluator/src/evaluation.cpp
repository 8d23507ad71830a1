#include "mpar/projection_evaluator/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace mpar::projection_evaluator {

std::optional<Eigen::Vector2d> drawn_pixel(const render::PinholeIntrinsics& K, const Eigen::Isometry3d& T_world_projector,
                                           const Eigen::Vector3d& X_world) {
  return render::project(K, T_world_projector.inverse() * X_world);
}

std::vector<PointError> evaluate_points(const sim_rig::RayCaster& scene, const render::PinholeIntrinsics& K_given,
                                        const Eigen::Isometry3d& T_world_projector_estimated,
                                        const render::PinholeIntrinsics& K_true,
                                        const Eigen::Isometry3d& T_world_projector_true,
                                        const std::vector<Eigen::Vector3d>& planned_world) {
  std::vector<PointError> out;
  for (const auto& X : planned_world) {
    PointError e;
    e.planned_world = X;
    const Eigen::Vector3d origin = T_world_projector_true.translation();
    const double range = (X - origin).norm();
    // Occluded if the scene is hit more than 5 mm before the point (the point itself is on a surface).
    e.visible = !scene.cast(origin, (X - origin) / range, 1e-6, range - 0.005).has_value();
    const auto uv = drawn_pixel(K_given, T_world_projector_estimated, X);
    if (uv) {
      e.projector_px = *uv;
      e.in_frame = uv->x() >= -0.5 && uv->y() >= -0.5 && uv->x() <= K_given.width - 0.5 && uv->y() <= K_given.height - 0.5;
      e.landed_world = sim_rig::projector_pixel_to_world(scene, K_true, T_world_projector_true, *uv);
      if (e.landed_world) e.error_m = (*e.landed_world - X).norm();
    }
    out.push_back(e);
  }
  return out;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

void ErrorTable::add(const std::string& method, const std::string& kind, const std::string& bucket, double error_m) {
  errors_[method][kind][bucket].push_back(error_m);
}

std::string ErrorTable::format() const {
  std::ostringstream s;
  char line[160];
  std::snprintf(line, sizeof line, "%-12s %-10s %-10s %8s %10s %10s %10s\n", "method", "by", "bucket", "points", "median_mm",
                "p95_mm", "max_mm");
  s << line;
  for (const auto& [method, kinds] : errors_) {
    for (const auto& [kind, buckets] : kinds) {
      for (const auto& [bucket, v] : buckets) {
        std::snprintf(line, sizeof line, "%-12s %-10s %-10s %8zu %10.2f %10.2f %10.2f\n", method.c_str(), kind.c_str(),
                      bucket.c_str(), v.size(), 1e3 * percentile(v, 0.5), 1e3 * percentile(v, 0.95),
                      1e3 * *std::max_element(v.begin(), v.end()));
        s << line;
      }
    }
  }
  return s.str();
}

std::string ErrorTable::csv() const {
  std::ostringstream s;
  s << "method,by,bucket,points,median_mm,p95_mm,max_mm\n";
  for (const auto& [method, kinds] : errors_) {
    for (const auto& [kind, buckets] : kinds) {
      for (const auto& [bucket, v] : buckets) {
        s << method << ',' << kind << ',' << bucket << ',' << v.size() << ',' << 1e3 * percentile(v, 0.5) << ','
          << 1e3 * percentile(v, 0.95) << ',' << 1e3 * *std::max_element(v.begin(), v.end()) << '\n';
      }
    }
  }
  return s.str();
}

std::optional<std::pair<double, double>> ErrorTable::summary(const std::string& method) const {
  auto m = errors_.find(method);
  if (m == errors_.end()) return std::nullopt;
  const auto& v = m->second.at("all").at("all");
  return std::make_pair(percentile(v, 0.5), percentile(v, 0.95));
}

}  // namespace mpar::projection_evaluator
