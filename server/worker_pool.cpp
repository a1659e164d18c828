#include "server/worker_pool.hpp"

#include <algorithm>

namespace rds::server {

WorkerPool::WorkerPool(int threads) {
  for (int k = 0; k < std::max(1, threads); ++k) workers_.emplace_back([this] { work(); });
}

WorkerPool::~WorkerPool() {
  stop();
}

bool WorkerPool::enqueue(Strand& strand, std::function<void()> task) {
  std::lock_guard lock(strand.mutex_);
  strand.tasks_.push_back(std::move(task));
  if (strand.queued_) return false;  // in line or running: the worker that runs it takes the new task too
  return strand.queued_ = true;
}

std::condition_variable* WorkerPool::waker() {
  if (idle_ > 0) return &ready_cv_;
  if (timekeeper_) return &timer_cv_;  // every other worker is busy: the timekeeper takes it
  return nullptr;                      // all busy: the first to finish takes it
}

void WorkerPool::post(const std::shared_ptr<Strand>& strand, std::function<void()> task) {
  if (!enqueue(*strand, std::move(task))) return;
  std::condition_variable* wake;
  {
    std::lock_guard lock(mutex_);
    ready_.push_back(strand);
    wake = waker();
  }
  if (wake) wake->notify_one();  // outside the lock: the woken worker does not run into it
}

void WorkerPool::post_at(Clock::time_point due, const std::shared_ptr<Strand>& strand,
                         std::function<void()> task) {
  std::condition_variable* wake = nullptr;
  {
    std::lock_guard lock(mutex_);
    const bool earliest = timed_.empty() || due < timed_.top().due;
    timed_.push({due, timed_order_++, strand, std::move(task)});
    if (earliest && timekeeper_)
      wake = &timer_cv_;  // to wait for this one instead
    else if (earliest && idle_ > 0)
      wake = &ready_cv_;  // no timekeeper (every worker was busy or idle untimed): one becomes it
  }
  if (wake) wake->notify_one();
}

bool WorkerPool::release_due(std::unique_lock<std::mutex>& lock) {
  const auto now = Clock::now();
  if (timed_.empty() || timed_.top().due > now) return false;
  std::vector<Timed> due;  // everything due now, in one go: paced streams fall due together
  while (!timed_.empty() && timed_.top().due <= now) {
    due.push_back(std::move(const_cast<Timed&>(timed_.top())));  // (moved out, then popped at once)
    timed_.pop();
  }
  lock.unlock();
  std::vector<std::shared_ptr<Strand>> ready;
  for (Timed& t : due)
    if (enqueue(*t.strand, std::move(t.task))) ready.push_back(std::move(t.strand));
  lock.lock();
  std::vector<std::condition_variable*> wake;
  for (size_t k = 0; k < ready.size(); ++k) {
    ready_.push_back(std::move(ready[k]));
    if (k > 0) wake.push_back(waker());  // the first is this worker's own
  }
  lock.unlock();
  for (std::condition_variable* cv : wake)
    if (cv) cv->notify_one();
  lock.lock();
  return true;
}

void WorkerPool::work() {
  std::unique_lock lock(mutex_);
  for (;;) {
    if (release_due(lock)) continue;
    if (!ready_.empty()) {
      std::shared_ptr<Strand> strand = std::move(ready_.front());
      ready_.pop_front();
      // Timed tasks still waiting and a worker idle without a timer: it takes over the timekeeping.
      const bool hand_over = !timekeeper_ && !timed_.empty() && idle_ > 0;
      lock.unlock();
      if (hand_over) ready_cv_.notify_one();
      std::function<void()> task;
      {
        std::lock_guard strand_lock(strand->mutex_);
        task = std::move(strand->tasks_.front());
        strand->tasks_.pop_front();
      }
      const auto t0 = Clock::now();
      task();  // (tasks catch their own exceptions: a session's failure is reported, never thrown here)
      busy_ns_ += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
      bool again;
      {
        std::lock_guard strand_lock(strand->mutex_);
        again = !strand->tasks_.empty();
        strand->queued_ = again;
      }
      lock.lock();
      if (again) ready_.push_back(std::move(strand));  // to the back of the line: fair among sessions
      continue;
    }
    if (stopping_) return;  // nothing left in line
    if (!timekeeper_ && !timed_.empty()) {
      timekeeper_ = true;
      const Clock::time_point due = timed_.top().due;  // a copy: the heap may grow while this waits
      timer_cv_.wait_until(lock, due);
      timekeeper_ = false;
    } else {
      ++idle_;
      ready_cv_.wait(lock);
      --idle_;
    }
  }
}

void WorkerPool::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && workers_.empty()) return;
    stopping_ = true;
    timed_ = {};  // paced steps not yet due are dropped
  }
  ready_cv_.notify_all();
  timer_cv_.notify_all();
  for (std::thread& t : workers_)
    if (t.joinable()) t.join();
  workers_.clear();
}

double WorkerPool::take_load() {
  const auto now = Clock::now();
  const double wall =
      std::chrono::duration<double>(now - load_since_).count() * std::max<size_t>(1, workers_.size());
  load_since_ = now;
  const double busy = static_cast<double>(busy_ns_.exchange(0)) * 1e-9;
  return wall > 0 ? std::clamp(busy / wall, 0.0, 1.0) : 0.0;
}

}  // namespace rds::server
