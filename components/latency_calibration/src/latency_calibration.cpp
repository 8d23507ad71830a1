// SPDX-License-Identifier: Apache-2.0
#include "mpar/latency_calibration/latency_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace mpar::latency_calibration {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

std::string fmt_ms(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f ms", s * 1e3);
  return buf;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return kNaN;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  const double upper = *mid;
  const double lower = *std::max_element(v.begin(), mid);
  return 0.5 * (lower + upper);
}

cv::Rect region_of(const std::vector<std::int64_t>& r, cv::Size size) {
  const bool whole = r.size() != 4 || (r[0] == 0 && r[1] == 0 && r[2] == 0 && r[3] == 0);
  if (whole) return cv::Rect(0, 0, size.width, size.height);
  return cv::Rect(static_cast<int>(r[0]), static_cast<int>(r[1]), static_cast<int>(r[2]), static_cast<int>(r[3])) &
         cv::Rect(0, 0, size.width, size.height);
}

// Candidate refresh lattices of the onsets, longest period first. The onsets lie on the lattices
// of the refresh period and of all its divisors; a selection by the camera's exposures also
// concentrates them on the camera period's lattice, so each candidate is only a hypothesis that
// fit_display_lag() tests on every flip. Candidates: the local maxima of the phase concentration
// R = |mean exp(2 pi i onset / T)| over [0.8, 2.5] x `guess_s` that reach `min_concentration`. A
// grid step of T^2 / (10 span) keeps the phase error of the nearest grid point below pi / 10.
struct LatticeFit {
  double period_s = kNaN;
  double phase_s = kNaN;  // an onset time of the lattice
  double concentration = 0.0;
};
std::vector<LatticeFit> refresh_lattices(const std::vector<double>& onsets_s, double guess_s, double min_concentration,
                                         double* highest) {
  std::vector<LatticeFit> out;
  *highest = 0.0;
  if (onsets_s.size() < 2 || !(guess_s > 0.0)) return out;
  const double t0 = onsets_s.front();
  const double span = std::max(onsets_s.back() - t0, guess_s);
  const double lo = 0.8 * guess_s, hi = 2.5 * guess_s;
  const double step = std::max(lo * lo / (10.0 * span), (hi - lo) / 1e6);  // bounded work on long runs
  const auto at = [&](double period) {
    std::complex<double> sum(0.0, 0.0);
    for (double o : onsets_s) sum += std::polar(1.0, 2.0 * kPi * (o - t0) / period);
    return LatticeFit{period, t0 + std::arg(sum) / (2.0 * kPi) * period,
                      std::abs(sum) / static_cast<double>(onsets_s.size())};
  };
  LatticeFit before = at(hi + step), here = at(hi);
  for (double period = hi - step; period >= lo - step; period -= step) {
    const LatticeFit after = at(period);
    *highest = std::max(*highest, here.concentration);
    if (here.concentration >= min_concentration && here.concentration >= before.concentration &&
        here.concentration > after.concentration) {
      out.push_back(here);
    }
    before = here;
    here = after;
  }
  return out;
}

