// SPDX-License-Identifier: Apache-2.0
// mpar_bag end to end: record from live topics (latched ones too), info, play back (rate, remap,
// topic filter, start offset), and a recorder killed with SIGKILL whose completed chunks
// `mpar_bag recover` restores. The bags are written by the recorder in another process, the
// messages come from and go back to this test process over DDS.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <regex>
#include <thread>

#include <mpar_test/inbox.hpp>

#include <mpar/bag/reader.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>
#include <mpar/runtime/node.hpp>

using namespace mpar;
using namespace std::chrono_literals;

namespace {

/// A child process whose stdout and stderr this test reads line by line.
class Child {
 public:
  explicit Child(const std::vector<std::string>& args) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
    pid_ = fork();
    if (pid_ == 0) {
      dup2(fds[1], 1);
      dup2(fds[1], 2);
      close(fds[0]);
      close(fds[1]);
      std::vector<char*> argv;
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(fds[1]);
    out_ = fds[0];
  }
  ~Child() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) close(out_);
  }

  /// Reads output until a line matches `pattern` (then returns the match) or the timeout.
  std::optional<std::smatch> wait_line(const std::regex& pattern, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      for (std::size_t nl; (nl = buffer_.find('\n')) != std::string::npos;) {
        lines_.push_back(buffer_.substr(0, nl));
        buffer_.erase(0, nl + 1);
        std::smatch m;
        if (std::regex_search(lines_.back(), m, pattern)) {
          matched_ = lines_.back();  // the match refers into a string that must stay alive
          std::smatch again;
          std::regex_search(matched_, again, pattern);
          return again;
        }
      }
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0 || !read_some(left)) return std::nullopt;
    }
  }

  /// Waits for the exit (reading output meanwhile); the exit code, or -1 on timeout / signal.
  int wait_exit(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (
        read_some(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()))) {
    }
    int status = 0;
    // The pipe closed: the process has exited or is about to.
    if (waitpid(pid_, &status, 0) != pid_) return -1;
    exited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  void kill_hard() {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    exited_ = true;
  }

  std::string output() const {
    std::string all;
    for (const auto& l : lines_) all += l + "\n";
    return all + buffer_;
  }

 private:
  bool read_some(std::chrono::milliseconds timeout) {
    if (timeout.count() <= 0) return false;
    pollfd p{out_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return false;
    char buf[4096];
    const ssize_t n = read(out_, buf, sizeof(buf));
    if (n <= 0) return false;
    buffer_.append(buf, static_cast<std::size_t>(n));
    return true;
  }

  pid_t pid_ = -1;
  int out_ = -1;
  bool exited_ = false;
  std::string buffer_, matched_;
  std::vector<std::string> lines_;
};

std::string tool() { return rt::executable_dir() + "/mpar_bag"; }

std::string temp(const std::string& name) {
  const std::string p = ::testing::TempDir() + "bag_cli_" + std::to_string(getpid()) + "_" + name;
  std::remove(p.c_str());
  return p;
}

sensor_msgs::msg::Image image(int seq, int w, int h) {
  sensor_msgs::msg::Image img;
  img.header().frame_id("f" + std::to_string(seq));
  img.header().stamp().sec(seq);
  img.width(static_cast<std::uint32_t>(w));
  img.height(static_cast<std::uint32_t>(h));
  img.encoding("bgr8");
  img.step(static_cast<std::uint32_t>(w * 3));
  img.data().resize(static_cast<std::size_t>(w * h * 3));
  for (std::size_t i = 0; i < img.data().size(); ++i) img.data()[i] = static_cast<std::uint8_t>((i * 7 + seq) & 0xff);
  return img;
}

tf2_msgs::msg::TFMessage tf_static() {
  tf2_msgs::msg::TFMessage m;
  geometry_msgs::msg::TransformStamped t;
  t.header().frame_id("world");
  t.child_frame_id("rig");
  t.transform().translation().x(1.5);
  t.transform().rotation().w(1.0);
  m.transforms().push_back(t);
  return m;
}

