// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <mpar/bim_model/bim_model.hpp>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace mpar::bim {

/// A named as-planned point in `world` (a drill point, a fixing, a grid node).
struct PlannedPoint {
  std::string name;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  std::string surface;                        ///< model mesh it lies on; "" = any
  Eigen::Vector3d colour_rgb{1.0, 0.0, 0.0};  ///< linear, [0, 1]
};

/// A named as-planned polyline in `world` (a layout line, a grid line, a pipe run). Every segment
/// lies on the model's surface; a polyline may cross plane edges through a vertex on the edge.
struct PlannedPolyline {
  std::string name;
  std::vector<Eigen::Vector3d> points_m;
  bool closed = false;
  std::string surface;  ///< model mesh every segment lies on; "" = any
  Eigen::Vector3d colour_rgb{0.0, 1.0, 0.0};
};

struct PlannedFeatures {
  std::vector<PlannedPoint> points;
  std::vector<PlannedPolyline> polylines;
};

/// A BIM parameter file (params/bim_*.yaml): the model, its placement and sampling, and the
/// planned features drawn by the line-pattern generator and measured by accuracy checks.
struct BimModelFile {
  std::string source_file;
  std::string name;
  BimModelSettings model;  ///< model.file resolved against the YAML's directory
  PlannedFeatures planned;
};

/// Reads and validates a BIM parameter file. Throws std::invalid_argument naming the file and
/// every key that is missing, unknown, mistyped or breaks a rule (settings rules, duplicate
/// feature names, polylines with fewer than 2 points, colours outside [0, 1], model file missing).
BimModelFile load_bim_model_file(const std::string& yaml_path);

/// Every planned point and every polyline segment (checked at its ends and 8 inner points) farther
/// than tolerance_m from the model surface (its named surface, if any), as "key: rule" messages;
/// unknown surface names too. Empty = the features sit on the model.
std::vector<std::string> planned_feature_violations(const PlannedFeatures& planned, const BimModel& model,
                                                    double tolerance_m);

}  // namespace mpar::bim
