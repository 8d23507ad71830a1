// SPDX-License-Identifier: Apache-2.0
// Recording benchmark: 1280x720 bgr8 images at 30 Hz + 640x576 xyz float32 clouds at 30 Hz,
// `--seconds` of data written as fast as possible, then read back through the index.
//   mpar_bag_bench [--seconds 60] [--compression zstd|lz4|none] [--level 1] [--threads 0]
//                  [--chunk-mib 4] [--background] [--no-data-crc] [--out FILE] [--keep] [--json FILE]
// "Keeps up" means the data's duration exceeds the wall time needed to write it.
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <mpar/bench/json_report.hpp>

#include "cdr.hpp"
#include "mpar/bag/msg_definitions.hpp"
#include "mpar/bag/qos.hpp"
#include "mpar/bag/reader.hpp"
#include "mpar/bag/writer.hpp"
#include "synthetic_sensor_data.hpp"

using namespace mpar::bag;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kFrameVariants = 6;
constexpr uint64_t kPeriodNs = 33333333;

std::vector<uint8_t> make_image(int variant) {
  testing::CdrWriter w;
  w.i32(0);
  w.u32(0);
  w.string("camera_optical_frame");
  w.u32(bench::kImageHeight);
  w.u32(bench::kImageWidth);
  w.string("bgr8");
  w.u8(0);
  w.u32(bench::kImageWidth * 3);
  w.bytes(bench::synthetic_bgr8(variant));
  return w.data();
}

