// SPDX-License-Identifier: Apache-2.0
// Motion benchmark (issue 15, "registered while moving"): planar MPAR on the moving simulated rig
// (bringup/sim_motion.launch.yaml) run twice under mpar_launch as a child process:
//  1. lock-step with the modelled time line (params/sim_motion.yaml): the photon table per
//     trajectory phase and projection mode (odometry-fused prediction, vision-only, none) read
//     from the three evaluators' photon_error.csv;
//  2. real time (params/overrides/sim_motion_realtime.yaml on top): sim time runs with the wall clock, so the
//     pipeline's own processing time counts. While it runs this process subscribes (loopback only)
//     to camera/camera_info, tags/detections, pose/tracking, the loop's projection/frame_timing and
//     the sim's ground_truth/projector/shown and reports the latency of every stage from the camera
//     stamp (mid-exposure; arrival here on the system clock, which real time stamps with); plus that
//     run's photon table.
//
//   mpar_motion_bench [--json FILE] [--realtime-seconds S] [--only lockstep|realtime]
//
// --realtime-seconds: length of the real-time run in sim (= wall) time from the first camera frame
// (default 30 s: the 30.4 s trajectory; the run stops 1 s after that). Figures per frame: the evaluator's frame median
// (mm) of the mean-position error over the interval the frame is on the wall; the table's median / p95 are over those
// frame medians.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <mpar/bench/json_report.hpp>
#include <mpar/msgs/apriltag_msgs/AprilTagDetectionArray.hpp>
#include <mpar/msgs/mpar_msgs/ProjectorFrameTiming.hpp>
#include <mpar/msgs/mpar_msgs/ProjectorShown.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>

#include "../support/closed_loop.hpp"

using namespace mpar;
using namespace std::chrono_literals;

namespace {

const char* const kModes[] = {"odometry", "vision", "off"};
const std::vector<std::string> kPhaseColumns = {"mode",      "phase",       "frames",          "content frames",
                                                "median mm", "p95 mm",      "smear median mm", "horizon median ms",
                                                "stops",     "overshoot mm"};

// Nearest-rank quantile (the smallest value with at least q of the set at or below it); NaN for none.
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(q * static_cast<double>(v.size()));
  const auto i = static_cast<std::size_t>(std::clamp(rank - 1.0, 0.0, static_cast<double>(v.size() - 1)));
  return v[i];
}

double number(const mpar_test::CsvRow& r, const std::string& key) {
  const auto it = r.find(key);
  if (it == r.end() || it->second.empty()) return std::nan("");
  return std::strtod(it->second.c_str(), nullptr);  // "nan" parses as NaN
}

/// One trajectory phase (or "all") of one mode's photon_error.csv.
struct PhaseFigures {
  int frames = 0, content = 0, stops = 0;
  std::vector<double> median_mm, smear_mm, horizon_ms;
  double overshoot_mm = std::nan("");  // NaN: no stop in the phase
};

/// Phases in the order of their first shown frame, then "all".
struct PhaseTable {
  std::vector<std::string> order;
  std::map<std::string, PhaseFigures> by_phase;
  std::size_t rows = 0;
  std::string bad_rows;
};

// Stopped: the evaluator's true speed and rate at most these (its photon_stopped_* defaults); a
// stop is a stopped frame after a moving one, its overshoot the largest frame median shown within
// kOvershootWindowS after it, charged to the stop's phase.
constexpr double kStoppedSpeedMps = 0.002, kStoppedRateDps = 0.2, kOvershootWindowS = 0.5;