rt::NodeOptions named(const std::string& n) {
  rt::NodeOptions o;
  o.name = n;
  o.namespace_ = "/bagcli";
  return o;
}

class BagCli : public ::testing::Test {
 protected:
  void SetUp() override {
    node_ = std::make_shared<rt::Node>(named("test"));
    executor_ = std::make_unique<rt::Executor>(2);
    executor_->add_node(node_);
    executor_->start();
  }
  void TearDown() override { executor_->stop(); }

  /// Records 1 latched tf_static (published before the recorder starts) and 30 images.
  std::string record_sample() {
    const std::string bag = temp("sample.mcap");
    auto tf_pub = node_->create_publisher<tf2_msgs::msg::TFMessage>("tf_static", rt::QoS::transient_local());
    tf_pub->publish(tf_static());
    auto img_pub = node_->create_publisher<sensor_msgs::msg::Image>("camera/image_raw", rt::QoS().keep_last(50));
    Child rec({tool(), "record", "-o", bag, "/bagcli/camera/image_raw", "/bagcli/tf_static", "--max-messages", "31"});
    EXPECT_TRUE(img_pub->wait_for_subscriptions(1, 20s)) << rec.output();
    EXPECT_TRUE(tf_pub->wait_for_subscriptions(1, 20s)) << rec.output();
    for (int i = 1; i <= 30; ++i) img_pub->publish(image(i, 64, 48));
    EXPECT_EQ(rec.wait_exit(30s), 0) << rec.output();
    return bag;
  }

  std::shared_ptr<rt::Node> node_;
  std::unique_ptr<rt::Executor> executor_;
};

}  // namespace

TEST_F(BagCli, RecordInfoAndPlayBackWithRemapRateFilterAndOffset) {
  const std::string bag = record_sample();

  Child info({tool(), "info", bag});
  ASSERT_EQ(info.wait_exit(20s), 0) << info.output();
  const std::string text = info.output();
  EXPECT_NE(text.find("Topic: /bagcli/camera/image_raw | Type: sensor_msgs/msg/Image | Count: 30"), std::string::npos)
      << text;
  EXPECT_NE(text.find("Topic: /bagcli/tf_static | Type: tf2_msgs/msg/TFMessage | Count: 1"), std::string::npos) << text;

  // Everything, with the images remapped, at 5x: same bytes, same order; tf_static latched.
  mpar_test::Inbox<sensor_msgs::msg::Image> images;
  mpar_test::Inbox<tf2_msgs::msg::TFMessage> tfs;
  auto img_sub = node_->create_subscription<sensor_msgs::msg::Image>("replayed/image_raw", rt::QoS().keep_last(100),
                                                                     [&](const auto& m) { images.push(m); });
  auto tf_sub = node_->create_subscription<tf2_msgs::msg::TFMessage>("tf_static", rt::QoS::transient_local(),
                                                                     [&](const auto& m) { tfs.push(m); });
  {
    Child play({tool(), "play", bag, "--rate", "5", "--remap", "/bagcli/camera/image_raw:=/bagcli/replayed/image_raw",
                "--wait-for-subscribers", "/bagcli/camera/image_raw", "/bagcli/tf_static"});
    ASSERT_EQ(play.wait_exit(30s), 0) << play.output();
    ASSERT_TRUE(images.wait_for(30, 10s)) << images.size() << " images\n" << play.output();
    ASSERT_TRUE(tfs.wait_for(1, 10s));
  }
  const auto got = images.snapshot();
  ASSERT_EQ(got.size(), 30U);
  for (int i = 1; i <= 30; ++i) {
    const auto want = image(i, 64, 48);
    EXPECT_EQ(got[static_cast<std::size_t>(i - 1)]->header().frame_id(), want.header().frame_id());
    EXPECT_EQ(got[static_cast<std::size_t>(i - 1)]->data(), want.data());
  }
  EXPECT_DOUBLE_EQ(tfs.snapshot()[0]->transforms()[0].transform().translation().x(), 1.5);

  // Only the images, from an offset beyond the bag's end: nothing is played, tf_static neither.
  Child late({tool(), "play", bag, "--topics", "/bagcli/camera/image_raw", "--start-offset", "1000"});
  EXPECT_EQ(late.wait_exit(30s), 0) << late.output();
  EXPECT_NE(late.output().find("played 0 messages"), std::string::npos) << late.output();
}

