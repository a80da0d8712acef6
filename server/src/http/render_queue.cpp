#include "http/render_queue.h"

namespace merian::server {

RenderQueue::RenderQueue(int workers, int capacity) : capacity_(capacity) {
  for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { work(); });
}

RenderQueue::~RenderQueue() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    jobs_.clear();
  }
  cv_.notify_all();
  for (auto& t : threads_) t.join();
}

bool RenderQueue::submit(std::function<void()> job) {
  {
    std::lock_guard lock(mutex_);
    if (stop_) return false;
    // Jobs beyond the idle render threads wait; at most `capacity_` of them.
    if (static_cast<int>(jobs_.size()) + 1 - idle_ > capacity_) return false;
    jobs_.push_back(std::move(job));
    waiting_.store(static_cast<int>(jobs_.size()));
  }
  cv_.notify_one();
  return true;
}

void RenderQueue::work() {
  std::unique_lock lock(mutex_);
  while (true) {
    ++idle_;
    cv_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
    --idle_;
    if (stop_) return;
    auto job = std::move(jobs_.front());
    jobs_.pop_front();
    waiting_.store(static_cast<int>(jobs_.size()));
    ++running_;
    lock.unlock();
    job();
    lock.lock();
    --running_;
  }
}

}  // namespace merian::server
