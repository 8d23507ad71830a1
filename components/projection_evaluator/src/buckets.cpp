#include "mpar/projection_evaluator/buckets.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mpar::projection_evaluator {

double bucket_centre(double value, double width) { return width * std::round(value / width); }

ViewBucketing::ViewBucketing(const BucketSettings& settings) : settings_(settings) {
  if (!(settings.distance_width_cm > 0.0) || !std::isfinite(settings.distance_width_cm) ||
      !(settings.angle_width_deg > 0.0) || !std::isfinite(settings.angle_width_deg)) {
    throw std::invalid_argument("bucket widths (distance_width_cm, angle_width_deg) must be finite and > 0");
  }
  // Angles are measured about the up axis: the normal's horizontal part is the 0 deg direction.
  const Eigen::Vector3d u = settings.up_world.normalized();
  const Eigen::Vector3d& n = settings.normal_world;
  normal_horizontal_world_ = (n - n.dot(u) * u).normalized();
  right_world_ = u.cross(normal_horizontal_world_).normalized();
  // normalized() of a zero vector returns it unchanged: a zero or parallel input leaves a zero
  // (or non-finite) axis, which is caught here.
  if (!normal_horizontal_world_.allFinite() || !right_world_.allFinite() || normal_horizontal_world_.norm() < 0.5 ||
      right_world_.norm() < 0.5) {
    throw std::invalid_argument("bucket_normal and bucket_up must be non-zero and not parallel");
  }
}

ViewBucket ViewBucketing::bucket_of(const Eigen::Isometry3d& T_world_projector) const {
  const Eigen::Vector3d p = T_world_projector.translation() - settings_.target_world_m;
  const Eigen::Vector3d view = T_world_projector.linear().col(2);
  ViewBucket b;
  b.distance_cm = bucket_centre(100.0 * p.norm(), settings_.distance_width_cm);
  b.angle_deg = bucket_centre(std::atan2(-view.dot(right_world_), -view.dot(normal_horizontal_world_)) * 180.0 / M_PI,
                              settings_.angle_width_deg);
  if (b.angle_deg == 0.0) b.angle_deg = 0.0;  // no "-0deg" bucket
  char label[32];
  std::snprintf(label, sizeof label, "%.0fcm", b.distance_cm);
  b.distance_label = label;
  std::snprintf(label, sizeof label, "%+.0fdeg", b.angle_deg);
  b.angle_label = label;
  return b;
}

}  // namespace mpar::projection_evaluator
