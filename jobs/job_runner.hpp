#pragma once
// The job queue's workers (docs/jobs.md): threads that claim jobs from the store and run their conditions —
// one ISO 9283 run (a test under one grid point) each — in this process, storing each result with its files
// as it completes. The workers share the conditions of the jobs this process holds, so one job of 24 runs
// keeps every worker busy; a held job's lease is renewed while it runs, and a job claimed again after a crash
// resumes at the conditions not stored. The last condition's worker assembles results.json and the report
// from the stored results and finishes the job with them.
#include <atomic>
#include <condition_variable>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "jobs/iso_batch.hpp"
#include "jobs/job_store.hpp"

namespace rds::jobs {

// A submitted spec (self-contained: the model document in it, or a model name of `models_dir`), parsed and
// laid out; an error is the spec's "<name>: <pointer>: <what>".
struct CheckedSpec {
  iso::Spec spec;
  std::unique_ptr<iso::Plan> plan;
  int conditions() const { return static_cast<int>(plan->tasks.size()); }
};
Expected<CheckedSpec> check_spec(const std::string& text, const std::string& name,
                                 const std::string& models_dir);

struct RunnerOptions {
  int workers = 1;         // threads
  std::string worker_id;   // this process in the leases: unique per start (a restarted server is another)
  std::string models_dir;  // where a spec's model name is looked up
  double lease_s = 30;     // a lease not renewed for this long expires; renewed every lease_s / 3
  double poll_s = 1;       // an idle worker looks at the queue this often (and at once on wake())
  int nice = 10;           // the workers' threads' nice value: interactive sessions' threads come first
  // False while interactive sessions are busy: a worker waits before its next condition (asked every 100 ms).
  std::function<bool()> may_start;
  std::function<void(int64_t job)> changed;          // its state or progress changed (a worker thread)
  std::function<void(const std::string& line)> log;  // what the server's log says of jobs
};

class JobRunner {
 public:
  JobRunner(JobStore& store, RunnerOptions options);  // starts the workers
  ~JobRunner();                                       // stop()
  JobRunner(const JobRunner&) = delete;
  JobRunner& operator=(const JobRunner&) = delete;

  void wake();  // a job was submitted: an idle worker looks now
  // A job of this process was cancelled: its running conditions end at their next IPO step, unstored.
  void cancelled(int64_t job);
  // Stops now: running conditions end at their next IPO step, unstored, and each job held goes back to the
  // queue (released: the attempt is not counted); then joins the workers.
  void stop();

 private:
  struct Held;
  void work();
  void renew_leases();
  // A condition to run (its job and index), claiming a job when none held has one left; false: none now.
  bool next_condition(std::shared_ptr<Held>& job, size_t& condition);
  bool claim();
  void run_condition(Held& job, size_t condition);
  void fail_held(Held& job, const std::string& why);  // (with mutex_ held) the first cause is kept
  // The job's last condition is over, or it stopped (with `lock` on mutex_ held): finish, fail or release
  // it, then let it go.
  void settle(const std::shared_ptr<Held>& job, std::unique_lock<std::mutex>& lock);
  void finish(Held& job);
  void note(const std::string& line) const;

  JobStore& store_;
  RunnerOptions o_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::list<std::shared_ptr<Held>> held_;
  bool claiming_ = false;  // one worker at a time asks the store for a job
  bool stopping_ = false;
  std::vector<std::thread> workers_;
  std::thread renewer_;
};

}  // namespace rds::jobs