PhaseTable read_phases(const std::string& csv) {
  PhaseTable t;
  const auto rows = mpar_test::read_csv_rows(csv, t.bad_rows);
  t.rows = rows.size();
  bool moving = false;
  double stop_s = -1.0;
  std::string stop_phase;
  for (const auto& r : rows) {
    std::string phase = r.count("phase") ? r.at("phase") : "";
    if (phase.empty()) phase = "(none)";
    if (!t.by_phase.count(phase)) t.order.push_back(phase);
    const double stamp_s = number(r, "stamp_s");
    const bool stopped = number(r, "speed_mps") <= kStoppedSpeedMps && number(r, "angular_rate_dps") <= kStoppedRateDps;
    const bool stop = stopped && moving;
    moving = !stopped;
    if (stop) {
      stop_s = stamp_s;
      stop_phase = phase;
    }
    for (const std::string& key : {phase, std::string("all")}) {
      PhaseFigures& p = t.by_phase[key];
      ++p.frames;
      if (stop) ++t.by_phase[key == "all" ? key : stop_phase].stops;
      const double median = number(r, "median_mm");
      if (r.count("content") == 0 || r.at("content") != "1" || !std::isfinite(median)) continue;
      ++p.content;
      p.median_mm.push_back(median);
      p.smear_mm.push_back(number(r, "smear_mm"));
      p.horizon_ms.push_back(number(r, "horizon_ms"));
    }
    const double median = number(r, "median_mm");
    if (stop_s >= 0.0 && stamp_s - stop_s <= kOvershootWindowS && r.count("content") && r.at("content") == "1" &&
        std::isfinite(median)) {
      for (const std::string& key : {stop_phase, std::string("all")}) {
        double& o = t.by_phase[key].overshoot_mm;
        o = std::isfinite(o) ? std::max(o, median) : median;
      }
    }
  }
  // A phase whose stops saw no content frame after them still has a stop: overshoot stays NaN.
  t.order.push_back("all");
  t.by_phase["all"];
  return t;
}

/// Reads the three modes' CSVs under `dir` into `table` (one row per mode x phase) and stdout.
std::map<std::string, PhaseTable> photon_table(const std::string& dir, bench::Table& table, bench::JsonReport& report,
                                               const std::string& run) {
  std::map<std::string, PhaseTable> out;
  std::printf("%-9s %-13s %6s %7s %9s %8s %9s %10s %5s %12s\n", "mode", "phase", "frames", "content", "median_mm",
              "p95_mm", "smear_mm", "horizon_ms", "stops", "overshoot_mm");
  for (const char* mode : kModes) {
    const std::string csv = dir + "/" + mode + "/photon_error.csv";
    PhaseTable t = read_phases(csv);
    if (t.rows == 0) report.note(run + ": " + csv + " has no rows (missing or empty)");
    if (!t.bad_rows.empty()) report.note(run + ": malformed rows: " + t.bad_rows);
    for (const auto& phase : t.order) {
      const PhaseFigures& p = t.by_phase.at(phase);
      const double med = quantile(p.median_mm, 0.5), p95 = quantile(p.median_mm, 0.95);
      const double smear = quantile(p.smear_mm, 0.5), horizon = quantile(p.horizon_ms, 0.5);
      std::printf("%-9s %-13s %6d %7d %9.2f %8.2f %9.2f %10.1f %5d %12.2f\n", mode, phase.c_str(), p.frames, p.content,
                  med, p95, smear, horizon, p.stops, p.overshoot_mm);
      table.row({mode, phase, p.frames, p.content, med, p95, smear, horizon, p.stops, p.overshoot_mm});
    }
    out[mode] = std::move(t);
  }
  return out;
}

/// The sim_rig camera timing in effect: sim_motion.yaml, then the overrides file on top.
struct CameraModel {
  double rate_hz = 30.0, exposure_s = 0.0, transfer_s = 0.0;
  int exposure_samples = 1;
};

void read_camera_model(const std::string& file, CameraModel& m) {
  const YAML::Node p = YAML::LoadFile(file)["sim_rig"]["ros__parameters"];
  if (!p) return;
  if (p["rate_hz"]) m.rate_hz = p["rate_hz"].as<double>();
  if (p["camera_exposure_s"]) m.exposure_s = p["camera_exposure_s"].as<double>();
  if (p["transfer_delay_s"]) m.transfer_s = p["transfer_delay_s"].as<double>();
  if (p["exposure_samples"]) m.exposure_samples = p["exposure_samples"].as<int>();
}

