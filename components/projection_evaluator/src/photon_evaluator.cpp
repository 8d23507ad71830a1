// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_evaluator/photon_evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <mpar/projection_evaluator/evaluation.hpp>
#include <mpar/projection_evaluator/statistics.hpp>

namespace mpar::projection_evaluator {

const params::Table<PhotonSettings>& photon_parameters() {
  using S = PhotonSettings;
  static const params::Table<S> table = {
      params::field("refresh_rates_hz", &S::refresh_rates_hz, "Hz",
                    "refresh rates whose minimum smear (content sweep in 1/rate at the true motion) is reported")
          .range(1.0, 10000.0),
      params::field("stopped_speed_mps", &S::stopped_speed_mps, "m/s",
                    "a shown frame counts as stopped at most this speed (and stopped_rate_dps)")
          .at_least(0.0),
      params::field("stopped_rate_dps", &S::stopped_rate_dps, "deg/s",
                    "a shown frame counts as stopped at most this angular rate (and stopped_speed_mps)")
          .at_least(0.0),
      params::field("overshoot_window_s", &S::overshoot_window_s, "s",
                    "after a stop, the largest frame median error within this long is the overshoot")
          .above(0.0),
      params::field("max_buffered_frames", &S::max_buffered_frames, "",
                    "unpaired shown frames and frame timings kept per side (oldest dropped): memory against lag")
          .range(1, 100000),
  };
  return table;
}

std::vector<std::string> PhotonSettings::violations(const std::string& prefix) const {
  std::vector<std::string> errors = params::violations(photon_parameters(), *this, prefix);
  if (refresh_rates_hz.empty()) errors.push_back(prefix + "refresh_rates_hz = []: at least one refresh rate is needed");
  return errors;
}

void PhotonSettings::validate(const std::string& source) const {
  params::throw_if_any(source.empty() ? "photon settings" : source, violations());
}

const char* source_name(PredictionSource s) {
  switch (s) {
    case PredictionSource::none: return "none";
    case PredictionSource::vision: return "vision";
    case PredictionSource::odometry: return "odometry";
  }
  return "unknown";
}

PhotonMatcher::PhotonMatcher(std::size_t max_buffered) : max_buffered_(max_buffered) {}

void PhotonMatcher::add_shown(ShownFrame shown) {
  const std::int64_t stamp = shown.stamp_ns;
  shown_[stamp] = std::move(shown);
}

void PhotonMatcher::add_timing(FrameTiming timing) {
  const std::int64_t stamp = timing.stamp_ns;
  timing_[stamp] = std::move(timing);
}

std::vector<PhotonMatch> PhotonMatcher::take_ready() {
  std::vector<PhotonMatch> ready;
  for (auto s = shown_.begin(); s != shown_.end();) {
    const auto t = timing_.find(s->first);
    if (t == timing_.end()) {
      ++s;
      continue;
    }
    ready.push_back({std::move(s->second), std::move(t->second)});
    timing_.erase(t);
    s = shown_.erase(s);
  }
  prune();
  return ready;
}

void PhotonMatcher::prune() {
  // The oldest stamp goes first: the newer ones are the likeliest to be paired yet.
  while (shown_.size() > max_buffered_) {
    shown_.erase(shown_.begin());
    ++dropped_;
  }
  while (timing_.size() > max_buffered_) {
    timing_.erase(timing_.begin());
    ++dropped_;
  }
}

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

void set_figures_nan(PhotonFrameResult& r, std::size_t rates) {
  r.median_m = r.p95_m = r.smear_median_m = NAN;
  r.min_smear_m.assign(rates, NAN);
}

}  // namespace