// The display lag L of the lattice model: a frame published at p lights from the first lattice
// point at or after p + L. Every timed flip votes: a sub-frame onset must be that point within
// `tolerance_s`, a bounded onset's interval must contain it. L is the middle of the longest run of
// best-scoring values in [0, max_latency_s] (0.05 ms steps).
struct LagFit {
  double lag_s = kNaN;
  int consistent = 0;
};
LagFit fit_display_lag(const std::vector<const FlipTiming*>& flips, const LatticeFit& lattice, double max_latency_s,
                       double tolerance_s) {
  LagFit fit;
  const double step = 0.05e-3;
  const auto first_point = [&](double t) {
    return lattice.phase_s + std::ceil((t - lattice.phase_s) / lattice.period_s - 1e-9) * lattice.period_s;
  };
  int best = -1;
  double run_start = 0.0, best_start = 0.0, best_end = 0.0;
  bool in_run = false;
  for (double lag = 0.0; lag <= max_latency_s; lag += step) {
    int score = 0;
    for (const auto* f : flips) {
      const double onset = first_point(f->flip.published_s + lag);
      if (onset >= f->onset_min_s - tolerance_s && onset <= f->onset_max_s + tolerance_s) ++score;
    }
    if (score > best) {
      best = score;
      run_start = best_start = best_end = lag;
      in_run = true;
    } else if (score == best) {
      if (!in_run) run_start = lag;
      in_run = true;
      if (lag - run_start > best_end - best_start) {
        best_start = run_start;
        best_end = lag;
      }
    } else {
      in_run = false;
    }
  }
  fit.lag_s = 0.5 * (best_start + best_end);
  fit.consistent = best;
  return fit;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Sequencer

FlipSequencer::FlipSequencer(const LatencySettings& settings)
    : settings_(settings), rng_(static_cast<std::uint64_t>(settings.seed)) {
  settings_.validate();
}

int FlipSequencer::draw_hold() {
  std::uniform_int_distribution<int> hold(settings_.hold_frames_min, settings_.hold_frames_max);
  return hold(rng_);
}

SequencerStep FlipSequencer::on_frame() {
  SequencerStep step;
  if (finished_) {
    step.level = level_;
    step.finished = true;
    return step;
  }
  if (!started_) {
    // The first answer sets the first level; it is a flip the estimator does not time (the level
    // before it is whatever the projector showed).
    started_ = true;
    level_ = Level::dark;
    frames_left_ = settings_.lead_in_frames;
    step.level = level_;
    step.flip = true;
    return step;
  }
  --frames_left_;
  if (frames_left_ > 0) {
    step.level = level_;
    return step;
  }
  if (measured_ >= settings_.flips) {
    finished_ = true;
    step.level = level_;
    step.finished = true;
    return step;
  }
  level_ = level_ == Level::dark ? Level::bright : Level::dark;
  ++measured_;
  // The last flip is held too, so that its onset is seen before the run ends.
  frames_left_ = draw_hold();
  step.level = level_;
  step.flip = true;
  step.measured = true;
  if (settings_.publish_dither_s > 0.0) {
    std::uniform_real_distribution<double> dither(0.0, settings_.publish_dither_s);
    step.publish_delay_s = dither(rng_);
  }
  return step;
}

// ---------------------------------------------------------------------------------------------
// Images

cv::Mat render_level(Level level, cv::Size size, const LatencySettings& settings) {
  cv::Mat image(size, CV_8UC1, cv::Scalar(settings.dark_value));
  if (level == Level::bright) {
    const cv::Rect r = region_of(settings.projector_region_px, size);
    if (r.area() > 0) image(r).setTo(cv::Scalar(settings.bright_value));
  }
  return image;
}

double mean_grey(const cv::Mat& image, const std::vector<std::int64_t>& region_px) {
  if (image.empty()) return kNaN;
  const cv::Rect r = region_of(region_px, image.size());
  if (r.area() <= 0) return kNaN;
  const cv::Scalar m = cv::mean(image(r));
  double grey = 0.0;
  for (int c = 0; c < image.channels(); ++c) grey += m[c];
  grey /= image.channels();
  if (image.depth() == CV_16U) grey *= 255.0 / 65535.0;
  return grey;
}

// ---------------------------------------------------------------------------------------------
// Estimator

LatencyResult estimate_latency(std::vector<CameraSample> frames, const std::vector<Flip>& flips,
                               const LatencySettings& s) {
  LatencyResult r;
  r.refresh_period_s = kNaN;
  r.display_lag_s = kNaN;
  const auto fail = [&r](Code code, std::string detail) {
    r.outcome = Outcome::failure(code, std::move(detail));
    return r;
  };
  for (const auto& f : frames) {
    if (!std::isfinite(f.stamp_s) || !std::isfinite(f.exposure_s) || f.exposure_s < 0.0 || !std::isfinite(f.grey)) {
      return fail(Code::invalid_input, "camera frame: non-finite stamp, grey or exposure, or exposure < 0");
    }
  }
  for (std::size_t i = 0; i < flips.size(); ++i) {
    if (!std::isfinite(flips[i].published_s)) return fail(Code::invalid_input, "flip: non-finite published_s");
    if (i > 0 && flips[i].published_s < flips[i - 1].published_s) {
      return fail(Code::invalid_input, "flips: published_s not in publish order");
    }
  }
  std::sort(frames.begin(), frames.end(),
            [](const CameraSample& a, const CameraSample& b) { return a.stamp_s < b.stamp_s; });

  // A repeated level is no change: keep the flips that change it (the first sets it).
  std::vector<Flip> changes;
  for (const auto& f : flips) {
    if (changes.empty() || f.level != changes.back().level) changes.push_back(f);
  }
  r.flips_published = changes.empty() ? 0 : static_cast<int>(changes.size()) - 1;
  if (r.flips_published == 0) return fail(Code::insufficient_data, "no flip published (a level change is needed)");
  if (frames.size() < 3) return fail(Code::insufficient_data, "fewer than 3 camera frames");

  // Levels: split at the middle of the grey range, keep the settled frames (both neighbours on the
  // same side: no change inside them), and take each side's median.
  const auto [min_it, max_it] = std::minmax_element(
      frames.begin(), frames.end(), [](const CameraSample& a, const CameraSample& b) { return a.grey < b.grey; });
  const double split = 0.5 * (min_it->grey + max_it->grey);
  std::vector<double> dark, bright;
  for (std::size_t k = 1; k + 1 < frames.size(); ++k) {
    const bool hi = frames[k].grey > split;
    if ((frames[k - 1].grey > split) == hi && (frames[k + 1].grey > split) == hi) {
      (hi ? bright : dark).push_back(frames[k].grey);
    }
  }
  if (dark.empty() || bright.empty()) {
    return fail(Code::quality_gate, "min_contrast_grey: no settled dark or no settled bright camera frames");
  }
  r.dark_grey = median_of(dark);
  r.bright_grey = median_of(bright);
  const double contrast = r.bright_grey - r.dark_grey;
  if (!(contrast >= s.min_contrast_grey)) {
    return fail(Code::quality_gate, "min_contrast_grey: settled bright - dark = " + fmt(contrast) + " grey < " +
                                        fmt(s.min_contrast_grey) + ": the camera does not see the projector change");
  }
  std::vector<double> deviation;
  for (double g : dark) deviation.push_back(std::abs(g - r.dark_grey));
  const double noise_grey = 1.4826 * median_of(deviation);

  // Each measured flip: the first frame (after the publish, before the next flip's publish, within
  // max_latency_s) whose changed fraction f = (grey - dark) / contrast (or its mirror for a change to
  // dark) reaches the margin. With the exposure known, a partial f times the onset inside the
  // exposure: onset = exposure end - f * exposure. A fully changed first frame only bounds the onset
  // between the end of the previous exposure and the start of its own; with the exposure unknown,
  // frames are samples at their stamps and f >= 0.5 counts as changed.
  const double inf = std::numeric_limits<double>::infinity();
  int inconsistent = 0;
  std::vector<double> exposures;
  for (std::size_t i = 1; i < changes.size(); ++i) {
    FlipTiming t;
    t.flip = changes[i];
    const double p = changes[i].published_s;
    const double next = i + 1 < changes.size() ? changes[i + 1].published_s : inf;
    const bool to_bright = changes[i].level == Level::bright;
    const auto changed = [&](const CameraSample& f) {
      const double x = (f.grey - r.dark_grey) / contrast;
      return std::clamp(to_bright ? x : 1.0 - x, 0.0, 1.0);
    };
    std::size_t first = frames.size();
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const CameraSample& f = frames[k];
      const double start = f.stamp_s - 0.5 * f.exposure_s, end = f.stamp_s + 0.5 * f.exposure_s;
      if (end <= p) continue;  // ended before the publish: cannot show it
      if (start >= next || start > p + s.max_latency_s) break;
      const double threshold = f.exposure_s > 0.0 ? s.partial_margin : 0.5;
      if (changed(f) >= std::max(threshold, 1e-9)) {
        first = k;
        break;
      }
    }
    // The change is only seen when the frame before the first changed one still shows the old
    // level (a flip to the level already on the wall, e.g. a hung projector, shows no change).
    if (first == frames.size() || first == 0 || changed(frames[first - 1]) >= 0.5) {
      r.flips.push_back(t);
      continue;
    }
    t.seen = true;
    const CameraSample& f = frames[first];
    double fraction = changed(f);
    if (f.exposure_s > 0.0 && fraction <= 1.0 - s.partial_margin) {
      // The fraction from the frames on either side (the old level just before, the new one just
      // after) rather than the run's settled levels: a drift of the scene's grey between flips
      // (ambient light, a moving view) then does not move the onset.
      if (first + 1 < frames.size()) {
        const CameraSample& after = frames[first + 1];
        const double old_grey = frames[first - 1].grey, new_grey = after.grey;
        if (after.stamp_s - 0.5 * after.exposure_s < next && changed(after) >= 0.5 &&
            std::abs(new_grey - old_grey) >= s.min_contrast_grey) {
          fraction = std::clamp((f.grey - old_grey) / (new_grey - old_grey), 0.0, 1.0);
        }
      }
      t.sub_frame = true;
      t.onset_s = f.stamp_s + 0.5 * f.exposure_s - fraction * f.exposure_s;
      t.onset_min_s = t.onset_max_s = t.onset_s;
      exposures.push_back(f.exposure_s);
    } else {
      double lo = p, hi = f.stamp_s;
      if (f.exposure_s > 0.0) hi = f.stamp_s - 0.5 * f.exposure_s + s.partial_margin * f.exposure_s;
      if (first > 0) {
        const CameraSample& prev = frames[first - 1];
        const double prev_end = prev.exposure_s > 0.0
                                    ? prev.stamp_s + 0.5 * prev.exposure_s - s.partial_margin * prev.exposure_s
                                    : prev.stamp_s;
        lo = std::max(lo, prev_end);
      }
      t.onset_min_s = lo;
      t.onset_max_s = std::max(lo, hi);
      t.onset_s = 0.5 * (t.onset_min_s + t.onset_max_s);
    }
    t.latency_s = t.onset_s - p;
    // A change seen before its publish (beyond the timing noise) or one that goes back before the
    // next flip is not this flip's onset.
    const double tolerance = std::max(1e-3, 3.0 * noise_grey / contrast * f.exposure_s);
    if (t.onset_max_s < p - tolerance) t.consistent = false;
    for (std::size_t k = first + 1; k < frames.size() && t.consistent; ++k) {
      const CameraSample& g = frames[k];
      if (g.stamp_s - 0.5 * g.exposure_s >= next || g.stamp_s > p + s.max_latency_s + 1.0) break;
      if (changed(g) < 0.5) t.consistent = false;
    }
    if (!t.consistent) ++inconsistent;
    r.flips.push_back(t);
  }

  std::vector<const FlipTiming*> seen, timed;
  for (const auto& t : r.flips) {
    if (t.seen) seen.push_back(&t);
    if (t.seen && t.consistent && t.sub_frame) timed.push_back(&t);
  }
  r.flips_seen = static_cast<int>(seen.size());
  if (seen.empty()) {
    return fail(Code::insufficient_data, "no flip seen: none of " + std::to_string(r.flips_published) +
                                             " flips appeared within max_latency_s = " + fmt_ms(s.max_latency_s));
  }
  if (inconsistent > s.max_inconsistent_fraction * static_cast<double>(seen.size())) {
    return fail(Code::quality_gate,
                "max_inconsistent_fraction: " + std::to_string(inconsistent) + " of " + std::to_string(seen.size()) +
                    " seen flips changed back before the next flip or appeared before their publish");
  }
  r.sub_frame = static_cast<int>(timed.size()) >= s.min_flips_used;
  if (!r.sub_frame) {
    timed.clear();
    for (const auto* t : seen) {
      if (t->consistent) timed.push_back(t);
    }
  }
  r.flips_used = static_cast<int>(timed.size());
  if (r.flips_used < s.min_flips_used) {
    return fail(Code::insufficient_data, "min_flips_used: " + std::to_string(r.flips_used) + " timed flips < " +
                                             std::to_string(s.min_flips_used) + " (" + std::to_string(seen.size()) +
                                             " of " + std::to_string(r.flips_published) + " seen)");
  }
  double sum = 0.0, sum2 = 0.0, half_width = 0.0;
  r.min_s = inf;
  r.max_s = -inf;
  for (const auto* t : timed) {
    sum += t->latency_s;
    sum2 += t->latency_s * t->latency_s;
    r.min_s = std::min(r.min_s, t->latency_s);
    r.max_s = std::max(r.max_s, t->latency_s);
    half_width += 0.5 * (t->onset_max_s - t->onset_min_s);
  }
  const double n = static_cast<double>(timed.size());
  r.sample_mean_s = sum / n;
  r.std_s = n > 1 ? std::sqrt(std::max(0.0, (sum2 - n * r.sample_mean_s * r.sample_mean_s) / (n - 1))) : 0.0;
  r.publish_to_photon_s = r.sample_mean_s;
  r.resolution_s = r.sub_frame ? noise_grey / contrast * median_of(exposures) : half_width / n;
  if (r.max_s - r.min_s > s.max_latency_spread_s) {
    return fail(Code::quality_gate, "max_latency_spread_s: latencies span " + fmt_ms(r.min_s) + " .. " +
                                        fmt_ms(r.max_s) + ", more than " + fmt_ms(s.max_latency_spread_s));
  }

  // The refresh: the sub-frame onsets lie on the lattice of the refresh (boundary + display lag).
  // With it every seen flip, bounded ones included, places the display lag (fit_display_lag), and
  // the mean latency over publishes at uniform refresh phase is lag + period / 2. Whether an onset
  // lands inside an exposure can depend on its refresh wait (always in lock-step, where the
  // publishes keep one phase to the camera frames): the lattice model uses every flip, so that
  // selection does not bias it as it biases the sample mean.
  if (!r.sub_frame) {
    r.refresh_note = "onsets bounded by whole frames only (exposure unknown or too few onsets inside exposures)";
  } else if (r.max_s - r.min_s < 1e-3) {
    r.refresh_note =
        "latency constant within 1 ms: the publishes do not sample the refresh phase (projector and "
        "camera locked, or no refresh quantisation)";
  } else {
    std::vector<double> onsets;
    for (const auto* t : timed) onsets.push_back(t->onset_s);
    std::sort(onsets.begin(), onsets.end());
    const double guess = (r.max_s - r.min_s) * (n + 1.0) / std::max(1.0, n - 1.0);
    std::vector<const FlipTiming*> usable;
    for (const auto* t : seen) {
      if (t->consistent) usable.push_back(t);
    }
    const int needed = static_cast<int>(std::ceil(0.9 * static_cast<double>(usable.size())));
    const double tolerance = std::max(s.onset_tolerance_s, 3.0 * r.resolution_s);
    double highest = 0.0;
    const std::vector<LatticeFit> lattices = refresh_lattices(onsets, guess, 0.8, &highest);
    int best_consistent = -1;
    double best_period = kNaN;
    for (const LatticeFit& lattice : lattices) {
      const LagFit lag = fit_display_lag(usable, lattice, s.max_latency_s, tolerance);
      if (lag.consistent >= needed) {
        r.refresh_period_s = lattice.period_s;
        r.display_lag_s = lag.lag_s;
        r.publish_to_photon_s = lag.lag_s + 0.5 * lattice.period_s;
        break;
      }
      if (lag.consistent > best_consistent) {
        best_consistent = lag.consistent;
        best_period = lattice.period_s;
      }
    }
    if (lattices.empty()) {
      r.refresh_note = "onsets do not lie on one refresh lattice (phase concentration " + fmt(highest) + ")";
    } else if (std::isnan(r.refresh_period_s)) {
      r.refresh_note = "no refresh lattice explains 90 % of the flips (best: period " + fmt_ms(best_period) + ", " +
                       std::to_string(best_consistent) + " of " + std::to_string(usable.size()) + ")";
    }
  }

  if (!r.sub_frame) {
    r.outcome = Outcome::failure(
        Code::degraded, "frame-period resolution: onsets bounded by whole frames (+-" + fmt_ms(r.resolution_s) +
                            " per flip)" +
                            (s.camera_exposure_s > 0.0 ? ": too few onsets inside exposures" : ": exposure unknown"));
  }
  return r;
}

