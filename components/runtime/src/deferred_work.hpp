// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

namespace mpar::rt {

/// One thread that runs DDS work which must not run inside a DDS listener callback (creating a
/// reader from a listener can deadlock Fast DDS). Started on first use; tasks still queued when it
/// is destroyed are dropped.
class DeferredWork {
 public:
  DeferredWork() = default;
  ~DeferredWork();
  DeferredWork(const DeferredWork&) = delete;
  DeferredWork& operator=(const DeferredWork&) = delete;

  void post(std::function<void()> task);

 private:
  // Shared with the thread: a task may drop the last reference to this object's owner, and the
  // thread then still has its state when the task returns.
  struct State {
    std::mutex mutex;
    std::condition_variable cv;
    std::deque<std::function<void()>> tasks;
    bool stopping = false;
  };
  static void run(const std::shared_ptr<State>& state);

  std::shared_ptr<State> state_ = std::make_shared<State>();
  std::thread thread_;
};

}  // namespace mpar::rt
