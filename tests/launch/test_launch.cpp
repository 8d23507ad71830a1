// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/inotify.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <condition_variable>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>

#include <mpar/msgs/geometry_msgs/PoseStamped.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>

using namespace mpar::rt;
using namespace std::chrono_literals;

namespace {

// mpar_launch in a child process, its stderr captured in a file.
struct Launch {
  pid_t pid = -1;
  std::string log;

  Launch(const std::string& file, std::vector<std::string> args = {}) {
    log = ::testing::TempDir() + "launch_" + std::to_string(getpid()) + "_" + std::to_string(counter()++) + ".log";
    const std::string exe = executable_dir() + "/mpar_launch";
    close(open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644));  // exists before anyone watches it
    pid = fork();
    if (pid == 0) {
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 2);
      std::vector<std::string> all{exe, file};
      all.insert(all.end(), args.begin(), args.end());
      std::vector<char*> argv;
      for (auto& a : all) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(exe.c_str(), argv.data());
      _exit(127);
    }
  }
  static int& counter() {
    static int c = 0;
    return c;
  }
  // Waits for the launcher to exit; returns its exit code, or -1 on timeout.
  int wait(std::chrono::seconds timeout) {
    // A pidfd becomes readable when the process exits: wait on that event with a timeout.
    const int fd = static_cast<int>(syscall(SYS_pidfd_open, pid, 0));
    if (fd < 0) return -1;
    pollfd p{fd, POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(std::chrono::milliseconds(timeout).count()));
    close(fd);
    if (ready != 1) return -1;
    int status = 0;
    if (waitpid(pid, &status, 0) != pid) return -1;
    pid = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  std::string output() const {
    std::ifstream in(log);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // Waits (on inotify events for the log file, with a deadline) until `pred(output())` holds.
  template <class Pred>
  bool wait_for_output(Pred pred, std::chrono::seconds timeout) const {
    const int fd = inotify_init1(IN_NONBLOCK);
    inotify_add_watch(fd, log.c_str(), IN_MODIFY);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    bool ok = pred(output());
    while (!ok && std::chrono::steady_clock::now() < deadline) {
      pollfd p{fd, POLLIN, 0};
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      poll(&p, 1, static_cast<int>(std::max<long>(1, left.count())));
      char buf[4096];
      while (read(fd, buf, sizeof buf) > 0) {
      }
      ok = pred(output());
    }
    close(fd);
    return ok;
  }
  std::vector<pid_t> children() const {
    std::vector<pid_t> out;
    const std::string text = output();
    std::regex re("started \\S+ pid (\\d+)");
    for (std::sregex_iterator it(text.begin(), text.end(), re), end; it != end; ++it)
      out.push_back(std::stoi((*it)[1]));
    return out;
  }
  ~Launch() {
    if (pid > 0) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  }
};

std::string here() { return MPAR_TEST_LAUNCH_DIR; }

// Subscribes to <ns>/relayed and returns (frame_id -> x) for the first `n` messages.
std::map<std::string, double> collect_relayed(const std::string& ns, std::size_t n, Launch& launch) {
  NodeOptions o;
  o.name = "probe";
  o.namespace_ = ns;
  auto node = std::make_shared<Node>(o);
  std::mutex m;
  std::condition_variable cv;
  std::map<std::string, double> got;
  auto sub = node->create_subscription<geometry_msgs::msg::PoseStamped>(
      "relayed", QoS::transient_local().keep_last(100), [&](const auto& msg) {
        std::lock_guard<std::mutex> l(m);
        got[msg->header().frame_id()] = msg->pose().position().x();
        cv.notify_all();
      });
  Executor executor(1);
  executor.add_node(node);
  executor.start();
  std::unique_lock<std::mutex> l(m);
  const bool done = cv.wait_for(l, 30s, [&] { return got.size() >= n; });
  l.unlock();
  executor.stop();
  EXPECT_TRUE(done) << "got " << got.size() << " of " << n << "\n" << launch.output();
  return got;
}

bool alive(pid_t pid) { return kill(pid, 0) == 0 || errno != ESRCH; }

}  // namespace

TEST(Launch, ComposedAndSeparateProcessesGiveTheSameOutputs) {
  std::map<std::string, double> composed, separate;
  {
    Launch launch(here() + "/composed.launch.yaml", {"ns:=/launch_composed", "offset:=0.25"});
    composed = collect_relayed("/launch_composed", 10, launch);
    kill(launch.pid, SIGINT);
    EXPECT_EQ(launch.wait(20s), 0) << launch.output();
    EXPECT_EQ(launch.children().size(), 1u) << "composed: one container process";
  }
  {
    Launch launch(here() + "/separate.launch.yaml", {"ns:=/launch_separate", "offset:=0.25"});
    separate = collect_relayed("/launch_separate", 10, launch);
    kill(launch.pid, SIGINT);
    EXPECT_EQ(launch.wait(20s), 0) << launch.output();
    EXPECT_EQ(launch.children().size(), 2u) << "separate: one process per component";
  }
  ASSERT_EQ(composed.size(), 10u);
  EXPECT_EQ(composed, separate);
  // gain 3 from relay.params.yaml, offset 0.25 from the launch argument.
  for (int i = 0; i < 10; ++i) EXPECT_DOUBLE_EQ(composed["seq" + std::to_string(i)], 3.0 * i + 0.25);
}

