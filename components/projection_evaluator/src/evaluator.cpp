// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_evaluator/evaluator.hpp"

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace mpar::projection_evaluator {

const params::Table<EvaluatorSettings>& evaluator_parameters() {
  using S = EvaluatorSettings;
  static const params::Table<S> table = {
      params::field("tracking_topics", &S::methods, "",
                    "tracking topics (mpar_msgs/TrackingStatus) compared side by side; `frames` counts the first"),
      params::field("world_frame", &S::truth_frames, &TruthFrames::world_frame, "",
                    "parent frame of the ground-truth transforms"),
      params::field("ground_truth_projector_frame", &S::truth_frames, &TruthFrames::projector_frame, "",
                    "child frame of the true projector pose"),
      params::field("ground_truth_camera_frame", &S::truth_frames, &TruthFrames::camera_frame, "",
                    "child frame of the true camera pose"),
      // A computed field: the params core cannot store a 64-bit unsigned member.
      params::computed<S, std::int64_t>(
          "max_buffered_frames", "",
          "stamps of truth and results waiting for truth kept (oldest dropped): memory against late truth",
          [](const S& s) { return static_cast<std::int64_t>(s.max_buffered_frames); },
          [](S& s, const std::int64_t& v) {
            if (v < 0) throw std::invalid_argument("must not be negative, got " + std::to_string(v));
            s.max_buffered_frames = static_cast<std::size_t>(v);
          })
          .range(1, 100000),
  };
  return table;
}

void EvaluatorSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(evaluator_parameters(), *this);
  if (methods.empty()) errors.push_back("tracking_topics = []: at least one tracking topic is needed");
  std::set<std::string> seen;
  for (const auto& m : methods) {
    if (m.empty() || !seen.insert(m).second) {
      errors.push_back("tracking_topics = " + params::to_string(methods) + ": each topic once, none empty");
      break;
    }
  }
  for (const auto* f : {&truth_frames.world_frame, &truth_frames.projector_frame, &truth_frames.camera_frame}) {
    if (f->empty()) {
      errors.push_back("world_frame, ground_truth_projector_frame, ground_truth_camera_frame: must not be empty");
      break;
    }
  }
  for (auto& v : buckets.violations("bucket_")) errors.push_back(std::move(v));
  params::throw_if_any(source.empty() ? "evaluator settings" : source, errors);
}

namespace {

const EvaluatorSettings& validated(const EvaluatorSettings& s) {
  s.validate();
  return s;
}

}  // namespace

Evaluator::Evaluator(EvaluatorSettings settings, sim_rig::RayCaster scene, std::vector<PlannedPoint> planned)
    : settings_(validated(settings)),
      scene_(std::move(scene)),
      planned_(std::move(planned)),
      bucketing_(settings_.buckets),
      matcher_(settings_.truth_frames, settings_.max_buffered_frames) {
  for (const auto& m : settings_.methods) counts_[m];
  for (const auto& p : planned_) planned_world_m_.push_back(p.position_world_m);
}

void Evaluator::set_given_intrinsics(const render::PinholeIntrinsics& K_given) { K_given_ = K_given; }

void Evaluator::add_true_projector_intrinsics(std::int64_t stamp_ns,
                                              const render::PinholeIntrinsics& K_projector_true) {
  matcher_.add_projector_intrinsics(stamp_ns, K_projector_true);
}

void Evaluator::add_true_transform(std::int64_t stamp_ns, const std::string& parent_frame,
                                   const std::string& child_frame, const Eigen::Isometry3d& T_parent_child) {
  matcher_.add_transform(stamp_ns, parent_frame, child_frame, T_parent_child);
}

void Evaluator::add_tracking(TrackingSample sample) {
  if (counts_.count(sample.method) == 0) {
    throw std::invalid_argument("tracking sample of method '" + sample.method + "', which is not in tracking_topics");
  }
  matcher_.add_tracking(std::move(sample));
}

void Evaluator::count_projector_frame(bool projecting) { ++(projecting ? frames_with_content_ : frames_fail_safe_); }

std::vector<FrameResult> Evaluator::evaluate_ready() {
  std::vector<FrameResult> out;
  if (!K_given_) {
    matcher_.prune();
    return out;
  }
  for (const auto& frame : matcher_.take_ready()) out.push_back(evaluate(frame));
  return out;
}

