#pragma once
// The server's threads: a fixed pool of workers running strands. A strand is one session's queue of tasks:
// its tasks run one at a time and in order (a session is single-threaded), tasks of different strands run in
// parallel. A worker runs one task of a strand, then the strand goes to the back of the line, so a session
// streaming as fast as it can shares the cores fairly with the others. Timed tasks (a paced stream's next
// step) wait on a timer thread until they are due.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <queue>
#include <thread>
#include <vector>

namespace rds::server {

using Clock = std::chrono::steady_clock;

class Strand {
 public:
  size_t pending() const {
    std::lock_guard lock(mutex_);
    return tasks_.size();
  }

 private:
  friend class WorkerPool;
  mutable std::mutex mutex_;
  std::deque<std::function<void()>> tasks_;
  bool queued_ = false;  // in the pool's ready line or running
};

class WorkerPool {
 public:
  explicit WorkerPool(int threads);
  ~WorkerPool();  // stop()
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void post(const std::shared_ptr<Strand>& strand, std::function<void()> task);
  void post_at(Clock::time_point due, const std::shared_ptr<Strand>& strand, std::function<void()> task);
  // Runs what is queued to the end (nothing new is accepted), then joins the threads.
  void stop();
  int threads() const { return static_cast<int>(workers_.size()); }
  // The workers' busy fraction since the last call, [0, 1].
  double take_load();

 private:
  void work();
  void time();
  std::mutex mutex_;
  std::condition_variable ready_cv_, timer_cv_;
  std::deque<std::shared_ptr<Strand>> ready_;
  struct Timed {
    Clock::time_point due;
    uint64_t order;
    std::shared_ptr<Strand> strand;
    std::function<void()> task;
    bool operator>(const Timed& o) const { return due != o.due ? due > o.due : order > o.order; }
  };
  std::priority_queue<Timed, std::vector<Timed>, std::greater<>> timed_;
  uint64_t timed_order_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
  std::thread timer_;
  std::atomic<int64_t> busy_ns_{0};
  Clock::time_point load_since_ = Clock::now();
};

}  // namespace rds::server