TEST(Launch, ComponentThrowingAtConstructionFailsTheLaunchAtOnce) {
  Launch launch(here() + "/faulty.launch.yaml");
  const int code = launch.wait(30s);
  EXPECT_NE(code, 0);
  EXPECT_NE(code, -1) << "launcher did not exit";
  const std::string out = launch.output();
  EXPECT_NE(out.find("refusing to start because parameter 'fail' is true"), std::string::npos) << out;
  for (pid_t child : launch.children()) EXPECT_FALSE(alive(child)) << "child " << child << " still running";
}

TEST(Launch, UnknownParameterFailsTheLaunchNamingNodeAndKey) {
  Launch launch(here() + "/bad_param.launch.yaml");
  EXPECT_EQ(launch.wait(30s), 1);
  const std::string out = launch.output();
  EXPECT_NE(out.find("node '/bad_param/relay': unknown parameter 'gian'"), std::string::npos) << out;
}

TEST(Launch, SigintStopsAllChildren) {
  Launch launch(here() + "/separate.launch.yaml", {"ns:=/launch_sigint"});
  collect_relayed("/launch_sigint", 10, launch);
  const auto children = launch.children();
  ASSERT_EQ(children.size(), 2u);
  for (pid_t c : children) EXPECT_TRUE(alive(c));
  kill(launch.pid, SIGINT);
  EXPECT_EQ(launch.wait(20s), 0) << launch.output();
  for (pid_t c : children) EXPECT_FALSE(alive(c)) << "child " << c << " survived SIGINT";
}

TEST(Launch, BadFilesAndArgumentsAreClearErrors) {
  {
    Launch launch(here() + "/does_not_exist.launch.yaml");
    EXPECT_EQ(launch.wait(10s), 1);
    EXPECT_NE(launch.output().find("cannot open launch file"), std::string::npos) << launch.output();
  }
  {
    Launch launch(here() + "/composed.launch.yaml", {"nss:=/x"});
    EXPECT_EQ(launch.wait(10s), 1);
    EXPECT_NE(launch.output().find("argument 'nss' is not declared (declared: ns, offset)"), std::string::npos)
        << launch.output();
  }
}

TEST(Launch, RespawnRestartsAFailingProcessUntilStopped) {
  Launch launch(here() + "/respawn.launch.yaml");
  const bool restarted = launch.wait_for_output(
      [](const std::string& out) {
        std::size_t n = 0;
        for (auto pos = out.find("started faulty"); pos != std::string::npos; pos = out.find("started faulty", pos + 1))
          ++n;
        return n >= 3;
      },
      std::chrono::seconds(30));
  EXPECT_TRUE(restarted) << launch.output();
  EXPECT_NE(launch.output().find("respawning faulty in 0.1 s"), std::string::npos) << launch.output();
  kill(launch.pid, SIGINT);
  EXPECT_EQ(launch.wait(std::chrono::seconds(20)), 0) << launch.output();
  for (pid_t child : launch.children()) EXPECT_FALSE(alive(child)) << "child " << child << " still running";
}

// Values written as strings in the launch file are read as YAML (issue 11, item 12), for a
// standalone process and for a composed node; the test component logs what it got.
TEST(Launch, StringValuesReachTheNodesAsTheTypesYamlGivesThem) {
  Launch launch(here() + "/typed_strings.launch.yaml");
  const std::string node_line =
      "[typed_strings/echo_node]: param_echo: ratio=2.25 (double) count=7 (integer) enabled=true (bool) "
      "label=\"2.0\" (string) names=[a, b] (string array) weights=[0.5, 1, 2.5] (double array) "
      "ids=[1, 2, 3] (integer array) flags=[true, false] (bool array)";
  const std::string composed_line =
      "[typed_strings/echo_composed]: param_echo: ratio=0.75 (double) count=-3 (integer) enabled=false (bool) "
      "label=\"key: value\" (string) names=[x, 1, 2] (string array) weights=[1, 2.5] (double array) "
      "ids=[] (integer array) flags=[true, false] (bool array)";
  const bool both = launch.wait_for_output(
      [&](const std::string& out) {
        return out.find(node_line) != std::string::npos && out.find(composed_line) != std::string::npos;
      },
      30s);
  EXPECT_TRUE(both) << launch.output();
  kill(launch.pid, SIGINT);
  EXPECT_EQ(launch.wait(20s), 0) << launch.output();
}

// A string value whose YAML type does not fit the declared parameter: the launch fails with an
// error naming the launch file and entry, the node, the key and the rule.
TEST(Launch, StringValueOfTheWrongTypeFailsNamingFileNodeKeyAndRule) {
  {
    Launch launch(here() + "/bad_typed_node.launch.yaml");
    EXPECT_EQ(launch.wait(30s), 1);
    const std::string out = launch.output();
    EXPECT_NE(out.find(here() + "/bad_typed_node.launch.yaml: launch[0].node: node '/bad_typed_node/echo': parameter "
                                "'ratio': expected double, got double array [1.5, 2]"),
              std::string::npos)
        << out;
  }
  {
    Launch launch(here() + "/bad_typed_container.launch.yaml");
    EXPECT_EQ(launch.wait(30s), 1);
    const std::string out = launch.output();
    EXPECT_NE(out.find(here() + "/bad_typed_container.launch.yaml: launch[0].node_container: node "
                                "'/bad_typed_container/echo': parameter 'count': expected integer, got double 2.5"),
              std::string::npos)
        << out;
  }
}
