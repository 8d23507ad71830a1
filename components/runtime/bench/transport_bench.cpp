// SPDX-License-Identifier: Apache-2.0
// Transport benchmark: latency and loss of bgr8 images at a fixed rate, intra-process, between
// processes over shared memory, and between processes over UDP loopback. Prints a table.
//
//   mpar_transport_bench [--frames N] [--rate HZ] [--json FILE]
//
// The publisher stamps each image with CLOCK_MONOTONIC (shared by all processes of the machine)
// just before publish(); the subscriber takes the difference in its callback.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <mpar/bench/json_report.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/std_msgs/Header.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>

using namespace mpar::rt;
using namespace std::chrono_literals;

namespace {

struct Stats {
  std::size_t received = 0;
  double median_ms = 0, p99_ms = 0, max_ms = 0;
};

// Receives images on /bench/image and records latencies until `expected` arrived or the stream
// has been quiet for 3 s.
Stats receive(std::shared_ptr<Context> context, std::size_t expected,
              const std::function<void(Node&, SubscriptionBase&)>& on_ready) {
  NodeOptions o;
  o.name = "bench_sub";
  o.namespace_ = "/bench";
  o.context = context;
  auto node = std::make_shared<Node>(o);
  std::mutex m;
  std::condition_variable cv;
  std::vector<double> lat;
  auto sub = node->create_subscription<sensor_msgs::msg::Image>(
      "image", QoS().keep_last(5), [&](const std::shared_ptr<const sensor_msgs::msg::Image>& img) {
        const std::int64_t sent = Time::from_msg(img->header().stamp()).ns;
        const double ms = static_cast<double>(steady_now_ns() - sent) * 1e-6;
        std::lock_guard<std::mutex> l(m);
        lat.push_back(ms);
        cv.notify_all();
      });
  Executor executor(1);
  executor.add_node(node);
  executor.start();
  on_ready(*node, *sub);
  std::unique_lock<std::mutex> l(m);
  while (lat.size() < expected) {
    const std::size_t before = lat.size();
    // The first frame may wait for discovery; after that, 3 s of silence means the rest is lost.
    if (!cv.wait_for(l, before == 0 ? 30s : 3s, [&] { return lat.size() != before; })) break;
  }
  l.unlock();
  executor.stop();
  Stats s;
  s.received = lat.size();
  if (!lat.empty()) {
    std::sort(lat.begin(), lat.end());
    s.median_ms = lat[lat.size() / 2];
    s.p99_ms = lat[std::min(lat.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(lat.size())))];
    s.max_ms = lat.back();
  }
  return s;
}

void publish_frames(const std::shared_ptr<Publisher<sensor_msgs::msg::Image>>& pub, int w, int h, std::size_t frames,
                    double rate_hz) {
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate_hz));
  auto next = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < frames; ++i) {
    auto img = std::make_unique<sensor_msgs::msg::Image>();
    img->width(static_cast<std::uint32_t>(w));
    img->height(static_cast<std::uint32_t>(h));
    img->encoding("bgr8");
    img->step(static_cast<std::uint32_t>(w * 3));
    img->data().assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3, static_cast<std::uint8_t>(i));
    img->header().frame_id(std::to_string(i));
    img->header().stamp(Time{steady_now_ns()}.to_msg());
    pub->publish(std::move(img));
    next += period;
    std::this_thread::sleep_until(next);  // the camera's frame rate, not synchronisation
  }
}

std::shared_ptr<Context> make_context(ContextConfig::Transport transport) {
  ContextConfig c = ContextConfig::from_environment();
  c.transport = transport;
  return std::make_shared<Context>(c);
}

Stats intra_process(int w, int h, std::size_t frames, double rate) {
  auto context = make_context(ContextConfig::Transport::kShmAndUdp);
  NodeOptions o;
  o.name = "bench_pub";
  o.namespace_ = "/bench";
  o.context = context;
  auto pub_node = std::make_shared<Node>(o);
  auto pub = pub_node->create_publisher<sensor_msgs::msg::Image>("image", QoS().keep_last(5));
  std::thread publisher;
  Stats s = receive(context, frames, [&](Node&, SubscriptionBase&) {
    publisher = std::thread([&] {
      pub->wait_for_subscriptions(1, 10s);
      publish_frames(pub, w, h, frames, rate);
    });
  });
  publisher.join();
  return s;
}

