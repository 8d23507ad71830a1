// SPDX-License-Identifier: Apache-2.0
// Recording benchmark over DDS: a camera process publishes 1280x720 bgr8 images and 640x576 xyz
// point clouds at 30 Hz each (reliable, keep-last 5, like the sim's camera); this process runs the
// recorder component writing them with zstd. The camera first publishes 2 s of warm-up frames
// (start-up of both processes; their drops are reported apart), then `--seconds` of measured
// frames. Afterwards the bag is read back: every measured message must be in it. Prints drops,
// the receive-to-disk lag (log time - header stamp), the CPU of both processes and the file's
// compression ratio.
//
//   mpar_record_bench [--seconds 60] [--rate 30] [--compression zstd|lz4|none] [--level L]
//                     [--compression-threads T] [--out FILE] [--keep] [--json FILE]
// (level and threads default to the recorder's defaults)
//
// Exit code 0 only if nothing was dropped.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <mpar/bag/reader.hpp>
#include <mpar/bench/json_report.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/sensor_msgs/PointCloud2.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>

#include "synthetic_sensor_data.hpp"

using namespace mpar;
using namespace std::chrono_literals;
namespace synth = mpar::bag::bench;

namespace {

constexpr int kVariants = 6;
const char* kNamespace = "/record_bench";

struct Options {
  int seconds = 60;
  double rate_hz = 30.0;
  std::string compression = "zstd";
  std::optional<int> level;                // default: the recorder's
  std::optional<int> compression_threads;  // default: the recorder's
  std::string out = "/tmp/mpar_record_bench.mcap";
  bool keep = false;
};

double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

double cpu_s(int who) {
  rusage u{};
  getrusage(who, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

sensor_msgs::msg::Image image_template(int variant) {
  sensor_msgs::msg::Image m;
  m.header().frame_id("camera_optical_frame");
  m.height(synth::kImageHeight);
  m.width(synth::kImageWidth);
  m.encoding("bgr8");
  m.is_bigendian(0);
  m.step(synth::kImageWidth * 3);
  m.data(synth::synthetic_bgr8(variant));
  return m;
}

sensor_msgs::msg::PointCloud2 cloud_template(int variant) {
  sensor_msgs::msg::PointCloud2 m;
  m.header().frame_id("depth_optical_frame");
  m.height(synth::kCloudHeight);
  m.width(synth::kCloudWidth);
  const char* names[] = {"x", "y", "z"};
  for (std::uint32_t i = 0; i < 3; ++i) {
    sensor_msgs::msg::PointField f;
    f.name(names[i]);
    f.offset(4 * i);
    f.datatype(7);  // FLOAT32
    f.count(1);
    m.fields().push_back(f);
  }
  m.is_bigendian(false);
  m.point_step(12);
  m.row_step(12 * synth::kCloudWidth);
  m.data(synth::synthetic_xyz(variant));
  m.is_dense(true);
  return m;
}

// The camera process: publishes `warmup + frames` image + cloud pairs at the rate, writes the
// header stamp of the first measured frame to `stamp_fd`, then waits until the recorder has
// acknowledged every sample. Exit code 0 on success.
int run_camera(const Options& o, int warmup, int frames, int stamp_fd) {
  rt::NodeOptions no;
  no.name = "bench_camera";
  no.namespace_ = kNamespace;
  auto node = std::make_shared<rt::Node>(no);
  auto image_pub = node->create_publisher<sensor_msgs::msg::Image>("camera/image_raw", rt::QoS().keep_last(5));
  auto cloud_pub = node->create_publisher<sensor_msgs::msg::PointCloud2>("camera/depth/points", rt::QoS().keep_last(5));
  std::vector<sensor_msgs::msg::Image> images;
  std::vector<sensor_msgs::msg::PointCloud2> clouds;
  for (int v = 0; v < kVariants; ++v) {
    images.push_back(image_template(v));
    clouds.push_back(cloud_template(v));
  }
  if (!image_pub->wait_for_subscriptions(1, 30s) || !cloud_pub->wait_for_subscriptions(1, 30s)) {
    std::fprintf(stderr, "camera: the recorder did not subscribe within 30 s\n");
    return 3;
  }
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / o.rate_hz));
  const auto start = std::chrono::steady_clock::now();
  int late = 0;
  std::vector<double> publish_ms;
  for (int f = 0; f < warmup + frames; ++f) {
    const auto due = start + f * period;
    // Pacing the camera's frame rate; nothing here waits on another thread.
    std::this_thread::sleep_until(due);
    if (std::chrono::steady_clock::now() > due + period) ++late;
    const auto t0 = std::chrono::steady_clock::now();
    const auto stamp = node->now().to_msg();
    if (f == warmup) {
      const std::int64_t ns = rt::Time::from_msg(stamp).ns;
      if (::write(stamp_fd, &ns, sizeof ns) != static_cast<ssize_t>(sizeof ns)) return 5;
    }
    auto image = std::make_unique<sensor_msgs::msg::Image>(images[static_cast<std::size_t>(f % kVariants)]);
    image->header().stamp(stamp);
    image_pub->publish(std::move(image));
    auto cloud = std::make_unique<sensor_msgs::msg::PointCloud2>(clouds[static_cast<std::size_t>(f % kVariants)]);
    cloud->header().stamp(stamp);
    cloud_pub->publish(std::move(cloud));
    publish_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if ((f + 1) % static_cast<int>(o.rate_hz * 10) == 0) {
      std::fprintf(stderr, "camera: %d / %d frames published\n", f + 1, warmup + frames);
    }
  }
  const bool acked = image_pub->wait_for_acknowledgments(60s) && cloud_pub->wait_for_acknowledgments(60s);
  std::printf(
      "camera: published %d images + %d clouds (%d of each warm-up) in %.1f s (%d frames late by more than a period); "
      "publish call median %.2f ms, max %.2f ms; %s\n",
      warmup + frames, warmup + frames, warmup,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), late, pct(publish_ms, 0.5),
      pct(publish_ms, 1.0), acked ? "every sample acknowledged" : "NOT every sample acknowledged");
  std::fflush(stdout);
  return acked ? 0 : 4;
}

