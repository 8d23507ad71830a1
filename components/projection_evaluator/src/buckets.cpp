// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_evaluator/buckets.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace mpar::projection_evaluator {

namespace {

/// A 3-vector member as a list of 3 numbers.
params::Field<BucketSettings> vector3(std::string name, Eigen::Vector3d BucketSettings::*m, std::string unit,
                                      std::string doc) {
  return params::computed<BucketSettings, std::vector<double>>(
      std::move(name), std::move(unit), std::move(doc),
      [m](const BucketSettings& s) {
        const Eigen::Vector3d& v = s.*m;
        return std::vector<double>{v.x(), v.y(), v.z()};
      },
      [m](BucketSettings& s, const std::vector<double>& v) {
        if (v.size() != 3) throw std::invalid_argument("takes 3 numbers, got " + std::to_string(v.size()));
        s.*m = Eigen::Vector3d(v[0], v[1], v[2]);
      });
}

// The unit axes of the angle measurement: the normal's part across up (0 deg) and up x that.
// normalized() of a zero vector returns it unchanged: a zero or parallel input leaves a zero
// (or non-finite) axis, which callers check with axes_ok().
std::pair<Eigen::Vector3d, Eigen::Vector3d> axes(const BucketSettings& s) {
  const Eigen::Vector3d u = s.up_world.normalized();
  const Eigen::Vector3d& n = s.normal_world;
  const Eigen::Vector3d normal_horizontal = (n - n.dot(u) * u).normalized();
  return {normal_horizontal, u.cross(normal_horizontal).normalized()};
}

std::string text(const Eigen::Vector3d& v) {
  return params::to_string(params::Value(std::vector<double>{v.x(), v.y(), v.z()}));
}

bool axes_ok(const std::pair<Eigen::Vector3d, Eigen::Vector3d>& a) {
  return a.first.allFinite() && a.second.allFinite() && a.first.norm() >= 0.5 && a.second.norm() >= 0.5;
}

}  // namespace

const params::Table<BucketSettings>& bucket_parameters() {
  using S = BucketSettings;
  static const params::Table<S> table = {
      vector3("target_m", &S::target_world_m, "m", "world point the distance of the true projector is measured from"),
      vector3("normal", &S::normal_world, "",
              "direction 0 deg looks against (the board's normal towards the rig); only its part across up counts"),
      vector3("up", &S::up_world, "", "axis the viewing angle is measured about (any length)"),
      params::field("distance_width_cm", &S::distance_width_cm, "cm", "width of a distance row of the table")
          .above(0.0),
      params::field("angle_width_deg", &S::angle_width_deg, "deg", "width of an angle row of the table").above(0.0),
  };
  return table;
}

std::vector<std::string> BucketSettings::violations(const std::string& prefix) const {
  std::vector<std::string> out = params::violations(bucket_parameters(), *this, prefix);
  // NaN is already reported by the table's rules.
  if (!normal_world.hasNaN() && !up_world.hasNaN() && !axes_ok(axes(*this))) {
    out.push_back(prefix + "normal = " + text(normal_world) + ", " + prefix + "up = " + text(up_world) +
                  ": must be non-zero, finite and not parallel");
  }
  for (const auto& [name, width] : {std::pair<const char*, double>{"distance_width_cm", distance_width_cm},
                                    std::pair<const char*, double>{"angle_width_deg", angle_width_deg}}) {
    if (std::isinf(width)) out.push_back(prefix + name + " = " + params::to_string(width) + ": must be finite");
  }
  return out;
}

void BucketSettings::validate(const std::string& source) const {
  params::throw_if_any(source.empty() ? "bucket settings" : source, violations());
}

double bucket_centre(double value, double width) { return width * std::round(value / width); }

ViewBucketing::ViewBucketing(const BucketSettings& settings) : settings_(settings) {
  settings.validate();
  // Angles are measured about the up axis: the normal's horizontal part is the 0 deg direction.
  std::tie(normal_horizontal_world_, right_world_) = axes(settings);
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