double seconds(const builtin_interfaces::msg::Time& t) { return rt::Time::from_msg(t).seconds(); }

/// What this process heard during the real-time run, keyed by the camera stamp (ns).
struct Heard {
  std::mutex mutex;
  std::map<std::int64_t, mpar_msgs::msg::ProjectorFrameTiming> timing;
  std::map<std::int64_t, mpar_msgs::msg::ProjectorShown> shown;
  std::vector<std::int64_t> camera_stamps_ns;
  // Arrival in this process (system clock, the stamps' clock in real time) minus the stamp, per
  // stage and stamp (ns).
  std::map<std::int64_t, double> camera_ms, detections_ms, tracking_ms;
  std::atomic<std::int64_t> last_heard_ns{0}, first_camera_ns{0};  // steady clock
};

int run_lockstep(bench::JsonReport& report, const std::string& work) {
  const std::string dir = work + "/lockstep";
  std::fprintf(stderr, "lock-step run (bringup/sim_motion.launch.yaml, about 90-120 s)...\n");
  const auto t0 = std::chrono::steady_clock::now();
  const int code = mpar_test::run_launch(
      {std::string(MPAR_BRINGUP_DIR) + "/sim_motion.launch.yaml", "output_dir:=" + dir, "ns:=/motion_bench_lockstep"},
      work + "/lockstep.log", 600);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report.setting("lockstep_exit_code", code);
  report.setting("lockstep_wall_s", wall_s);
  if (code != 0)
    report.note("lock-step run: mpar_launch exit code " + std::to_string(code) + ", log " + work + "/lockstep.log");
  std::printf("\nlock-step (modelled time line of params/sim_motion.yaml), %.0f s wall, exit %d\n", wall_s, code);
  auto& table =
      report.table("lock-step photon table (frame medians of the mean-position error at photon time)", kPhaseColumns);
  const auto modes = photon_table(dir, table, report, "lock-step");
  // Issue 15's targets, odometry-fused prediction with the true calibration.
  const auto& odo = modes.at("odometry").by_phase;
  auto fig = [&](const std::string& phase, double q) {
    return odo.count(phase) ? quantile(odo.at(phase).median_mm, q) : std::nan("");
  };
  report.target("lock-step odometry lateral_0.5 median", fig("lateral_0.5", 0.5), "<=", 2.0, "mm");
  report.target("lock-step odometry lateral_0.5 p95", fig("lateral_0.5", 0.95), "<=", 5.0, "mm");
  report.target("lock-step odometry lateral_0.25 median", fig("lateral_0.25", 0.5), "<=", 1.0, "mm");
  report.target("lock-step odometry turn_20 median", fig("turn_20", 0.5), "<=", 3.0, "mm");
  report.target("lock-step odometry stop_and_go median", fig("stop_and_go", 0.5), "<=", 3.0, "mm");
  report.target("lock-step odometry overshoot after a stop",
                odo.count("stop_and_go") ? odo.at("stop_and_go").overshoot_mm : std::nan(""), "<=", 10.0, "mm");
  return code;
}

