// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/timing.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace mpar::sim_rig {
namespace {

// A frame published this close before a boundary counts as published on it: k / refresh_hz and
// a stamp plus delays rarely give the same double.
constexpr double kBoundaryToleranceS = 1e-9;

std::string seconds(double t_s) {
  char text[40];
  std::snprintf(text, sizeof(text), "%.9f s", t_s);
  return text;
}

}  // namespace

std::vector<double> exposure_sample_times_s(double stamp_s, const CameraTiming& camera) {
  const int n = camera.exposure_samples < 1 ? 1 : camera.exposure_samples;
  if (camera.exposure_s <= 0.0 || n == 1) return {stamp_s};
  std::vector<double> t(static_cast<std::size_t>(n));
  const double start_s = stamp_s - 0.5 * camera.exposure_s;
  for (int i = 0; i < n; ++i) t[static_cast<std::size_t>(i)] = start_s + camera.exposure_s * (i + 0.5) / n;
  return t;
}

ProjectorTimeline::ProjectorTimeline(const ProjectorTiming& timing, double history_s)
    : timing_(timing),
      history_s_(history_s),
      last_published_s_(-std::numeric_limits<double>::infinity()),
      forgotten_before_s_(-std::numeric_limits<double>::infinity()) {
  if (!std::isfinite(timing.refresh_hz) || timing.refresh_hz <= 0.0)
    throw std::invalid_argument("ProjectorTimeline: refresh_hz must be > 0 (got " + std::to_string(timing.refresh_hz) +
                                ")");
  if (!std::isfinite(timing.display_lag_s) || timing.display_lag_s < 0.0)
    throw std::invalid_argument("ProjectorTimeline: display_lag_s must be >= 0 (got " +
                                std::to_string(timing.display_lag_s) + ")");
  if (!std::isfinite(history_s) || history_s <= 0.0)
    throw std::invalid_argument("ProjectorTimeline: history_s must be > 0 (got " + std::to_string(history_s) + ")");
}

SubmitResult ProjectorTimeline::submit(std::uint64_t key, double published_s) {
  if (!std::isfinite(published_s))
    throw std::invalid_argument("ProjectorTimeline: frame " + std::to_string(key) + " published at a non-finite time");
  if (published_s < last_published_s_)
    throw std::invalid_argument("ProjectorTimeline: frame " + std::to_string(key) + " published at " +
                                seconds(published_s) + ", earlier than the last frame's " + seconds(last_published_s_));
  last_published_s_ = published_s;
  const double boundary = std::ceil((published_s - kBoundaryToleranceS) * timing_.refresh_hz);
  SubmitResult r;
  r.latched_s = boundary / timing_.refresh_hz;
  r.shown_from_s = r.latched_s + timing_.display_lag_s;
  // The frame before was latched at the same refresh: it never reached the wall.
  if (!frames_.empty() && frames_.back().latched_s == r.latched_s) {
    r.replaced_key = frames_.back().key;
    frames_.pop_back();
    ++dropped_;
  }
  frames_.push_back(Frame{key, published_s, r.latched_s, r.shown_from_s});
  forget_old(published_s);
  return r;
}

std::optional<std::uint64_t> ProjectorTimeline::shown_at(double t_s) const {
  if (t_s < forgotten_before_s_)
    throw std::out_of_range("ProjectorTimeline: frame on the wall at " + seconds(t_s) +
                            " is forgotten (history kept from " + seconds(forgotten_before_s_) + ")");
  for (auto it = frames_.rbegin(); it != frames_.rend(); ++it) {
    if (it->shown_from_s <= t_s) return it->key;
  }
  return std::nullopt;
}

std::vector<ShownInterval> ProjectorTimeline::take_finished(double now_s) {
  std::vector<ShownInterval> out;
  while (reported_ + 1 < frames_.size() && frames_[reported_ + 1].shown_from_s <= now_s) {
    const Frame& f = frames_[reported_];
    out.push_back(ShownInterval{f.key, f.published_s, f.shown_from_s, frames_[reported_ + 1].shown_from_s});
    ++reported_;
  }
  forget_old(now_s);
  return out;
}

bool ProjectorTimeline::holds(std::uint64_t key) const {
  for (const Frame& f : frames_) {
    if (f.key == key) return true;
  }
  return false;
}

std::vector<std::uint64_t> ProjectorTimeline::keys_from(double t_s) const {
  std::size_t first = 0;
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    if (frames_[i].shown_from_s <= t_s) first = i;
  }
  std::vector<std::uint64_t> keys;
  for (std::size_t i = first; i < frames_.size(); ++i) keys.push_back(frames_[i].key);
  return keys;
}

void ProjectorTimeline::forget_old(double newest_s) {
  const double keep_from_s = newest_s - history_s_;
  // The front ended at frames_[1].shown_from_s; the newest frame is never forgotten.
  while (frames_.size() >= 2 && frames_[1].shown_from_s < keep_from_s) {
    if (reported_ == 0)
      ++unreported_;
    else
      --reported_;
    frames_.pop_front();
    forgotten_before_s_ = frames_.front().shown_from_s;
  }
}

void ProjectorTimeline::clear() {
  frames_.clear();
  reported_ = 0;
  last_published_s_ = -std::numeric_limits<double>::infinity();
  forgotten_before_s_ = -std::numeric_limits<double>::infinity();
}

}  // namespace mpar::sim_rig
