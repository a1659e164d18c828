#pragma once
// The server's threads: a fixed pool of workers running strands. A strand is one session's queue of tasks:
// its tasks run one at a time and in order (a session is single-threaded), tasks of different strands run in
// parallel. A worker runs one task of a strand, then the strand goes to the back of the line, so a session
// streaming as fast as it can shares the cores fairly with the others. Timed tasks (a paced stream's next
// step) are kept by the workers themselves: one idle worker (the timekeeper) sleeps until the earliest is
// due, then moves everything due into the line and runs the first itself — no timer thread, so a due step
// costs one wake-up, and steps that fall due together (paced streams share a 1 ms grid: kPaceGrid) share it.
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

// Paced streams step on this grid of the steady clock: a stream starts at the next grid point and, its IPO
// cycle being a whole number of milliseconds, stays on it, so the streams of a server fall due in groups that
// one wake-up serves (instead of one wake-up per step).
constexpr Clock::duration kPaceGrid = std::chrono::milliseconds(1);
// The first grid point at or after t.
inline Clock::time_point on_pace_grid(Clock::time_point t) {
  const Clock::duration since = t.time_since_epoch();
  return Clock::time_point((since + kPaceGrid - Clock::duration(1)) / kPaceGrid * kPaceGrid);
}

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
  // Runs what is queued to the end (timed tasks not yet due are dropped), then joins the threads.
  void stop();
  int threads() const { return static_cast<int>(workers_.size()); }
  // The workers' busy fraction since the last call, [0, 1].
  double take_load();

 private:
  void work();
  // Queues the task on its strand; true if the strand must join the ready line (the caller puts it there).
  static bool enqueue(Strand& strand, std::function<void()> task);
  // With mutex_ held: whom to wake for a strand just put in line (an idle worker, else the timekeeper;
  // nullptr: every worker is busy). Notified after the lock is released.
  std::condition_variable* waker();
  // With `lock` (on mutex_) held: moves the timed tasks due by now into the line; false if none was due.
  bool release_due(std::unique_lock<std::mutex>& lock);
  std::mutex mutex_;
  std::condition_variable ready_cv_;  // idle workers
  std::condition_variable timer_cv_;  // the timekeeper
  int idle_ = 0;                      // workers waiting on ready_cv_
  bool timekeeper_ = false;           // a worker waits on timer_cv_ for the earliest timed task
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
  std::atomic<int64_t> busy_ns_{0};
  Clock::time_point load_since_ = Clock::now();
};

}  // namespace rds::server
