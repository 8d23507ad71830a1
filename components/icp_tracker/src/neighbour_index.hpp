// SPDX-License-Identifier: Apache-2.0
#pragma once

// Private seam between the PCL-free solver and the one translation unit that includes PCL.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <mpar/icp_tracker/icp_registration.hpp>
#include <vector>

namespace mpar::icp {

inline constexpr std::uint32_t kNoNeighbour = 0xFFFFFFFFu;

/// Nearest target point of each query within sqrt(max_distance_sq); kNoNeighbour if none.
/// With `indices_are_hints`, `indices` holds each query's previous neighbour on entry: its
/// distance bounds the search (exact result, fewer nodes visited); implementations may ignore it.
class NeighbourIndex {
 public:
  virtual ~NeighbourIndex() = default;
  virtual void nearest(const std::vector<Eigen::Vector3f>& queries, float max_distance_sq,
                       std::vector<std::uint32_t>& indices, std::vector<float>& distances_sq,
                       bool indices_are_hints = false) const = 0;
};

std::unique_ptr<NeighbourIndex> make_nanoflann_index(const std::vector<Eigen::Vector3f>& points);
std::unique_ptr<NeighbourIndex> make_pcl_flann_index(const std::vector<Eigen::Vector3f>& points);  // PCL TU

struct GicpOutcome {
  Eigen::Isometry3d T_world_depth = Eigen::Isometry3d::Identity();
  bool converged = false;
  int iterations = 0;
};

/// pcl::GeneralizedIterativeClosestPoint with the target (KD-tree + covariances) set once.
class GicpBackend {
 public:
  virtual ~GicpBackend() = default;
  /// One PCL run with the stage's correspondence distance and iteration limit.
  virtual GicpOutcome align(const std::vector<Eigen::Vector3f>& source_depth, const Eigen::Isometry3d& guess,
                            const IcpStage& stage, const RegistrationSettings& settings) = 0;
};

std::unique_ptr<GicpBackend> make_gicp_backend(const std::vector<Eigen::Vector3f>& target_points);  // PCL TU

}  // namespace mpar::icp