int run_realtime(bench::JsonReport& report, const std::string& work, double run_s) {
  const std::string share = rt::share_dir();
  const std::string overrides = share + "/params/overrides/sim_motion_realtime.yaml";
  CameraModel cam;
  read_camera_model(share + "/params/sim_motion.yaml", cam);
  read_camera_model(overrides, cam);
  const double modelled_s = cam.exposure_s / 2.0 + cam.transfer_s;
  const auto steps = static_cast<long>(std::lround(run_s * cam.rate_hz));
  const std::string dir = work + "/realtime";
  const std::string ns = "/motion_bench_realtime";

  Heard heard;
  rt::NodeOptions o;
  o.name = "motion_bench_listener";
  o.namespace_ = ns;
  o.parameter_overrides = {{"use_sim_time", "false"}};
  auto node = std::make_shared<rt::Node>(o);
  auto heard_now = [&heard] { heard.last_heard_ns = rt::steady_now_ns(); };
  auto timing_sub = node->create_subscription<mpar_msgs::msg::ProjectorFrameTiming>(
      "odometry/projection/frame_timing", rt::QoS().keep_last(50), [&](const auto& m) {
        std::lock_guard<std::mutex> l(heard.mutex);
        heard.timing[rt::Time::from_msg(m->header().stamp()).ns] = *m;
        heard_now();
      });
  auto shown_sub = node->create_subscription<mpar_msgs::msg::ProjectorShown>(
      "ground_truth/projector/shown", rt::QoS().keep_last(50), [&](const auto& m) {
        std::lock_guard<std::mutex> l(heard.mutex);
        heard.shown[rt::Time::from_msg(m->header().stamp()).ns] = *m;
        heard_now();
      });
  auto info_sub = node->create_subscription<sensor_msgs::msg::CameraInfo>(
      "camera/camera_info", rt::QoS().keep_last(5), [&](const auto& m) {
        std::lock_guard<std::mutex> l(heard.mutex);
        const std::int64_t stamp_ns = rt::Time::from_msg(m->header().stamp()).ns;
        heard.camera_stamps_ns.push_back(stamp_ns);
        heard.camera_ms[stamp_ns] = static_cast<double>(rt::system_now_ns() - stamp_ns) * 1e-6;
        if (heard.first_camera_ns == 0) heard.first_camera_ns = rt::steady_now_ns();
        heard_now();
      });
  auto detections_sub = node->create_subscription<apriltag_msgs::msg::AprilTagDetectionArray>(
      "tags/detections", rt::QoS().keep_last(10), [&](const auto& m) {
        std::lock_guard<std::mutex> l(heard.mutex);
        const std::int64_t stamp_ns = rt::Time::from_msg(m->header().stamp()).ns;
        heard.detections_ms[stamp_ns] = static_cast<double>(rt::system_now_ns() - stamp_ns) * 1e-6;
      });
  auto tracking_sub = node->create_subscription<mpar_msgs::msg::TrackingStatus>(
      "pose/tracking", rt::QoS().keep_last(10), [&](const auto& m) {
        std::lock_guard<std::mutex> l(heard.mutex);
        const std::int64_t stamp_ns = rt::Time::from_msg(m->header().stamp()).ns;
        heard.tracking_ms[stamp_ns] = static_cast<double>(rt::system_now_ns() - stamp_ns) * 1e-6;
      });
  rt::Executor executor(1);
  executor.add_node(node);
  executor.start();

  std::fprintf(stderr, "real-time run (%ld camera steps, params/overrides/sim_motion_realtime.yaml on top)...\n",
               steps);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid =
      mpar_test::spawn_process(rt::executable_dir() + "/mpar_launch",
                               {std::string(MPAR_BRINGUP_DIR) + "/sim_motion.launch.yaml", "output_dir:=" + dir,
                                "ns:=" + ns, "overrides:=" + overrides, "frames:=" + std::to_string(steps)},
                               work + "/realtime.log");
  // The run ends by itself when the first evaluator has counted `frames` results: at the set rate
  // after run_s. A camera slower than its rate (real time not kept) or a dropped frame would make
  // the sim time run past the trajectory or the run never end, so the launcher is interrupted
  // (SIGINT: the evaluators write their CSVs on exit) once run_s of sim time have passed since the
  // first camera frame (+ 1 s for the last frames to reach the wall), or once nothing was heard
  // for 5 s (the sim stopped), or at a deadline.
  bool interrupted = false;
  int code = 0;
  const auto deadline = t0 + std::chrono::duration<double>(run_s * 2.0 + 90.0);
  const auto run_ns = static_cast<std::int64_t>((run_s + 1.0) * 1e9);
  for (;;) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      break;
    }
    const std::int64_t now = rt::steady_now_ns(), last = heard.last_heard_ns, first = heard.first_camera_ns;
    const bool silent = last > 0 && now - last > 5'000'000'000LL;
    const bool done = first > 0 && now - first > run_ns;
    if (silent || done || std::chrono::steady_clock::now() > deadline) {
      interrupted = true;
      kill(pid, SIGINT);
      code = mpar_test::wait_process(pid, 60);
      break;
    }
    std::this_thread::sleep_for(100ms);
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  executor.stop();

  report.setting("realtime_steps", steps);
  report.setting("realtime_wall_s", wall_s);
  report.setting("realtime_interrupted", interrupted);
  report.setting("realtime_exposure_samples", cam.exposure_samples);
  if (code != 0) report.note("real-time run: mpar_launch exit code " + std::to_string(code));
  if (interrupted) {
    report.note(
        "real-time run: ended by SIGINT after the run's time (the evaluator had not counted a result per "
        "camera step: the camera ran slower than its rate or frames were dropped on the way)");
  }

  std::lock_guard<std::mutex> l(heard.mutex);
  // Camera rate achieved: camera_info stamps over their span.
  double rate_hz = std::nan("");
  if (heard.camera_stamps_ns.size() > 1) {
    std::sort(heard.camera_stamps_ns.begin(), heard.camera_stamps_ns.end());
    const double span_s = static_cast<double>(heard.camera_stamps_ns.back() - heard.camera_stamps_ns.front()) * 1e-9;
    rate_hz = static_cast<double>(heard.camera_stamps_ns.size() - 1) / span_s;
  }
  std::vector<double> pose_ms, published_ms, predicted_ms, first_light_ms, middle_ms, on_wall_ms, photon_err_ms,
      publish_to_light_ms, camera_ms, detections_ms, tracking_ms;
  std::size_t content = 0, shown_content = 0;
  for (const auto& [stamp_ns, t] : heard.timing) {
    if (!t.content()) continue;
    ++content;
    const double stamp_s = static_cast<double>(stamp_ns) * 1e-9;
    // The same frames in every row: the content frames (this process heard most of their stages).
    for (auto [from, to] : {std::pair{&heard.camera_ms, &camera_ms}, std::pair{&heard.detections_ms, &detections_ms},
                            std::pair{&heard.tracking_ms, &tracking_ms}}) {
      if (const auto it = from->find(stamp_ns); it != from->end()) to->push_back(it->second);
    }
    pose_ms.push_back(t.pose_received_s() * 1e3);
    published_ms.push_back(t.published_s() * 1e3);
    predicted_ms.push_back((seconds(t.photon_time()) - stamp_s) * 1e3);
    const auto s = heard.shown.find(stamp_ns);
    if (s == heard.shown.end()) continue;  // dropped at the projector (replaced within a refresh) or not heard
    ++shown_content;
    const double from_s = seconds(s->second.shown_from()), until_s = seconds(s->second.shown_until());
    first_light_ms.push_back((from_s - stamp_s) * 1e3);
    publish_to_light_ms.push_back((from_s - stamp_s - t.published_s()) * 1e3);
    middle_ms.push_back(((from_s + until_s) / 2.0 - stamp_s) * 1e3);
    on_wall_ms.push_back((until_s - from_s) * 1e3);
    photon_err_ms.push_back((seconds(t.photon_time()) - (from_s + until_s) / 2.0) * 1e3);
  }
  std::printf(
      "\nreal time (params/overrides/sim_motion_realtime.yaml on params/sim_motion.yaml), %.0f s wall, exit %d\n",
      wall_s, code);
  std::printf(
      "camera frames heard %zu at %.2f Hz (set %.1f Hz); projector frames %zu: fail-safe %zu, with content %zu, "
      "of them shown %zu\n",
      heard.camera_stamps_ns.size(), rate_hz, cam.rate_hz, heard.timing.size(), heard.timing.size() - content, content,
      shown_content);
  report.setting("realtime_camera_frames", heard.camera_stamps_ns.size());
  report.setting("realtime_camera_rate_hz", rate_hz);
  report.setting("realtime_content_frames", content);
  report.setting("realtime_fail_safe_frames", heard.timing.size() - content);
  report.setting("realtime_content_frames_shown", shown_content);
  if (std::isfinite(rate_hz) && rate_hz < 0.98 * cam.rate_hz) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "real time did not keep %.0f Hz on this machine: the camera ran at %.2f Hz",
                  cam.rate_hz, rate_hz);
    report.note(buf);
  }
  auto& lat = report.table("real-time latency per stage from the camera stamp (mid-exposure), loop = odometry",
                           {"stage", "median ms", "p95 ms", "n"});
  std::printf("%-52s %9s %9s %6s\n", "stage (ms after the camera stamp)", "median", "p95", "n");
  auto row = [&](const std::string& name, const std::vector<double>& v) {
    std::printf("%-52s %9.2f %9.2f %6zu\n", name.c_str(), quantile(v, 0.5), quantile(v, 0.95), v.size());
    lat.row({name, quantile(v, 0.5), quantile(v, 0.95), v.size()});
  };
  row("exposure/2 + transfer (modelled)", std::vector<double>(content, modelled_s * 1e3));
  // Heard by this process: includes the delivery to another process (and its scheduling on the
  // loaded machine), which the pipeline's own nodes, composed in one container, do not pay.
  row("camera frame published (camera_info, heard by the bench)", camera_ms);
  row("tags/detections (heard by the bench)", detections_ms);
  row("pose/tracking (heard by the bench)", tracking_ms);
  row("pose received by projection_planar", pose_ms);
  row("projector frame published", published_ms);
  row("photon time predicted (frame_timing.photon_time)", predicted_ms);
  row("first light (shown_from)", first_light_ms);
  row("middle of the interval on the wall", middle_ms);
  row("interval on the wall (length)", on_wall_ms);
  row("predicted - true middle of the interval", photon_err_ms);
  row("published -> first light (refresh wait + display lag)", publish_to_light_ms);

  auto& table =
      report.table("real-time photon table (frame medians of the mean-position error at photon time)", kPhaseColumns);
  photon_table(dir, table, report, "real-time");
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  // Loopback only, whatever the environment says.
  setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST", 1);
  setenv("ROS_LOCALHOST_ONLY", "1", 1);
  const std::string json = bench::take_json_flag(argc, argv);
  double realtime_s = 30.0;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--realtime-seconds" && i + 1 < argc) {
      realtime_s = std::stod(argv[++i]);
    } else if (a == "--only" && i + 1 < argc &&
               (std::string(argv[i + 1]) == "lockstep" || std::string(argv[i + 1]) == "realtime")) {
      only = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--json FILE] [--realtime-seconds S] [--only lockstep|realtime]\n", argv[0]);
      return 2;
    }
  }
  if (!(realtime_s > 0.0)) {
    std::fprintf(stderr, "--realtime-seconds must be > 0\n");
    return 2;
  }
  char tmpl[] = "/tmp/mpar_motion_bench_XXXXXX";
  const char* work = mkdtemp(tmpl);
  if (!work) {
    std::perror("mkdtemp");
    return 1;
  }
  bench::JsonReport report("mpar_motion_bench",
                           "planar MPAR on the moving simulated rig (bringup/sim_motion.launch.yaml): photon-time "
                           "error per trajectory phase and projection mode in lock-step and in real time, and the "
                           "real-time latency per stage from the camera stamp");
  report.setting("work_dir", work);
  report.setting("realtime_seconds", realtime_s);
  int code = 0;
  if (only != "realtime") code |= run_lockstep(report, work);
  if (only != "lockstep") code |= run_realtime(report, work, realtime_s);
  const bool written = report.write(json);
  return written && code == 0 ? 0 : 1;
}
