// A bounded queue of render jobs run by a fixed set of render threads, so that a
// thumbnail never waits inside an I/O thread: a job is taken while a render
// thread is free or fewer than `capacity` jobs wait; otherwise the caller answers
// 503 + Retry-After at once.
#pragma once
#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace merian::server {

class RenderQueue {
 public:
  RenderQueue(int workers, int capacity);
  ~RenderQueue();  // finishes the running jobs; waiting ones are dropped
  RenderQueue(const RenderQueue&) = delete;
  RenderQueue& operator=(const RenderQueue&) = delete;

  // False when full: the job is not taken.
  bool submit(std::function<void()> job);

  int waiting() const { return waiting_.load(); }
  int running() const { return running_.load(); }
  int capacity() const { return capacity_; }
  int workers() const { return static_cast<int>(threads_.size()); }

 private:
  void work();

  int capacity_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::thread> threads_;
  bool stop_ = false;
  int idle_ = 0;
  std::atomic<int> waiting_{0}, running_{0};
};

}  // namespace merian::server
