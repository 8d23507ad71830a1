// SPDX-License-Identifier: Apache-2.0
#include "mpar/apriltag_detector/adaptive_decimation.hpp"

#include <algorithm>
#include <cmath>

namespace mpar::apriltag {

std::vector<double> effective_decimations(double lo, double hi) {
  std::vector<double> steps{lo};
  if (lo < 1.5 && 1.5 <= hi) steps.push_back(1.5);
  for (double k = std::floor(lo) + 1.0; k <= hi; k += 1.0) steps.push_back(k);
  std::sort(steps.begin(), steps.end());
  steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
  return steps;
}

DecimationChooser::DecimationChooser(AdaptiveDecimationSettings settings)
    : settings_(settings), steps_(effective_decimations(settings.min_decimate, settings.max_decimate)) {}

double DecimationChooser::next() const {
  const double lo = steps_.front();
  if (frames_ == 0) return lo;
  const auto every = static_cast<std::uint64_t>(std::max(settings_.full_search_every_frames, 0));
  if (every > 0 && frames_ % every == 0) return lo;
  // A frame without tags, or one that lost a tag, may be a coarse search missing a far tag.
  if (last_count_ == 0 || last_count_ < previous_count_) return lo;
  double smallest = 0.0;
  for (double e : smallest_edge_px_) {
    if (e > 0.0 && (smallest == 0.0 || e < smallest)) smallest = e;
  }
  if (smallest <= 0.0) return lo;
  const double allowed = smallest / settings_.min_tag_edge_px;
  double chosen = lo;
  for (double s : steps_) {
    if (s <= allowed) chosen = s;
  }
  return chosen;
}

void DecimationChooser::observe(const std::vector<double>& tag_edges_px) {
  double smallest = 0.0;
  for (double e : tag_edges_px) {
    if (e > 0.0 && (smallest == 0.0 || e < smallest)) smallest = e;
  }
  smallest_edge_px_.push_back(smallest);
  while (smallest_edge_px_.size() > static_cast<std::size_t>(std::max(settings_.window_frames, 1))) {
    smallest_edge_px_.pop_front();
  }
  previous_count_ = last_count_;
  last_count_ = tag_edges_px.size();
  ++frames_;
}

}  // namespace mpar::apriltag