struct TopicStats {
  std::size_t messages = 0;
  std::vector<double> lag_ms;     // log time (recorder's clock at receipt) - header stamp
  std::set<std::int64_t> stamps;  // header stamps (ns): a frame's image and cloud share one
};

// Lags of the measured frames only (stamps from `measured_from_ns` on).
std::map<std::string, TopicStats> read_back(const std::string& file, std::size_t& bytes,
                                            std::int64_t measured_from_ns) {
  std::map<std::string, TopicStats> out;
  bag::McapReader r;
  if (!r.open(file).ok()) return out;
  bytes = 0;
  r.read_messages({}, [&](const bag::MessageView& m) {
    auto& t = out[m.channel->topic];
    ++t.messages;
    bytes += m.size;
    // CDR: 4-byte encapsulation, then std_msgs/Header's stamp (int32 sec, uint32 nanosec).
    if (m.size >= 12) {
      std::int32_t sec = 0;
      std::uint32_t nsec = 0;
      std::memcpy(&sec, m.data + 4, 4);
      std::memcpy(&nsec, m.data + 8, 4);
      const std::int64_t stamp_ns = static_cast<std::int64_t>(sec) * 1000000000 + nsec;
      t.stamps.insert(stamp_ns);
      if (stamp_ns >= measured_from_ns) {
        t.lag_ms.push_back((static_cast<double>(m.log_time_ns) - static_cast<double>(stamp_ns)) * 1e-6);
      }
    }
    return true;
  });
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  // Loopback benchmark: unless told otherwise, discovery stays on loopback and shared memory
  // (inherited by the camera process).
  setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST", 0);
  const std::string json = bench::take_json_flag(argc, argv);
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--seconds")
      o.seconds = std::atoi(value().c_str());
    else if (a == "--rate")
      o.rate_hz = std::atof(value().c_str());
    else if (a == "--compression")
      o.compression = value();
    else if (a == "--level")
      o.level = std::atoi(value().c_str());
    else if (a == "--compression-threads")
      o.compression_threads = std::atoi(value().c_str());
    else if (a == "--out")
      o.out = value();
    else if (a == "--keep")
      o.keep = true;
    else {
      std::fprintf(stderr,
                   "usage: %s [--seconds 60] [--rate 30] [--compression zstd|lz4|none] [--level L] "
                   "[--compression-threads T] [--out FILE] [--keep] [--json FILE]\n",
                   argv[0]);
      return 2;
    }
  }
  if (o.seconds < 1 || o.rate_hz <= 0) {
    std::fprintf(stderr, "--seconds must be >= 1 and --rate > 0\n");
    return 2;
  }
  const int frames = static_cast<int>(o.seconds * o.rate_hz);
  std::remove(o.out.c_str());
  std::fflush(stdout);
  // Fork before any DDS participant or thread exists in this process.
  const int warmup = static_cast<int>(2.0 * o.rate_hz);
  int stamp_pipe[2];
  if (::pipe(stamp_pipe) != 0) {
    std::perror("pipe");
    return 1;
  }
  const pid_t camera = fork();
  if (camera == 0) {
    ::close(stamp_pipe[0]);
    _exit(run_camera(o, warmup, frames, stamp_pipe[1]));
  }
  ::close(stamp_pipe[1]);

  rt::install_signal_handlers();
  const double cpu0 = cpu_s(RUSAGE_SELF);
  const auto t0 = std::chrono::steady_clock::now();
  int level = 0, threads = 0;
  {
    rt::NodeOptions no;
    no.name = "recorder";
    no.namespace_ = kNamespace;
    no.parameter_overrides = {{"output", "\"" + o.out + "\""},
                              {"topics", "[camera/image_raw, camera/depth/points]"},
                              {"compression", o.compression},
                              {"max_messages", std::to_string(2 * (warmup + frames))},
                              // Ends the run if messages were lost (max_messages is then never reached).
                              {"max_duration_s", std::to_string(o.seconds + 62)},
                              {"progress_interval_s", "10.0"}};
    if (o.level) no.parameter_overrides.emplace_back("compression_level", std::to_string(*o.level));
    if (o.compression_threads)
      no.parameter_overrides.emplace_back("compression_threads", std::to_string(*o.compression_threads));
    auto recorder = rt::make_component("mpar::bag::RecorderComponent", no);
    level = recorder->get_parameter<int>("compression_level");
    threads = recorder->get_parameter<int>("compression_threads");
    rt::Executor executor(2);
    executor.add_node(recorder);
    executor.spin();  // until the recorder has closed the bag (max_messages or max_duration_s)
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double recorder_cpu_s = cpu_s(RUSAGE_SELF) - cpu0;
  int status = 0;
  waitpid(camera, &status, 0);
  const double camera_cpu_s = cpu_s(RUSAGE_CHILDREN);
  const bool camera_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  std::int64_t measured_from_ns = 0;
  if (::read(stamp_pipe[0], &measured_from_ns, sizeof measured_from_ns) !=
      static_cast<ssize_t>(sizeof measured_from_ns)) {
    std::fprintf(stderr, "the camera did not report its first measured frame\n");
    return 1;
  }

  std::size_t raw_bytes = 0;
  const auto topics = read_back(o.out, raw_bytes, measured_from_ns);
  FILE* f = std::fopen(o.out.c_str(), "rb");
  long file_bytes = 0;
  if (f) {
    std::fseek(f, 0, SEEK_END);
    file_bytes = std::ftell(f);
    std::fclose(f);
  }
  std::printf(
      "\nrecording %d s at %.0f Hz: 1280x720 bgr8 images + 640x576 xyz clouds over DDS, %s level %d, %d compression "
      "threads\n",
      o.seconds, o.rate_hz, o.compression.c_str(), level, threads);
  std::printf(
      "| topic | published | recorded | dropped | warm-up dropped | lag median | lag p99 | lag max "
      "|\n|---|---|---|---|---|---|---|---|\n");
  bench::JsonReport report(
      "mpar_record_bench",
      "recording over DDS: a camera process publishes 1280x720 bgr8 images + 640x576 xyz clouds into the "
      "recorder component in this process; the bag is read back");
  report.setting("seconds", o.seconds);
  report.setting("rate_hz", o.rate_hz);
  report.setting("compression", o.compression);
  report.setting("level", level);
  report.setting("compression_threads", threads);
  report.setting("warmup_frames", warmup);
  auto& table = report.table(
      "recorded topics (lag = log time - header stamp)",
      {"topic", "published", "recorded", "dropped", "warm-up dropped", "lag median ms", "lag p99 ms", "lag max ms"});
  std::size_t dropped = 0;
  for (const char* name : {"camera/image_raw", "camera/depth/points"}) {
    const std::string topic = std::string(kNamespace) + "/" + name;
    const auto it = topics.find(topic);
    const TopicStats empty;
    const TopicStats& t = it == topics.end() ? empty : it->second;
    const auto first_measured = t.stamps.lower_bound(measured_from_ns);
    const auto measured = static_cast<std::size_t>(std::distance(first_measured, t.stamps.end()));
    const auto warm = static_cast<std::size_t>(std::distance(t.stamps.begin(), first_measured));
    const std::size_t lost = static_cast<std::size_t>(frames) - std::min<std::size_t>(measured, frames);
    dropped += lost;
    std::printf("| %s | %d | %zu | %zu | %zu of %d | %.1f ms | %.1f ms | %.1f ms |\n", topic.c_str(), frames, measured,
                lost, static_cast<std::size_t>(warmup) - std::min<std::size_t>(warm, warmup), warmup,
                pct(t.lag_ms, 0.5), pct(t.lag_ms, 0.99), pct(t.lag_ms, 1.0));
    table.row({topic, frames, measured, lost, static_cast<std::size_t>(warmup) - std::min<std::size_t>(warm, warmup),
               pct(t.lag_ms, 0.5), pct(t.lag_ms, 0.99), pct(t.lag_ms, 1.0)});
  }
  // Which frames: a stamp one topic has and the other lacks, as a frame number.
  const std::string image_topic = std::string(kNamespace) + "/camera/image_raw";
  const std::string cloud_topic = std::string(kNamespace) + "/camera/depth/points";
  if (topics.count(image_topic) && topics.count(cloud_topic)) {
    const auto& a = topics.at(image_topic).stamps;
    const auto& b = topics.at(cloud_topic).stamps;
    const std::int64_t first = measured_from_ns;
    for (const auto* pair : {&a, &b}) {
      const auto& other = pair == &a ? b : a;
      for (const auto st : other) {
        if (!pair->count(st)) {
          char missing[256];
          std::snprintf(missing, sizeof missing, "missing: frame %+.0f of the measured ones (stamp %+.3f s) on %s",
                        static_cast<double>(st - first) * o.rate_hz * 1e-9, static_cast<double>(st - first) * 1e-9,
                        pair == &a ? image_topic.c_str() : cloud_topic.c_str());
          std::printf("%s\n", missing);
          report.note(missing);
        }
      }
    }
  }
  std::printf("file %.0f MB for %.0f MB of messages (ratio %.2f); wall %.1f s\n", file_bytes / 1e6, raw_bytes / 1e6,
              file_bytes > 0 ? static_cast<double>(raw_bytes) / static_cast<double>(file_bytes) : 0.0, wall_s);
  std::printf("CPU per second of data: recorder %.2f cores, camera %.2f cores (the machine has %u)\n",
              recorder_cpu_s / o.seconds, camera_cpu_s / o.seconds, std::thread::hardware_concurrency());
  std::printf("%s\n", dropped == 0 && camera_ok ? "nothing dropped" : "DROPPED MESSAGES or the camera failed");
  report
      .table("recording cost",
             {"file MB", "MB of messages", "ratio", "wall s", "recorder CPU cores", "camera CPU cores"})
      .row({file_bytes / 1e6, raw_bytes / 1e6,
            file_bytes > 0 ? static_cast<double>(raw_bytes) / static_cast<double>(file_bytes) : std::nan(""), wall_s,
            recorder_cpu_s / o.seconds, camera_cpu_s / o.seconds});
  report.target("measured frames dropped", static_cast<double>(dropped), "==", 0.0, "messages");
  if (!camera_ok) report.note("the camera process failed (see its output)");
  if (!report.write(json)) return 1;
  if (!o.keep) std::remove(o.out.c_str());
  return dropped == 0 && camera_ok ? 0 : 1;
}
