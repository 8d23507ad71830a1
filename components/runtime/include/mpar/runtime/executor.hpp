// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "mpar/runtime/node.hpp"

namespace mpar::rt {

/// Runs the subscriptions and timers of its nodes on a fixed number of threads. One
/// subscription or timer never runs on two threads at once; different ones run in parallel.
class Executor {
 public:
  explicit Executor(std::size_t threads = 1);
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  void add_node(std::shared_ptr<Node> node);
  /// Blocks until stop() or a shutdown signal (see install_signal_handlers()).
  void spin();
  /// Spins on background threads until stop() or destruction.
  void start();
  void stop();
  std::size_t thread_count() const { return threads_; }

 private:
  void worker();
  std::shared_ptr<Executable> next_ready(std::int64_t& deadline_ns);

  std::size_t threads_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::vector<std::shared_ptr<Node>> nodes_;
  std::vector<std::thread> workers_;
  std::shared_ptr<Notifier> notifier_;
  std::size_t cursor_ = 0;
};

/// Blocks SIGINT/SIGTERM in every thread and handles them on a thread of its own: the first
/// signal requests shutdown (spin() returns), a second one exits at once. Call at the top of
/// main(), before any thread starts.
void install_signal_handlers();
/// False once shutdown was requested.
bool ok();
void request_shutdown();

}  // namespace mpar::rt
