// SPDX-License-Identifier: Apache-2.0
#include "deferred_work.hpp"

namespace mpar::rt {

DeferredWork::~DeferredWork() {
  {
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->stopping = true;
    state_->tasks.clear();
  }
  state_->cv.notify_all();
  if (!thread_.joinable()) return;
  // Destroyed from one of its own tasks: the thread ends by itself once that task returns.
  if (thread_.get_id() == std::this_thread::get_id()) {
    thread_.detach();
  } else {
    thread_.join();
  }
}

void DeferredWork::post(std::function<void()> task) {
  {
    std::lock_guard<std::mutex> lock(state_->mutex);
    if (state_->stopping) return;
    state_->tasks.push_back(std::move(task));
    if (!thread_.joinable()) thread_ = std::thread(&DeferredWork::run, state_);
  }
  state_->cv.notify_all();
}

void DeferredWork::run(const std::shared_ptr<State>& state) {
  std::unique_lock<std::mutex> lock(state->mutex);
  while (true) {
    state->cv.wait(lock, [&] { return state->stopping || !state->tasks.empty(); });
    if (state->stopping) return;
    auto task = std::move(state->tasks.front());
    state->tasks.pop_front();
    lock.unlock();
    task();
    task = nullptr;  // its captures are released here, outside the lock
    lock.lock();
  }
}

}  // namespace mpar::rt