// The subscriber runs in a child process (this executable with --subscribe) and prints its
// statistics on a pipe.
Stats inter_process(const char* self, const char* transport, int w, int h, std::size_t frames, double rate) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], 1);
    close(fds[0]);
    setenv("MPAR_TRANSPORT", transport, 1);
    const std::string n = std::to_string(frames);
    execl(self, self, "--subscribe", n.c_str(), nullptr);
    _exit(127);
  }
  close(fds[1]);
  Stats s;
  {
    auto context = make_context(std::strcmp(transport, "udp") == 0 ? ContextConfig::Transport::kUdpOnly
                                                                   : ContextConfig::Transport::kShmAndUdp);
    NodeOptions o;
    o.name = "bench_pub";
    o.namespace_ = "/bench";
    o.context = context;
    auto node = std::make_shared<Node>(o);
    auto pub = node->create_publisher<sensor_msgs::msg::Image>("image", QoS().keep_last(5));
    std::mutex m;
    std::condition_variable cv;
    bool ready = false;
    auto ready_sub =
        node->create_subscription<std_msgs::msg::Header>("ready", QoS::transient_local(), [&](const auto&) {
          std::lock_guard<std::mutex> l(m);
          ready = true;
          cv.notify_all();
        });
    Executor executor(1);
    executor.add_node(node);
    executor.start();
    {
      std::unique_lock<std::mutex> l(m);
      if (!cv.wait_for(l, 30s, [&] { return ready; })) std::fprintf(stderr, "subscriber process not ready\n");
    }
    publish_frames(pub, w, h, frames, rate);
    FILE* in = fdopen(fds[0], "r");
    if (std::fscanf(in, "%zu %lf %lf %lf", &s.received, &s.median_ms, &s.p99_ms, &s.max_ms) != 4) {
      std::fprintf(stderr, "subscriber process reported nothing\n");
    }
    std::fclose(in);
  }
  waitpid(pid, nullptr, 0);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  // Loopback benchmarks: unless told otherwise, discovery stays on loopback and shared memory.
  setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST", 0);
  const std::string json = mpar::bench::take_json_flag(argc, argv);
  std::size_t frames = 300;
  double rate = 30.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--subscribe" && i + 1 < argc) {
      // Child role: report "received median p99 max" on stdout.
      std::shared_ptr<Publisher<std_msgs::msg::Header>> ready;
      const Stats s =
          receive(Context::default_context(), std::stoul(argv[i + 1]), [&](Node& node, SubscriptionBase& sub) {
            // Tell the publisher once this reader has matched its writer, so that no frame is sent
            // into a half-discovered connection.
            sub.wait_for_publishers(1, 30s);
            ready = node.create_publisher<std_msgs::msg::Header>("ready", QoS::transient_local());
            ready->publish(std_msgs::msg::Header());
          });
      std::printf("%zu %.4f %.4f %.4f\n", s.received, s.median_ms, s.p99_ms, s.max_ms);
      return 0;
    }
    if (a == "--frames" && i + 1 < argc)
      frames = std::stoul(argv[++i]);
    else if (a == "--rate" && i + 1 < argc)
      rate = std::stod(argv[++i]);
    else {
      std::fprintf(stderr, "usage: %s [--frames N] [--rate HZ] [--json FILE]\n", argv[0]);
      return 2;
    }
  }
  const std::string self = executable_dir() + "/mpar_transport_bench";
  struct Size {
    int w, h;
  } sizes[] = {{640, 480}, {1920, 1080}};
  std::printf("transport benchmark: bgr8 images, %zu frames at %.0f Hz, reliable, keep last 5\n", frames, rate);
  std::printf("%-26s %-10s %8s %8s %10s %10s %10s\n", "path", "image", "sent", "lost", "median_ms", "p99_ms", "max_ms");
  mpar::bench::JsonReport report(
      "mpar_transport_bench",
      "bgr8 image latency and loss, reliable keep-last 5: intra-process, shared memory, UDP loopback");
  report.setting("frames", frames);
  report.setting("rate_hz", rate);
  auto& table = report.table("transport", {"path", "image", "sent", "lost", "median ms", "p99 ms", "max ms"});
  for (const auto& sz : sizes) {
    const std::string label = std::to_string(sz.w) + "x" + std::to_string(sz.h);
    const bool full_hd = sz.w == 1920;
    auto row = [&](const char* path, const Stats& s) {
      std::printf("%-26s %-10s %8zu %8zu %10.3f %10.3f %10.3f\n", path, label.c_str(), frames, frames - s.received,
                  s.median_ms, s.p99_ms, s.max_ms);
      std::fflush(stdout);
      table.row({path, label, frames, frames - s.received, s.median_ms, s.p99_ms, s.max_ms});
      if (!full_hd) return;
      const std::string name = std::string(path) + " " + label;
      const bool intra = std::strncmp(path, "intra", 5) == 0;
      report.target(name + " median", s.received > 0 ? s.median_ms : std::nan(""), "<=", intra ? 0.05 : 5.0, "ms");
      if (!intra) report.target(name + " frames lost", static_cast<double>(frames - s.received), "==", 0.0, "frames");
    };
    row("intra-process (zero-copy)", intra_process(sz.w, sz.h, frames, rate));
    row("inter-process shm", inter_process(self.c_str(), "default", sz.w, sz.h, frames, rate));
    row("inter-process udp lo", inter_process(self.c_str(), "udp", sz.w, sz.h, frames, rate));
  }
  return report.write(json) ? 0 : 1;
}