PhotonFrameResult evaluate_shown_frame(const sim_rig::RayCaster& scene, const render::PinholeIntrinsics& K_given,
                                       const std::vector<Eigen::Vector3d>& planned_world_m, const PhotonMatch& match,
                                       const std::vector<double>& refresh_rates_hz) {
  const ShownFrame& shown = match.shown;
  const FrameTiming& timing = match.timing;
  PhotonFrameResult r;
  r.stamp_ns = shown.stamp_ns;
  r.shown_from_s = shown.shown_from_s;
  r.shown_until_s = shown.shown_until_s;
  r.phase = shown.phase;
  r.content = timing.content;
  r.source = timing.source;
  r.prediction_horizon_s = timing.prediction_horizon_s;
  set_figures_nan(r, refresh_rates_hz.size());
  r.speed_mps = r.angular_rate_dps = NAN;

  const auto& times = shown.sample_times_s;
  const auto& poses = shown.T_world_projector_true;
  if (times.size() < 2 || times.size() != poses.size()) {
    r.outcome = Outcome::failure(Code::invalid_input, std::to_string(times.size()) + " sample times and " +
                                                          std::to_string(poses.size()) +
                                                          " true poses: at least two of each, as many of each");
    return r;
  }
  for (std::size_t i = 1; i < times.size(); ++i) {
    if (!(times[i] > times[i - 1])) {
      r.outcome = Outcome::failure(Code::invalid_input, "sample times not increasing at sample " + std::to_string(i));
      return r;
    }
  }
  const double span_s = times.back() - times.front();
  double path_m = 0.0, angle_rad = 0.0;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    path_m += (poses[i].translation() - poses[i - 1].translation()).norm();
    angle_rad += Eigen::AngleAxisd(poses[i - 1].linear().transpose() * poses[i].linear()).angle();
  }
  r.speed_mps = path_m / span_s;
  r.angular_rate_dps = kRadToDeg * angle_rad / span_s;

  if (!timing.content) {
    r.outcome = Outcome::failure(Code::insufficient_data, "a fail-safe (dark) frame: no content to score");
    return r;
  }
  // One evaluation per sample: the drawn pixel is the same in each (K_given, T_used), the true
  // projector that lights it moves.
  std::vector<std::vector<PointError>> per_sample;
  per_sample.reserve(poses.size());
  for (const auto& T_true : poses) {
    per_sample.push_back(
        evaluate_points(scene, K_given, timing.T_world_projector_used, shown.K_true, T_true, planned_world_m));
  }
  std::vector<double> errors_m, smears_m;
  std::vector<std::vector<double>> min_smears_m(refresh_rates_hz.size());
  for (std::size_t p = 0; p < planned_world_m.size(); ++p) {
    bool counts = per_sample.front()[p].in_frame;
    for (const auto& sample : per_sample) counts = counts && sample[p].landed_world_m && sample[p].visible;
    if (!counts) continue;
    PhotonPointError e;
    e.planned_world_m = planned_world_m[p];
    for (std::size_t i = 0; i < per_sample.size(); ++i) {
      const Eigen::Vector3d& L = *per_sample[i][p].landed_world_m;
      e.mean_landed_world_m += L;
      if (i > 0) e.smear_m += (L - *per_sample[i - 1][p].landed_world_m).norm();
    }
    e.mean_landed_world_m /= static_cast<double>(per_sample.size());
    e.error_m = (e.mean_landed_world_m - e.planned_world_m).norm();
    errors_m.push_back(e.error_m);
    smears_m.push_back(e.smear_m);
    // The sweep rate of this point at the true motion, over one refresh period of each rate.
    for (std::size_t k = 0; k < refresh_rates_hz.size(); ++k) {
      min_smears_m[k].push_back(e.smear_m / span_s / refresh_rates_hz[k]);
    }
    r.points.push_back(e);
  }
  if (r.points.empty()) {
    r.outcome = Outcome::failure(Code::insufficient_data,
                                 "none of the " + std::to_string(planned_world_m.size()) +
                                     " planned points is in the projector image, lit on the scene and visible at "
                                     "every sample");
    return r;
  }
  r.median_m = percentile(errors_m, 0.5);
  r.p95_m = percentile(errors_m, 0.95);
  r.smear_median_m = percentile(smears_m, 0.5);
  for (std::size_t k = 0; k < refresh_rates_hz.size(); ++k) r.min_smear_m[k] = percentile(min_smears_m[k], 0.5);
  return r;
}

namespace {

const PhotonSettings& validated(const PhotonSettings& s) {
  s.validate();
  return s;
}

}  // namespace

