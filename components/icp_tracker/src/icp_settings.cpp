#include <algorithm>
#include <cmath>
#include <mpar/icp_tracker/icp_settings.hpp>
#include <sstream>
#include <stdexcept>

namespace mpar::icp {
namespace {

void require(std::vector<std::string>& out, bool ok, const std::string& key, const std::string& rule) {
  if (!ok) out.push_back(key + ": " + rule);
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

int RegistrationSettings::max_stage_points() const {
  int n = 0;
  for (const IcpStage& st : stages) {
    if (st.source_points == 0) return 0;
    n = std::max(n, st.source_points);
  }
  return n;
}

std::vector<std::string> RegistrationSettings::violations(const std::string& prefix) const {
  std::vector<std::string> v;
  require(v, method == IcpMethod::point_to_plane || method == IcpMethod::gicp, prefix + "method",
          "must be point_to_plane or gicp");
  require(v, neighbour_search == NeighbourSearch::nanoflann || neighbour_search == NeighbourSearch::pcl_kdtree_flann,
          prefix + "neighbour_search", "must be nanoflann or pcl_kdtree_flann");
  require(v, non_negative(voxel_leaf_m), prefix + "voxel_leaf_m", "must be >= 0 and finite");
  require(v, non_negative(target_voxel_leaf_m), prefix + "target_voxel_leaf_m", "must be >= 0 and finite");
  require(v, max_input_points >= 0, prefix + "max_input_points", "must be >= 0 (0 = all)");
  require(v, min_source_points >= 6, prefix + "min_source_points", "must be >= 6 (6 DOF)");
  require(v, non_negative(min_range_m), prefix + "min_range_m", "must be >= 0 and finite");
  require(v, !stages.empty(), prefix + "stages", "must have at least one stage");
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const IcpStage& st = stages[i];
    const std::string key = prefix + "stages[" + std::to_string(i) + "].";
    require(v, positive(st.max_correspondence_distance_m), key + "max_correspondence_distance_m",
            "must be > 0 and finite");
    if (i > 0)
      require(v, st.max_correspondence_distance_m <= stages[i - 1].max_correspondence_distance_m,
              key + "max_correspondence_distance_m", "must not exceed the previous stage's");
    require(v, st.source_points == 0 || st.source_points >= min_source_points, key + "source_points",
            "must be 0 (all) or >= min_source_points");
    require(v, st.max_iterations >= 1, key + "max_iterations", "must be >= 1");
  }
  require(v, positive(huber_delta_m), prefix + "huber_delta_m", "must be > 0 and finite");
  require(v, positive(convergence_translation_m), prefix + "convergence_translation_m", "must be > 0 and finite");
  require(v, positive(convergence_rotation_deg), prefix + "convergence_rotation_deg", "must be > 0 and finite");
  require(v, std::isfinite(min_inlier_ratio) && min_inlier_ratio >= 0.0 && min_inlier_ratio <= 1.0,
          prefix + "min_inlier_ratio", "must be in [0, 1]");
  require(v, positive(max_rmse_m), prefix + "max_rmse_m", "must be > 0 and finite");
  require(v, std::isfinite(min_eigenvalue_ratio) && min_eigenvalue_ratio >= 0.0 && min_eigenvalue_ratio < 1.0,
          prefix + "min_eigenvalue_ratio", "must be in [0, 1)");
  require(v, positive(max_step_translation_m), prefix + "max_step_translation_m", "must be > 0 and finite");
  require(v, positive(max_step_rotation_deg) && max_step_rotation_deg <= 180.0, prefix + "max_step_rotation_deg",
          "must be in (0, 180]");
  return v;
}

std::vector<std::string> IcpSettings::violations(const std::string& prefix) const {
  std::vector<std::string> v = initialisation.violations(prefix + "initialisation.");
  const auto t = tracking.violations(prefix + "tracking.");
  v.insert(v.end(), t.begin(), t.end());
  require(v, positive(max_prediction_gap_s), prefix + "max_prediction_gap_s", "must be > 0 and finite");
  return v;
}

void IcpSettings::validate(const std::string& source) const {
  const auto v = violations();
  if (v.empty()) return;
  std::ostringstream msg;
  msg << source << ": " << v.size() << " invalid setting(s):";
  for (const auto& line : v) msg << "\n  " << line;
  throw std::invalid_argument(msg.str());
}

}  // namespace mpar::icp