std::string result_yaml(const LatencyResult& r, const std::string& date_utc) {
  std::ostringstream out;
  out.precision(9);
  const auto num = [](double v) {
    if (std::isnan(v)) return std::string(".nan");
    std::ostringstream o;
    o.precision(9);
    o << v;
    return o.str();
  };
  out << "# Projector latency measured by latency_calibration: publish -> first photon, seconds.\n";
  out << "publish_to_photon_s: " << num(r.publish_to_photon_s) << "\n";
  out << "std_s: " << num(r.std_s) << "\n";
  out << "min_s: " << num(r.min_s) << "\n";
  out << "max_s: " << num(r.max_s) << "\n";
  out << "sample_mean_s: " << num(r.sample_mean_s) << "\n";
  out << "refresh_period_s: " << num(r.refresh_period_s) << "\n";
  out << "display_lag_s: " << num(r.display_lag_s) << "\n";
  out << "resolution_s: " << num(r.resolution_s) << "\n";
  out << "sub_frame: " << (r.sub_frame ? "true" : "false") << "\n";
  out << "flips_used: " << r.flips_used << "\n";
  out << "flips_seen: " << r.flips_seen << "\n";
  out << "flips_published: " << r.flips_published << "\n";
  out << "dark_grey: " << num(r.dark_grey) << "\n";
  out << "bright_grey: " << num(r.bright_grey) << "\n";
  out << "outcome: " << code_name(r.outcome.code) << "\n";
  std::string detail = r.outcome.detail;
  std::replace(detail.begin(), detail.end(), '"', '\'');
  out << "detail: \"" << detail << "\"\n";
  out << "date: \"" << date_utc << "\"\n";
  return out.str();
}

}  // namespace mpar::latency_calibration