TEST_F(BagCli, ClearErrorsForBadCommandsAndFiles) {
  Child none({tool(), "record", "-o", temp("x.mcap")});
  EXPECT_EQ(none.wait_exit(20s), 2);
  EXPECT_NE(none.output().find("give topics or -a"), std::string::npos) << none.output();
  Child missing({tool(), "info", "/nonexistent/bag.mcap"});
  EXPECT_EQ(missing.wait_exit(20s), 1);
  EXPECT_NE(missing.output().find("/nonexistent/bag.mcap"), std::string::npos) << missing.output();
  const std::string junk = temp("junk.mcap");
  FILE* f = std::fopen(junk.c_str(), "wb");
  std::fputs("not an mcap file at all", f);
  std::fclose(f);
  Child bad_play({tool(), "play", junk});
  EXPECT_NE(bad_play.wait_exit(20s), 0);
  EXPECT_NE(bad_play.output().find("cannot play"), std::string::npos) << bad_play.output();
  Child bad_rate({tool(), "play", junk, "--rate", "-1"});
  EXPECT_NE(bad_rate.wait_exit(20s), 0);
  Child unknown({tool(), "squash"});
  EXPECT_EQ(unknown.wait_exit(20s), 2);
}

TEST_F(BagCli, RecorderKilledWithSigkillLosesNoCompletedChunk) {
  const std::string bag = temp("killed.mcap");
  const std::string fixed = temp("killed.recovered.mcap");
  auto pub = node_->create_publisher<sensor_msgs::msg::Image>("camera/image_raw", rt::QoS().keep_last(50));
  // 640x480 images, 64 KiB chunks: every image closes a chunk.
  Child rec({tool(), "record", "-o", bag, "/bagcli/camera/image_raw", "--chunk-size", "65536", "--compression", "none",
             "--ros-args", "-p", "progress_interval_s:=0.1"});
  ASSERT_TRUE(pub->wait_for_subscriptions(1, 20s)) << rec.output();
  std::atomic<bool> stop{false};
  std::thread publisher([&] {
    auto next = std::chrono::steady_clock::now();
    for (int i = 1; !stop.load(); ++i) {
      pub->publish(image(i, 640, 480));
      next += 33ms;
      std::this_thread::sleep_until(next);  // a 30 Hz camera
    }
  });
  const std::regex safe(R"(on disk: (\d+) chunks, (\d+) messages)");
  std::uint64_t safe_messages = 0;
  for (;;) {
    auto m = rec.wait_line(safe, 30s);
    ASSERT_TRUE(m.has_value()) << rec.output();
    if (std::stoul((*m)[1].str()) >= 5) {
      safe_messages = std::stoull((*m)[2].str());
      break;
    }
  }
  rec.kill_hard();
  stop = true;
  publisher.join();

  Child recover({tool(), "recover", bag, "-o", fixed});
  ASSERT_EQ(recover.wait_exit(60s), 0) << recover.output();
  bag::McapReader reader;
  ASSERT_TRUE(reader.open(fixed).ok());
  std::uint64_t n = 0;
  int last = 0;
  ASSERT_TRUE(reader
                  .read_messages({},
                                 [&](const bag::MessageView& m) {
                                   ++n;
                                   // frame_id "f<seq>" follows the 4-byte encapsulation, stamp (8) and length (4).
                                   const std::string id(reinterpret_cast<const char*>(m.data) + 16);
                                   const int seq = std::stoi(id.substr(1));
                                   EXPECT_GT(seq, last);
                                   last = seq;
                                   return true;
                                 })
                  .ok());
  EXPECT_GE(n, safe_messages) << "the recorder reported " << safe_messages << " messages on disk before SIGKILL";
  EXPECT_GE(safe_messages, 5U);
}