std::vector<uint8_t> make_cloud(int variant) {
  testing::CdrWriter w;
  w.i32(0);
  w.u32(0);
  w.string("depth_optical_frame");
  w.u32(bench::kCloudHeight);
  w.u32(bench::kCloudWidth);
  w.u32(3);
  const char* names[] = {"x", "y", "z"};
  for (uint32_t k = 0; k < 3; ++k) {
    w.string(names[k]);
    w.u32(4 * k);
    w.u8(7);
    w.u32(1);
  }
  w.boolean(false);
  w.u32(12);
  w.u32(12 * bench::kCloudWidth);
  w.bytes(bench::synthetic_xyz(variant));
  w.boolean(true);
  return w.data();
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// CPU time (user + system) of all threads of this process: independent of other load.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string json = mpar::bench::take_json_flag(argc, argv);
  int seconds = 60;
  std::string out = "/tmp/mpar_bag_bench.mcap";
  WriterOptions o;
  o.compression = Compression::kZstd;
  bool keep = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc) {
      seconds = std::atoi(argv[++i]);
    } else if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--level" && i + 1 < argc) {
      o.compression_level = std::atoi(argv[++i]);
    } else if (a == "--compression" && i + 1 < argc) {
      const std::string c = argv[++i];
      o.compression = c == "none" ? Compression::kNone : c == "lz4" ? Compression::kLz4 : Compression::kZstd;
    } else if (a == "--threads" && i + 1 < argc) {
      o.compression_threads = std::atoi(argv[++i]);
    } else if (a == "--chunk-mib" && i + 1 < argc) {
      o.chunk_size_bytes = static_cast<uint64_t>(std::atoi(argv[++i])) << 20;
    } else if (a == "--background") {
      o.background_thread = true;
    } else if (a == "--no-data-crc") {
      o.compute_data_crc = false;
    } else if (a == "--keep") {
      keep = true;
    } else {
      std::fprintf(stderr,
                   "usage: %s [--seconds N] [--compression zstd|lz4|none] [--level L] [--threads T] [--chunk-mib M] "
                   "[--background] [--no-data-crc] [--out FILE] [--keep] [--json FILE]\n",
                   argv[0]);
      return 2;
    }
  }
  std::vector<std::vector<uint8_t>> images;
  std::vector<std::vector<uint8_t>> clouds;
  for (int v = 0; v < kFrameVariants; ++v) {
    images.push_back(make_image(v));
    clouds.push_back(make_cloud(v));
  }

  McapWriter w;
  Status s = w.open(out, o);
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.to_string().c_str());
    return 1;
  }
  const auto si = w.add_schema("sensor_msgs/msg/Image", "ros2msg", full_schema_text("sensor_msgs/msg/Image").value());
  const auto sc =
      w.add_schema("sensor_msgs/msg/PointCloud2", "ros2msg", full_schema_text("sensor_msgs/msg/PointCloud2").value());
  const std::string qos = qos_profiles_to_yaml({QosProfile::sensor_data()});
  const auto ci = w.add_channel("/camera/image_raw", si.value, "cdr", {{"offered_qos_profiles", qos}});
  const auto cc = w.add_channel("/camera/depth/points", sc.value, "cdr", {{"offered_qos_profiles", qos}});

  const int frames = seconds * 30;
  uint64_t raw_bytes = 0;
  double max_write_s = 0;
  const auto t0 = Clock::now();
  const double cpu0 = cpu_seconds();
  for (int f = 0; f < frames && s.ok(); ++f) {
    const uint64_t t = 1700000000000000000ull + static_cast<uint64_t>(f) * kPeriodNs;
    const auto& img = images[static_cast<size_t>(f % kFrameVariants)];
    const auto& cl = clouds[static_cast<size_t>(f % kFrameVariants)];
    const auto tw = Clock::now();
    s = w.write(ci.value, static_cast<uint32_t>(f), t, t, img);
    if (s.ok()) s = w.write(cc.value, static_cast<uint32_t>(f), t + 1000000, t + 1000000, cl);
    max_write_s = std::max(max_write_s, seconds_since(tw));
    raw_bytes += img.size() + cl.size();
  }
  if (s.ok()) s = w.close();
  const double write_s = seconds_since(t0);
  const double write_cpu_s = cpu_seconds() - cpu0;
  if (!s.ok()) {
    std::fprintf(stderr, "write failed: %s\n", s.to_string().c_str());
    return 1;
  }
  const double file_mb = static_cast<double>(w.bytes_written()) / 1e6;
  const double raw_mb = static_cast<double>(raw_bytes) / 1e6;
  std::printf(
      "write: %d s of data (%d images 1280x720 bgr8 + %d clouds 640x576 xyz), compression %s level %d, %d zstd "
      "threads, chunk %.1f MiB, %s\n",
      seconds, frames, frames, *compression_name(o.compression) != 0 ? compression_name(o.compression) : "none",
      o.compression_level, o.compression_threads, static_cast<double>(o.chunk_size_bytes) / 1048576.0,
      o.background_thread ? "background writer thread" : "inline");
  std::printf(
      "write: %.0f MB raw -> %.0f MB file (ratio %.2f) in %.2f s: %.0f MB/s raw, %.2fx real time, "
      "slowest frame pair %.1f ms -> %s\n",
      raw_mb, file_mb, raw_mb / file_mb, write_s, raw_mb / write_s, seconds / write_s, max_write_s * 1e3,
      write_s < seconds ? "keeps up" : "DOES NOT keep up");
  std::printf("write: CPU %.2f core-seconds per second of data (the machine has 2 cores)\n", write_cpu_s / seconds);
  mpar::bench::JsonReport report(
      "mpar_bag_bench",
      "MCAP writer then reader: 1280x720 bgr8 images + 640x576 xyz clouds at 30 Hz each, written as fast as possible");
  report.setting("seconds_of_data", seconds);
  report.setting("compression", *compression_name(o.compression) != 0 ? compression_name(o.compression) : "none");
  report.setting("level", o.compression_level);
  report.setting("compression_threads", o.compression_threads);
  report.setting("chunk_mib", static_cast<double>(o.chunk_size_bytes) / 1048576.0);
  report.setting("background_thread", o.background_thread);
  report.setting("data_crc", o.compute_data_crc);
  report
      .table("write", {"raw MB", "file MB", "ratio", "wall s", "raw MB/s", "real-time factor", "slowest frame pair ms",
                       "CPU core-s per s of data"})
      .row({raw_mb, file_mb, raw_mb / file_mb, write_s, raw_mb / write_s, seconds / write_s, max_write_s * 1e3,
            write_cpu_s / seconds});
  report.target("writer keeps up (real-time factor)", seconds / write_s, ">=", 1.0, "x");

  McapReader r;
  const auto tr = Clock::now();
  s = r.open(out);
  uint64_t read_bytes = 0;
  uint64_t read_msgs = 0;
  if (s.ok()) {
    s = r.read_messages({}, [&](const MessageView& m) {
      read_bytes += m.size;
      ++read_msgs;
      return true;
    });
  }
  const double read_s = seconds_since(tr);
  if (!s.ok()) {
    std::fprintf(stderr, "read failed: %s\n", s.to_string().c_str());
    return 1;
  }
  std::printf("read:  %llu messages, %.0f MB in %.2f s: %.0f MB/s of messages (%.0f MB/s of file)\n",
              static_cast<unsigned long long>(read_msgs), static_cast<double>(read_bytes) / 1e6, read_s,
              static_cast<double>(read_bytes) / 1e6 / read_s, file_mb / read_s);
  report
      .table("read back through the index",
             {"messages", "MB of messages", "wall s", "MB/s of messages", "MB/s of file"})
      .row({read_msgs, static_cast<double>(read_bytes) / 1e6, read_s, static_cast<double>(read_bytes) / 1e6 / read_s,
            file_mb / read_s});
  if (!report.write(json)) return 1;
  if (!keep) std::remove(out.c_str());
  return read_msgs == static_cast<uint64_t>(2 * frames) ? 0 : 1;
}