FrameResult Evaluator::evaluate(const MatchedFrame& frame) {
  const TrackingSample& s = frame.sample;
  const GroundTruth& truth = frame.truth;
  Counts& counts = counts_[s.method];
  FrameResult r;
  r.method = s.method;
  r.stamp_ns = s.stamp_ns;
  r.frame_id = s.frame_id;
  r.bucket = bucketing_.bucket_of(*truth.T_world_projector_true);
  r.median_m = r.p95_m = NAN;
  ++counts.frames;
  if (s.lost) {
    ++counts.lost;
    r.outcome = Outcome::failure(Code::not_initialised, "the tracker reported LOST: no estimate to measure");
    return r;
  }
  const auto points = evaluate_points(scene_, *K_given_, s.T_world_projector_estimated, *truth.K_projector_true,
                                      *truth.T_world_projector_true, planned_world_m_);
  std::vector<double> errors_m;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const PointError& e = points[i];
    // A point outside the projector image, off the scene or hidden from the true projector is
    // no measure of the pose.
    if (!e.in_frame || !e.landed_world_m || !e.visible) continue;
    table_.add(s.method, "all", "all", e.error_m);
    if (!planned_[i].surface.empty()) table_.add(s.method, "plane", planned_[i].surface, e.error_m);
    table_.add(s.method, "distance", r.bucket.distance_label, e.error_m);
    table_.add(s.method, "angle", r.bucket.angle_label, e.error_m);
    errors_m.push_back(e.error_m);
    r.points.push_back(e);
  }
  r.median_m = percentile(errors_m, 0.5);  // NaN when no point counts
  r.p95_m = percentile(errors_m, 0.95);
  counts.last_median_mm = 1e3 * r.median_m;
  last_distance_label_ = r.bucket.distance_label;
  if (r.points.empty()) {
    r.outcome = Outcome::failure(Code::insufficient_data,
                                 "none of the " + std::to_string(points.size()) +
                                     " planned points is in the projector image, on the scene and visible");
  }
  return r;
}

std::uint64_t Evaluator::frames_evaluated(const std::string& method) const {
  const auto c = counts_.find(method);
  return c == counts_.end() ? 0 : c->second.frames;
}

std::uint64_t Evaluator::frames_lost(const std::string& method) const {
  const auto c = counts_.find(method);
  return c == counts_.end() ? 0 : c->second.lost;
}

std::string Evaluator::status_line(double elapsed_s) const {
  char part[160];
  std::snprintf(part, sizeof part, "[evaluator] t=%.1fs %s ", elapsed_s, last_distance_label_.c_str());
  std::string line = part;
  for (const auto& [name, c] : counts_) {
    std::snprintf(part, sizeof part, "%s: %llu frames, %llu lost, median %.2f mm  ", name.c_str(),
                  static_cast<unsigned long long>(c.frames), static_cast<unsigned long long>(c.lost), c.last_median_mm);
    line += part;
  }
  return line;
}

std::string Evaluator::report() const {
  std::string out = "\nProjection error at the content corners (simulator ground truth)\n" + table_.format();
  char line[256];
  for (const auto& [name, c] : counts_) {
    const auto s = table_.summary(name);
    std::snprintf(line, sizeof line, "%s: %llu frames evaluated, %llu lost; median %.2f mm, p95 %.2f mm\n",
                  name.c_str(), static_cast<unsigned long long>(c.frames), static_cast<unsigned long long>(c.lost),
                  s ? 1e3 * s->first : NAN, s ? 1e3 * s->second : NAN);
    out += line;
  }
  std::snprintf(line, sizeof line, "projector: %llu frames with content, %llu fail-safe frames\n",
                static_cast<unsigned long long>(frames_with_content_),
                static_cast<unsigned long long>(frames_fail_safe_));
  return out + line;
}

std::string Evaluator::csv() const {
  std::ostringstream s;
  s << table_.csv() << "projector,frames,content," << frames_with_content_ << ",0,0,0\n"
    << "projector,frames,fail_safe," << frames_fail_safe_ << ",0,0,0\n";
  return s.str();
}

}  // namespace mpar::projection_evaluator