PhotonEvaluator::PhotonEvaluator(PhotonSettings settings, sim_rig::RayCaster scene,
                                 std::vector<Eigen::Vector3d> planned_world_m)
    : settings_(validated(settings)),
      scene_(std::move(scene)),
      planned_world_m_(std::move(planned_world_m)),
      matcher_(static_cast<std::size_t>(settings_.max_buffered_frames)) {}

void PhotonEvaluator::set_given_intrinsics(const render::PinholeIntrinsics& K_given) { K_given_ = K_given; }

std::vector<PhotonFrameResult> PhotonEvaluator::evaluate_ready() {
  std::vector<PhotonFrameResult> out;
  if (!K_given_) return out;
  for (const auto& match : matcher_.take_ready()) {
    PhotonFrameResult r = evaluate_shown_frame(scene_, *K_given_, planned_world_m_, match, settings_.refresh_rates_hz);
    Record record;
    for (const auto& p : r.points) record.errors_m.push_back(p.error_m);
    record.result = r;
    record.result.points.clear();
    records_.push_back(std::move(record));
    out.push_back(std::move(r));
  }
  return out;
}

namespace {

double median_of(std::vector<double> v) { return percentile(std::move(v), 0.5); }

}  // namespace

PhotonRow PhotonEvaluator::row_of(const std::string& phase, const std::vector<const Record*>& frames) const {
  PhotonRow row;
  row.phase = phase;
  std::vector<double> errors_m, smears_m, speeds_mps, horizons_s;
  std::vector<std::vector<double>> min_smears_m(settings_.refresh_rates_hz.size());
  std::map<PredictionSource, std::uint64_t> sources;
  for (const Record* f : frames) {
    const PhotonFrameResult& r = f->result;
    ++row.frames;
    if (!r.content) continue;
    ++row.content_frames;
    horizons_s.push_back(r.prediction_horizon_s);
    ++sources[r.source];
    if (!r.outcome.ok()) continue;
    ++row.measured_frames;
    errors_m.insert(errors_m.end(), f->errors_m.begin(), f->errors_m.end());
    smears_m.push_back(r.smear_median_m);
    speeds_mps.push_back(r.speed_mps);
    for (std::size_t k = 0; k < min_smears_m.size(); ++k) min_smears_m[k].push_back(r.min_smear_m[k]);
  }
  row.points = errors_m.size();
  row.median_m = percentile(errors_m, 0.5);
  row.p95_m = percentile(errors_m, 0.95);
  row.smear_median_m = median_of(smears_m);
  for (auto& m : min_smears_m) row.min_smear_m.push_back(median_of(m));
  row.speed_median_mps = median_of(speeds_mps);
  row.horizon_median_s = median_of(horizons_s);
  std::uint64_t most = 0;
  for (const auto& [source, n] : sources) {
    if (n > most) {
      most = n;
      row.source = source_name(source);
    }
  }
  row.overshoot_m = NAN;
  return row;
}

std::vector<PhotonRow> PhotonEvaluator::rows() const {
  std::vector<const Record*> order;
  for (const auto& r : records_) order.push_back(&r);
  // Scored in stamp order; shown order is what the motion follows.
  std::stable_sort(order.begin(), order.end(),
                   [](const Record* a, const Record* b) { return a->result.shown_from_s < b->result.shown_from_s; });
  std::vector<std::string> phases;
  std::map<std::string, std::vector<const Record*>> by_phase;
  for (const Record* r : order) {
    auto& list = by_phase[r->result.phase];
    if (list.empty()) phases.push_back(r->result.phase);
    list.push_back(r);
  }
  std::vector<PhotonRow> rows;
  for (const auto& phase : phases) rows.push_back(row_of(phase, by_phase[phase]));
  if (!order.empty()) rows.push_back(row_of("all", order));

  // Stops over the whole run (a stop may start a phase): a stopped frame after a moving one.
  // Each is charged to the phase of its stopped frame and to "all".
  auto stopped = [this](const PhotonFrameResult& r) {
    return r.speed_mps <= settings_.stopped_speed_mps && r.angular_rate_dps <= settings_.stopped_rate_dps;
  };
  std::optional<bool> was_stopped;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const PhotonFrameResult& r = order[i]->result;
    if (std::isnan(r.speed_mps)) continue;  // invalid samples: no motion to judge
    const bool now_stopped = stopped(r);
    const bool stop = now_stopped && was_stopped.has_value() && !*was_stopped;
    was_stopped = now_stopped;
    if (!stop) continue;
    double worst_m = NAN;
    for (std::size_t j = i; j < order.size(); ++j) {
      const PhotonFrameResult& after = order[j]->result;
      if (after.shown_from_s - r.shown_from_s > settings_.overshoot_window_s) break;
      if (after.outcome.ok() && !(after.median_m <= worst_m)) worst_m = after.median_m;
    }
    for (auto& row : rows) {
      if (row.phase != r.phase && row.phase != "all") continue;
      ++row.stops;
      if (!std::isnan(worst_m) && !(worst_m <= row.overshoot_m)) row.overshoot_m = worst_m;
    }
  }
  return rows;
}

