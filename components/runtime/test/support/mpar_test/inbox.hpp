// SPDX-License-Identifier: Apache-2.0
#pragma once
// Test helper: collects what a subscription callback saw and lets a test wait for a count.
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <vector>

namespace mpar_test {

template <class T>
struct Inbox {
  std::mutex m;
  std::condition_variable cv;
  std::vector<std::shared_ptr<const T>> got;

  void push(const std::shared_ptr<const T>& msg) {
    {
      std::lock_guard<std::mutex> l(m);
      got.push_back(msg);
    }
    cv.notify_all();
  }
  bool wait_for(std::size_t n, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> l(m);
    return cv.wait_for(l, timeout, [&] { return got.size() >= n; });
  }
  std::size_t size() {
    std::lock_guard<std::mutex> l(m);
    return got.size();
  }
  std::vector<std::shared_ptr<const T>> snapshot() {
    std::lock_guard<std::mutex> l(m);
    return got;
  }
};

}  // namespace mpar_test
