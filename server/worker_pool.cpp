#include "server/worker_pool.hpp"

#include <algorithm>

namespace rds::server {

WorkerPool::WorkerPool(int threads) {
  for (int k = 0; k < std::max(1, threads); ++k) workers_.emplace_back([this] { work(); });
  timer_ = std::thread([this] { time(); });
}

WorkerPool::~WorkerPool() {
  stop();
}

void WorkerPool::post(const std::shared_ptr<Strand>& strand, std::function<void()> task) {
  bool wake = false;
  {
    std::lock_guard lock(strand->mutex_);
    strand->tasks_.push_back(std::move(task));
    if (!strand->queued_) strand->queued_ = wake = true;
  }
  if (!wake) return;  // it is in line or running; the worker that runs it takes the new task too
  {
    std::lock_guard lock(mutex_);
    ready_.push_back(strand);
  }
  ready_cv_.notify_one();
}

void WorkerPool::post_at(Clock::time_point due, const std::shared_ptr<Strand>& strand,
                         std::function<void()> task) {
  bool earliest;
  {
    std::lock_guard lock(mutex_);
    earliest = timed_.empty() || due < timed_.top().due;
    timed_.push({due, timed_order_++, strand, std::move(task)});
  }
  if (earliest) timer_cv_.notify_one();  // else the timer thread is already waiting for an earlier one
}

void WorkerPool::work() {
  for (;;) {
    std::shared_ptr<Strand> strand;
    {
      std::unique_lock lock(mutex_);
      ready_cv_.wait(lock, [&] { return !ready_.empty() || stopping_; });
      if (ready_.empty()) return;  // stopping, and nothing left
      strand = std::move(ready_.front());
      ready_.pop_front();
    }
    std::function<void()> task;
    {
      std::lock_guard lock(strand->mutex_);
      task = std::move(strand->tasks_.front());
      strand->tasks_.pop_front();
    }
    const auto t0 = Clock::now();
    task();  // (tasks catch their own exceptions: a session's failure is reported, never thrown here)
    busy_ns_ += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
    bool again;
    {
      std::lock_guard lock(strand->mutex_);
      again = !strand->tasks_.empty();
      strand->queued_ = again;
    }
    if (again) {
      std::lock_guard lock(mutex_);
      ready_.push_back(std::move(strand));  // to the back of the line: fair among sessions
      ready_cv_.notify_one();
    }
  }
}

void WorkerPool::time() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    if (timed_.empty()) {
      timer_cv_.wait(lock);
      continue;
    }
    const Clock::time_point due = timed_.top().due;
    if (Clock::now() < due) {
      timer_cv_.wait_until(lock, due);
      continue;
    }
    // Everything due now, in one go (many paced sessions fall due together).
    std::vector<Timed> due_now;
    while (!timed_.empty() && timed_.top().due <= Clock::now()) {
      due_now.push_back(timed_.top());
      timed_.pop();
    }
    lock.unlock();
    for (Timed& t : due_now) post(t.strand, std::move(t.task));
    lock.lock();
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
  if (timer_.joinable()) timer_.join();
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