std::string PhotonEvaluator::report() const {
  const auto table = rows();
  if (table.empty()) return "";
  std::ostringstream s;
  char cell[256];
  s << "\nProjected content at photon time (simulator ground truth, each shown frame over its interval)\n";
  std::snprintf(cell, sizeof cell, "%-14s %7s %7s %9s %8s %8s %9s", "phase", "frames", "content", "median_mm", "p95_mm",
                "smear_mm", "speed_mps");
  s << cell;
  for (double rate : settings_.refresh_rates_hz) {
    std::snprintf(cell, sizeof cell, "min%.0fHz_mm", rate);
    const std::string label = cell;
    std::snprintf(cell, sizeof cell, " %12s", label.c_str());
    s << cell;
  }
  std::snprintf(cell, sizeof cell, " %10s %-9s %5s %12s\n", "horizon_ms", "source", "stops", "overshoot_mm");
  s << cell;
  for (const auto& r : table) {
    std::snprintf(cell, sizeof cell, "%-14s %7llu %7llu %9.2f %8.2f %8.2f %9.3f",
                  r.phase.empty() ? "-" : r.phase.c_str(), static_cast<unsigned long long>(r.frames),
                  static_cast<unsigned long long>(r.content_frames), 1e3 * r.median_m, 1e3 * r.p95_m,
                  1e3 * r.smear_median_m, r.speed_median_mps);
    s << cell;
    for (double m : r.min_smear_m) {
      std::snprintf(cell, sizeof cell, " %12.2f", 1e3 * m);
      s << cell;
    }
    std::snprintf(cell, sizeof cell, " %10.1f %-9s %5llu %12.2f\n", 1e3 * r.horizon_median_s,
                  r.source.empty() ? "-" : r.source.c_str(), static_cast<unsigned long long>(r.stops),
                  1e3 * r.overshoot_m);
    s << cell;
  }
  return s.str();
}

std::string PhotonEvaluator::frames_csv() const {
  std::vector<const Record*> order;
  for (const auto& r : records_) order.push_back(&r);
  std::stable_sort(order.begin(), order.end(),
                   [](const Record* a, const Record* b) { return a->result.shown_from_s < b->result.shown_from_s; });
  std::ostringstream s;
  s << "stamp_s,phase,content,speed_mps,angular_rate_dps,source,horizon_ms,median_mm,p95_mm,smear_mm\n";
  char stamp[40];
  for (const Record* rec : order) {
    const PhotonFrameResult& r = rec->result;
    std::snprintf(stamp, sizeof stamp, "%lld.%09lld", static_cast<long long>(r.stamp_ns / 1000000000),
                  static_cast<long long>(r.stamp_ns % 1000000000));
    s << stamp << ',' << r.phase << ',' << (r.content ? 1 : 0) << ',' << r.speed_mps << ',' << r.angular_rate_dps << ','
      << source_name(r.source) << ',' << 1e3 * r.prediction_horizon_s << ',' << 1e3 * r.median_m << ',' << 1e3 * r.p95_m
      << ',' << 1e3 * r.smear_median_m << '\n';
  }
  return s.str();
}

}  // namespace mpar::projection_evaluator
