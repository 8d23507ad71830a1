// SPDX-License-Identifier: Apache-2.0
#include "launch/process_supervisor.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace mpar::launch {

namespace {

struct Child {
  const ProcessSpec* spec;
  pid_t pid = -1;
  bool running = false;
  double respawn_at = -1.0;  ///< steady seconds, < 0 if not pending
};

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

pid_t start(const ProcessSpec& p, const sigset_t& original_mask) {
  if (!p.spec_path.empty()) {
    std::ofstream out(p.spec_path);
    out << p.spec_content;
    if (!out) {
      std::fprintf(stderr, "[launch] cannot write %s\n", p.spec_path.c_str());
      return -1;
    }
  }
  // The child's environment, built before fork (the child only execs): ours, with the launch
  // entry its parameters come from (see ProcessSpec::parameter_source).
  static const std::string kSourceVar = "MPAR_LAUNCH_PARAMETER_SOURCE";
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, (kSourceVar + "=").c_str(), kSourceVar.size() + 1) != 0) env.emplace_back(*e);
  }
  if (!p.parameter_source.empty()) env.push_back(kSourceVar + "=" + p.parameter_source);
  std::vector<char*> envp;
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    // Own process group: a terminal's Ctrl-C reaches the launcher only, which forwards it, so
    // every child sees exactly one SIGINT.
    setpgid(0, 0);
    sigprocmask(SIG_SETMASK, &original_mask, nullptr);
    std::vector<char*> argv;
    for (const auto& a : p.argv) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execve(argv[0], argv.data(), envp.data());
    std::fprintf(stderr, "[launch] cannot execute %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  if (pid > 0) std::fprintf(stderr, "[launch] started %s pid %d\n", p.label.c_str(), static_cast<int>(pid));
  return pid;
}

}  // namespace

int supervise(const LaunchPlan& plan, double stop_timeout_s) {
  sigset_t mask, original;
  sigemptyset(&mask);
  sigaddset(&mask, SIGINT);
  sigaddset(&mask, SIGTERM);
  sigaddset(&mask, SIGCHLD);
  sigprocmask(SIG_BLOCK, &mask, &original);

  std::vector<Child> children;
  for (const auto& p : plan.processes) children.push_back(Child{&p});
  int exit_code = 0;
  bool stopping = false;
  for (auto& c : children) {
    c.pid = start(*c.spec, original);
    c.running = c.pid > 0;
    if (!c.running) {
      exit_code = 1;
      stopping = true;
      break;
    }
  }

  double stop_deadline = -1.0;
  bool killed = false;
  auto begin_stop = [&](const char* why) {
    if (stopping && stop_deadline >= 0) return;
    stopping = true;
    stop_deadline = now_s() + stop_timeout_s;
    std::fprintf(stderr, "[launch] stopping: %s\n", why);
    for (auto& c : children) {
      c.respawn_at = -1.0;
      if (c.running) kill(c.pid, SIGINT);
    }
  };
  if (stopping) begin_stop("a process could not be started");

  while (true) {
    bool any_running = false, any_pending = false;
    for (const auto& c : children) {
      any_running |= c.running;
      any_pending |= c.respawn_at >= 0;
    }
    if (!any_running && (!any_pending || stopping)) break;

    double wake = now_s() + 1.0;
    for (const auto& c : children) {
      if (c.respawn_at >= 0) wake = std::min(wake, c.respawn_at);
    }
    if (stop_deadline >= 0) wake = std::min(wake, stop_deadline);
    const double dt = std::max(0.0, wake - now_s());
    timespec ts{static_cast<time_t>(dt), static_cast<long>((dt - static_cast<double>(static_cast<time_t>(dt))) * 1e9)};
    siginfo_t info;
    const int sig = sigtimedwait(&mask, &info, &ts);
    if (sig == SIGINT || sig == SIGTERM) {
      if (stopping && stop_deadline >= 0) {
        for (auto& c : children) {
          if (c.running) kill(c.pid, SIGKILL);
        }
      }
      begin_stop(sig == SIGINT ? "SIGINT" : "SIGTERM");
    }
    // Reap everything that ended, whatever woke us.
    while (true) {
      int status = 0;
      const pid_t pid = waitpid(-1, &status, WNOHANG);
      if (pid <= 0) break;
      for (auto& c : children) {
        if (c.pid != pid || !c.running) continue;
        c.running = false;
        const bool failed = !WIFEXITED(status) || WEXITSTATUS(status) != 0;
        if (WIFEXITED(status)) {
          std::fprintf(stderr, "[launch] %s (pid %d) exited with code %d\n", c.spec->label.c_str(), pid,
                       WEXITSTATUS(status));
        } else {
          std::fprintf(stderr, "[launch] %s (pid %d) died of signal %d\n", c.spec->label.c_str(), pid,
                       WTERMSIG(status));
        }
        if (stopping) break;
        if (c.spec->shutdown_on_exit) {
          if (failed) exit_code = 1;
          begin_stop((c.spec->label + " ended (on_exit: shutdown)").c_str());
        } else if (c.spec->respawn) {
          c.respawn_at = now_s() + c.spec->respawn_delay_s;
          std::fprintf(stderr, "[launch] respawning %s in %.1f s\n", c.spec->label.c_str(), c.spec->respawn_delay_s);
        } else if (failed) {
          exit_code = 1;
          begin_stop((c.spec->label + " failed").c_str());
        }
      }
    }
    const double t = now_s();
    if (!stopping) {
      for (auto& c : children) {
        if (c.respawn_at >= 0 && t >= c.respawn_at) {
          c.respawn_at = -1.0;
          c.pid = start(*c.spec, original);
          c.running = c.pid > 0;
        }
      }
    }
    if (stop_deadline >= 0 && t >= stop_deadline && !killed) {
      killed = true;
      for (auto& c : children) {
        if (c.running) {
          std::fprintf(stderr, "[launch] %s did not stop within %.1f s: SIGKILL\n", c.spec->label.c_str(),
                       stop_timeout_s);
          kill(c.pid, SIGKILL);
        }
      }
      stop_deadline = t + stop_timeout_s;
    }
  }
  for (const auto& p : plan.processes) {
    if (!p.spec_path.empty()) unlink(p.spec_path.c_str());
  }
  sigprocmask(SIG_SETMASK, &original, nullptr);
  return exit_code;
}

}  // namespace mpar::launch
