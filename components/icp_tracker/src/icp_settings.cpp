// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>
#include <limits>
#include <mpar/icp_tracker/icp_settings.hpp>
#include <stdexcept>

namespace mpar::icp {
namespace {

// The stages are exposed as three lists (one entry per stage) that are set one parameter at a
// time. While they differ in length the stages hold "missing" cells, which violations() reports:
// a list's value is its cells up to its last present one, and a stage with no present cell is
// dropped. So setting the three lists in any order gives the same stages, and a list left at
// another length is refused instead of silently cut or padded.
constexpr double kMissingDistance = -std::numeric_limits<double>::infinity();
constexpr int kMissingCount = std::numeric_limits<int>::min();

bool is_missing(double v) { return v == kMissingDistance; }
bool is_missing(int v) { return v == kMissingCount; }
double missing_cell(double) { return kMissingDistance; }
int missing_cell(int) { return kMissingCount; }
bool all_missing(const IcpStage& st) {
  return is_missing(st.max_correspondence_distance_m) && is_missing(st.source_points) && is_missing(st.max_iterations);
}

template <class T>
std::size_t column_length(const std::vector<IcpStage>& stages, T IcpStage::*column) {
  std::size_t n = stages.size();
  while (n > 0 && is_missing(stages[n - 1].*column)) --n;
  return n;
}

template <class Stored, class T>
std::vector<Stored> get_column(const std::vector<IcpStage>& stages, T IcpStage::*column) {
  std::vector<Stored> out;
  const std::size_t n = column_length(stages, column);
  for (std::size_t i = 0; i < n; ++i) out.push_back(static_cast<Stored>(stages[i].*column));
  return out;
}

double stage_value(double v, double) { return v; }
int stage_value(std::int64_t v, int) {
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    throw std::invalid_argument("integer " + std::to_string(v) + " does not fit the setting's type");
  }
  return static_cast<int>(v);
}

template <class Stored, class T>
void set_column(std::vector<IcpStage>& stages, T IcpStage::*column, const std::vector<Stored>& values) {
  std::vector<T> cells;
  for (const Stored& v : values) cells.push_back(stage_value(v, T{}));  // throws before any change
  if (cells.size() > stages.size()) {
    stages.resize(cells.size(), IcpStage{kMissingDistance, kMissingCount, kMissingCount});
  }
  for (std::size_t i = 0; i < stages.size(); ++i) stages[i].*column = i < cells.size() ? cells[i] : missing_cell(T{});
  while (!stages.empty() && all_missing(stages.back())) stages.pop_back();
}

template <class Stored, class T>
params::Field<RegistrationSettings> stage_column(std::string name, T IcpStage::*column, std::string unit,
                                                 std::string doc) {
  return params::computed<RegistrationSettings, std::vector<Stored>>(
      std::move(name), std::move(unit), std::move(doc),
      [column](const RegistrationSettings& s) { return get_column<Stored>(s.stages, column); },
      [column](RegistrationSettings& s, const std::vector<Stored>& v) { set_column<Stored>(s.stages, column, v); });
}

/// `inner`'s fields as fields of S reached through `member`, named `prefix` + name (all but `skip`).
template <class S, class M>
void append_nested(params::Table<S>& out, const params::Table<M>& inner, M S::*member, const std::string& prefix,
                   const std::string& skip) {
  for (const params::Field<M>& f : inner) {
    if (f.name == skip) continue;
    params::Field<S> g;
    static_cast<params::Rule&>(g) = static_cast<const params::Rule&>(f);
    g.name = prefix + f.name;
    g.get = [get = f.get, member](const S& s) { return get(s.*member); };
    g.set = [set = f.set, member](S& s, const params::Value& v) { set(s.*member, v); };
    out.push_back(std::move(g));
  }
}

template <class T>
std::string list_text(const std::vector<IcpStage>& stages, T IcpStage::*column) {
  using Stored = std::conditional_t<std::is_same_v<T, double>, double, std::int64_t>;
  return params::to_string(params::Value(get_column<Stored>(stages, column)));
}

/// The rules that relate several fields of one registration set (the table checks each alone).
std::vector<std::string> cross_field_violations(const RegistrationSettings& s, const std::string& prefix) {
  std::vector<std::string> v;
  const std::string stages = prefix + "stages.";
  const std::size_t nd = column_length(s.stages, &IcpStage::max_correspondence_distance_m);
  const std::size_t np = column_length(s.stages, &IcpStage::source_points);
  const std::size_t ni = column_length(s.stages, &IcpStage::max_iterations);
  if (s.stages.empty()) {
    v.push_back(stages + "max_correspondence_distance_m = []: at least one stage is needed");
  } else if (nd != np || nd != ni || nd != s.stages.size()) {
    v.push_back(stages + "max_correspondence_distance_m, source_points, max_iterations have " + std::to_string(nd) +
                ", " + std::to_string(np) + " and " + std::to_string(ni) +
                " entries: must have the same length (one entry per stage)");
    return v;  // the per-stage rules below need complete stages
  }
  for (std::size_t i = 1; i < s.stages.size(); ++i) {
    if (s.stages[i].max_correspondence_distance_m > s.stages[i - 1].max_correspondence_distance_m) {
      v.push_back(stages +
                  "max_correspondence_distance_m = " + list_text(s.stages, &IcpStage::max_correspondence_distance_m) +
                  ": must not increase from stage to stage (coarse to fine; stage " + std::to_string(i) +
                  " exceeds the previous stage's)");
      break;
    }
  }
  for (const IcpStage& st : s.stages) {
    if (st.source_points != 0 && st.source_points < s.min_source_points) {
      v.push_back(stages + "source_points = " + list_text(s.stages, &IcpStage::source_points) +
                  ": each must be 0 (all) or >= min_source_points (" + std::to_string(s.min_source_points) + ")");
      break;
    }
  }
  // The ratio of the smallest to the largest eigenvalue never exceeds 1: a bound of 1 rejects all.
  if (s.min_eigenvalue_ratio >= 1.0) {
    v.push_back(prefix + "min_eigenvalue_ratio = " + params::to_string(s.min_eigenvalue_ratio) + ": must be < 1");
  }
  return v;
}

void append(std::vector<std::string>& to, const std::vector<std::string>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

}  // namespace

int RegistrationSettings::max_stage_points() const {
  int n = 0;
  for (const IcpStage& st : stages) {
    if (st.source_points == 0) return 0;
    n = std::max(n, st.source_points);
  }
  return n;
}

const params::Table<RegistrationSettings>& registration_parameters() {
  using S = RegistrationSettings;
  static const params::Table<S> table = {
      params::choice("method", &S::method, {{"point_to_plane", IcpMethod::point_to_plane}, {"gicp", IcpMethod::gicp}},
                     "point_to_plane: own Gauss-Newton with a Huber kernel; gicp: PCL GICP (covariances built on the "
                     "first registration, ~1 s)"),
      params::choice(
          "neighbour_search", &S::neighbour_search,
          {{"nanoflann", NeighbourSearch::nanoflann}, {"pcl_kdtree_flann", NeighbourSearch::pcl_kdtree_flann}},
          "KD-tree of the point-to-plane queries: pcl_kdtree_flann gives the same result ~4x slower"),
      params::field("max_input_points", &S::max_input_points, "",
                    "input cloud stride-thinned to at most this many points before the grid: bounds the cost of a "
                    "full-resolution cloud (0 = all)")
          .at_least(0)
          .live(),
      params::field("voxel_leaf_m", &S::voxel_leaf_m, "m",
                    "source voxel grid (centroid per voxel): fewer, evenly spread points (0 = no grid)")
          .range(0.0, 1.0)
          .live(),
      params::field("target_voxel_leaf_m", &S::target_voxel_leaf_m, "m",
                    "model thinning when the target is set (one sample per voxel): a denser model only slows every "
                    "query (0 = all points)")
          .range(0.0, 1.0),
      params::field("min_source_points", &S::min_source_points, "",
                    "fewer valid source points than this fail the frame (insufficient_data)")
          .at_least(6)
          .live(),
      params::field("min_range_m", &S::min_range_m, "m", "depth points closer than this to the sensor are skipped")
          .range(0.0, 10.0)
          .live(),
      stage_column<double>("stages.max_correspondence_distance_m", &IcpStage::max_correspondence_distance_m, "m",
                           "per stage (coarse to fine, non-increasing): nearest model point searched within this; the "
                           "last stage's defines the inliers")
          .above(0.0)
          .at_most(5.0)
          .live(),
      stage_column<std::int64_t>("stages.source_points", &IcpStage::source_points, "",
                                 "per stage: the first n prepared source points (0 = all; else >= min_source_points)")
          .at_least(0)
          .live(),
      stage_column<std::int64_t>("stages.max_iterations", &IcpStage::max_iterations, "",
                                 "per stage: Gauss-Newton updates at most, each with fresh correspondences (1 = one "
                                 "refinement pass)")
          .at_least(1)
          .live(),
      params::field("huber_delta_m", &S::huber_delta_m, "m",
                    "Huber kernel on the point-to-plane residual: smaller down-weights outliers sooner")
          .above(0.0)
          .at_most(1.0)
          .live(),
      params::field("convergence_translation_m", &S::convergence_translation_m, "m",
                    "a stage stops when an update moves less than this and turns less than convergence_rotation_deg")
          .above(0.0)
          .at_most(1.0)
          .live(),
      params::field("convergence_rotation_deg", &S::convergence_rotation_deg, "deg",
                    "a stage stops when an update turns less than this and moves less than convergence_translation_m")
          .above(0.0)
          .at_most(180.0)
          .live(),
      params::field("min_inlier_ratio", &S::min_inlier_ratio, "",
                    "quality gate: inliers / points of the last stage below this fail the frame")
          .range(0.0, 1.0)
          .live(),
      params::field("max_rmse_m", &S::max_rmse_m, "m",
                    "quality gate: point-to-plane RMS over the inliers above this fails")
          .above(0.0)
          .at_most(1.0)
          .live(),
      params::field("min_eigenvalue_ratio", &S::min_eigenvalue_ratio, "",
                    "smallest / largest eigenvalue of the scaled normal equations below this = degenerate geometry "
                    "(one wall ~0, the corner ~0.2); < 1")
          .range(0.0, 1.0)
          .live(),
      params::field("max_step_translation_m", &S::max_step_translation_m, "m",
                    "a result farther than this from the guess is divergence")
          .above(0.0)
          .at_most(10.0)
          .live(),
      params::field("max_step_rotation_deg", &S::max_step_rotation_deg, "deg",
                    "a result turned more than this from the guess is divergence")
          .above(0.0)
          .at_most(180.0)
          .live(),
      params::field("seed", &S::seed, "", "order of the source subset (deterministic)").at_most(4294967295.0).live(),
  };
  return table;
}

const params::Table<IcpSettings>& icp_parameters() {
  using S = IcpSettings;
  static const params::Table<S> table = [] {
    params::Table<S> t = {
        params::field("constant_velocity_prediction", &S::constant_velocity_prediction, "",
                      "tracking starts from the last motion extrapolated to the new stamp (else the previous pose)")
            .live(),
        params::field("max_prediction_gap_s", &S::max_prediction_gap_s, "s",
                      "no extrapolation across frames farther apart than this (the previous pose is used)")
            .above(0.0)
            .at_most(10.0)
            .live(),
        params::field("reinitialise_in_same_frame", &S::reinitialise_in_same_frame, "",
                      "when tracking fails in a frame with a tag pose, initialise from it at once (else lost until "
                      "the next frame with one)")
            .live(),
    };
    // One model cloud (one KD-tree) serves both sets: one parameter sets both.
    const params::Field<RegistrationSettings>& leaf = *params::find(registration_parameters(), "target_voxel_leaf_m");
    params::Field<S> shared;
    static_cast<params::Rule&>(shared) = static_cast<const params::Rule&>(leaf);
    shared.doc += " (both sets: one model cloud)";
    shared.get = [get = leaf.get](const S& s) { return get(s.tracking); };
    shared.set = [set = leaf.set](S& s, const params::Value& v) {
      set(s.tracking, v);
      set(s.initialisation, v);
    };
    t.push_back(std::move(shared));
    append_nested(t, registration_parameters(), &S::initialisation, "initialisation.", leaf.name);
    append_nested(t, registration_parameters(), &S::tracking, "tracking.", leaf.name);
    return t;
  }();
  return table;
}

std::vector<std::string> RegistrationSettings::violations(const std::string& prefix) const {
  std::vector<std::string> v = params::violations(registration_parameters(), *this, prefix);
  append(v, cross_field_violations(*this, prefix));
  return v;
}

std::vector<std::string> IcpSettings::violations(const std::string& prefix) const {
  std::vector<std::string> v = params::violations(icp_parameters(), *this, prefix);
  append(v, cross_field_violations(initialisation, prefix + "initialisation."));
  append(v, cross_field_violations(tracking, prefix + "tracking."));
  if (!(initialisation.target_voxel_leaf_m == tracking.target_voxel_leaf_m)) {
    v.push_back(prefix + "initialisation.target_voxel_leaf_m = " +
                params::to_string(initialisation.target_voxel_leaf_m) + ": must equal tracking.target_voxel_leaf_m (" +
                params::to_string(tracking.target_voxel_leaf_m) + "): one model cloud serves both sets");
  }
  return v;
}

void IcpSettings::validate(const std::string& source) const { params::throw_if_any(source, violations()); }

}  // namespace mpar::icp
