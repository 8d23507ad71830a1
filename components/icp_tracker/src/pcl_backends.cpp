// SPDX-License-Identifier: Apache-2.0
// The only translation unit that includes PCL (its headers cost ~45 s and ~2 GB per TU).

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>

#include <chrono>
#include <cmath>

#include "neighbour_index.hpp"

namespace mpar::icp {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud::Ptr to_cloud(const std::vector<Eigen::Vector3f>& points, bool finite_only) {
  auto cloud = std::make_shared<Cloud>();
  cloud->reserve(points.size());
  for (const auto& p : points)
    if (!finite_only || p.allFinite()) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  cloud->width = static_cast<std::uint32_t>(cloud->size());
  cloud->height = 1;
  cloud->is_dense = true;
  return cloud;
}

Eigen::Isometry3d to_isometry(const Eigen::Matrix4f& m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Quaterniond q(m.topLeftCorner<3, 3>().cast<double>());
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = m.topRightCorner<3, 1>().cast<double>();
  return T;
}

class PclFlannIndex final : public NeighbourIndex {
 public:
  explicit PclFlannIndex(const std::vector<Eigen::Vector3f>& points) : cloud_(to_cloud(points, false)) {
    tree_.setInputCloud(cloud_);
  }

  void nearest(const std::vector<Eigen::Vector3f>& queries, float max_distance_sq, std::vector<std::uint32_t>& indices,
               std::vector<float>& distances_sq, bool /*indices_are_hints*/) const override {
    indices.resize(queries.size());
    distances_sq.resize(queries.size());
    pcl::Indices k_indices(1);
    std::vector<float> k_d2(1);
    for (std::size_t i = 0; i < queries.size(); ++i) {
      const pcl::PointXYZ q(queries[i].x(), queries[i].y(), queries[i].z());
      const bool found = tree_.nearestKSearch(q, 1, k_indices, k_d2) > 0 && k_d2[0] <= max_distance_sq;
      indices[i] = found ? static_cast<std::uint32_t>(k_indices[0]) : kNoNeighbour;
      distances_sq[i] = found ? k_d2[0] : max_distance_sq;
    }
  }

 private:
  Cloud::Ptr cloud_;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree_;
};

// Exposes the iteration count PCL keeps protected.
template <typename Base>
class Counted : public Base {
 public:
  int iterations() const { return this->nr_iterations_; }
};

class PclGicp final : public GicpBackend {
 public:
  explicit PclGicp(const std::vector<Eigen::Vector3f>& target) {
    gicp_.setInputTarget(to_cloud(target, false));
    // Target KD-tree now, target covariances on the first align; both kept for later calls.
  }

  GicpOutcome align(const std::vector<Eigen::Vector3f>& source_depth, const Eigen::Isometry3d& guess,
                    const IcpStage& stage, const RegistrationSettings& settings) override {
    GicpOutcome out;
    gicp_.setInputSource(to_cloud(source_depth, true));
    gicp_.setMaximumIterations(stage.max_iterations);
    gicp_.setMaxCorrespondenceDistance(stage.max_correspondence_distance_m);
    gicp_.setTransformationEpsilon(settings.convergence_translation_m * settings.convergence_translation_m);
    gicp_.setRotationEpsilon(std::cos(settings.convergence_rotation_deg * 3.14159265358979323846 / 180.0));
    Cloud aligned;
    gicp_.align(aligned, guess.matrix().cast<float>());
    out.T_world_depth = to_isometry(gicp_.getFinalTransformation());
    out.iterations = gicp_.iterations();
    out.converged = gicp_.hasConverged();
    return out;
  }

 private:
  Counted<pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>> gicp_;
};

}  // namespace

std::unique_ptr<NeighbourIndex> make_pcl_flann_index(const std::vector<Eigen::Vector3f>& points) {
  return std::make_unique<PclFlannIndex>(points);
}

std::unique_ptr<GicpBackend> make_gicp_backend(const std::vector<Eigen::Vector3f>& target_points) {
  return std::make_unique<PclGicp>(target_points);
}

IcpResult full_cloud_icp_baseline(const std::vector<Eigen::Vector3f>& points_depth,
                                  const std::vector<Eigen::Vector3f>& target_points_world,
                                  const Eigen::Isometry3d& T_world_depth_guess, int max_iterations,
                                  double max_correspondence_distance_m) {
  const auto t0 = std::chrono::steady_clock::now();
  IcpResult res;
  res.T_world_depth = T_world_depth_guess;
  try {
    const Cloud::Ptr source = to_cloud(points_depth, true);
    res.source_points_used = static_cast<int>(source->size());
    if (source->empty() || target_points_world.empty() || !T_world_depth_guess.matrix().allFinite() ||
        max_iterations < 1 || !(max_correspondence_distance_m > 0.0)) {
      res.outcome =
          Outcome::failure(Code::invalid_input, "baseline: empty cloud or target, non-finite guess or bad limits");
    } else {
      Counted<pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>> icp;
      icp.setInputSource(source);
      icp.setInputTarget(to_cloud(target_points_world, true));  // KD-tree built inside align()
      icp.setMaximumIterations(max_iterations);
      icp.setMaxCorrespondenceDistance(max_correspondence_distance_m);
      icp.setTransformationEpsilon(1e-8);
      Cloud aligned;
      const auto t_align = std::chrono::steady_clock::now();
      icp.align(aligned, T_world_depth_guess.matrix().cast<float>());
      res.timings.solve_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_align).count();
      res.T_world_depth = to_isometry(icp.getFinalTransformation());
      res.iterations = icp.iterations();
      res.converged = icp.hasConverged();
      res.rmse_m = std::sqrt(icp.getFitnessScore(max_correspondence_distance_m * max_correspondence_distance_m));
      res.outcome = res.converged ? Outcome::success()
                                  : Outcome::failure(Code::not_converged, "baseline: PCL ICP did not converge");
    }
  } catch (const std::exception& e) {
    res.outcome = Outcome::failure(Code::internal_error, std::string("baseline: ") + e.what());
  }
  // total includes the cloud conversion and the fitness pass; solve_ms is align() alone.
  res.timings.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace mpar::icp
