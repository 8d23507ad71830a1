// SPDX-License-Identifier: Apache-2.0
#include "mpar/runtime/executor.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>

#include <pthread.h>

#include "mpar/runtime/time.hpp"

namespace mpar::rt {

namespace {

std::atomic<bool> g_shutdown{false};
std::mutex g_notifiers_mutex;
std::vector<std::weak_ptr<Notifier>> g_notifiers;

void register_notifier(const std::shared_ptr<Notifier>& n) {
  std::lock_guard<std::mutex> lock(g_notifiers_mutex);
  g_notifiers.push_back(n);
}

}  // namespace

bool ok() { return !g_shutdown.load(); }

void request_shutdown() {
  g_shutdown.store(true);
  std::lock_guard<std::mutex> lock(g_notifiers_mutex);
  for (auto& w : g_notifiers) {
    if (auto n = w.lock()) n->notify();
  }
}

void install_signal_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    // A thread of its own takes the signals, so shutdown can lock and notify safely.
    std::thread([set] {
      int count = 0;
      while (true) {
        int sig = 0;
        if (sigwait(&set, &sig) != 0) continue;
        if (++count > 1) {
          std::fprintf(stderr, "second signal %d: exiting now\n", sig);
          std::_Exit(130);
        }
        request_shutdown();
      }
    }).detach();
  });
}

Executor::Executor(std::size_t threads) : threads_(threads == 0 ? 1 : threads) {}

Executor::~Executor() { stop(); }

void Executor::add_node(std::shared_ptr<Node> node) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!notifier_) {
    notifier_ = node->context()->notifier();
    register_notifier(notifier_);
  } else if (notifier_ != node->context()->notifier()) {
    throw std::invalid_argument("executor: all nodes must share one context");
  }
  nodes_.push_back(std::move(node));
  notifier_->notify();
}

std::shared_ptr<Executable> Executor::next_ready(std::int64_t& deadline_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::int64_t now = steady_now_ns();
  std::vector<std::shared_ptr<Executable>> all;
  for (const auto& n : nodes_) {
    auto e = n->executables();
    all.insert(all.end(), e.begin(), e.end());
  }
  // Round robin over executables so one busy topic cannot starve the others.
  for (std::size_t k = 0; k < all.size(); ++k) {
    auto& e = all[(cursor_ + k) % all.size()];
    if (e->running.load()) continue;
    if (e->ready(now, deadline_ns)) {
      e->running.store(true);
      cursor_ = (cursor_ + k + 1) % all.size();
      return e;
    }
  }
  return nullptr;
}

void Executor::worker() {
  while (!stop_.load() && ok()) {
    std::shared_ptr<Notifier> notifier;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      notifier = notifier_;
    }
    if (!notifier) return;
    const std::uint64_t seen = notifier->generation();
    std::int64_t deadline = steady_now_ns() + 1000000000LL;
    if (auto e = next_ready(deadline)) {
      e->execute();
      e->running.store(false);
      notifier->notify();  // the executable may have more work for another thread
      continue;
    }
    const auto wait_ns = std::max<std::int64_t>(0, deadline - steady_now_ns());
    notifier->wait(seen, std::chrono::steady_clock::now() + std::chrono::nanoseconds(wait_ns));
  }
}

void Executor::spin() {
  stop_.store(false);
  std::vector<std::thread> extra;
  for (std::size_t i = 1; i < threads_; ++i) extra.emplace_back([this] { worker(); });
  worker();
  for (auto& t : extra) t.join();
}

void Executor::start() {
  stop_.store(false);
  for (std::size_t i = 0; i < threads_; ++i) workers_.emplace_back([this] { worker(); });
}

void Executor::stop() {
  stop_.store(true);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (notifier_) notifier_->notify();
  }
  for (auto& t : workers_) {
    if (t.joinable()) t.join();
  }
  workers_.clear();
}

}  // namespace mpar::rt
