#include "jobs/job_runner.hpp"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <deque>

#include "jobs/iso_report.hpp"
#include "sim/core/input_text.hpp"

namespace rds::jobs {

Expected<CheckedSpec> check_spec(const std::string& text, const std::string& name,
                                 const std::string& models_dir) {
  auto spec = iso::parse_spec(text, name, models_dir, iso::ModelRefs::Names);
  if (!spec) return Error{spec.error()};
  auto plan = iso::make_plan(*spec);
  if (!plan) return Error{plan.error()};
  CheckedSpec c;
  c.spec = std::move(spec).value();
  c.plan = std::move(plan).value();
  return c;
}

// Why a held job's conditions stopped before the end.
enum class Abort { None, Stop, Cancelled, Lost, Failed };

struct JobRunner::Held {
  Claim claim;
  CheckedSpec checked;
  std::deque<size_t> pending;  // conditions neither stored nor started
  int running = 0;
  std::atomic<bool> abort{false};  // the runs stop at their next IPO step
  Abort why = Abort::None;         // (under mutex_)
  bool settling = false;           // a worker finishes, fails or releases it (under mutex_); held till then
  std::string error;               // Failed: the store's error, the job's reason
  int64_t id() const { return claim.job.id; }
};

JobRunner::JobRunner(JobStore& store, RunnerOptions options) : store_(store), o_(std::move(options)) {
  for (int k = 0; k < o_.workers; ++k) workers_.emplace_back([this] { work(); });
  if (o_.workers > 0) renewer_ = std::thread([this] { renew_leases(); });
}

JobRunner::~JobRunner() {
  stop();
}

void JobRunner::note(const std::string& line) const {
  if (o_.log) o_.log(line);
}

void JobRunner::wake() {
  wake_.notify_all();
}

void JobRunner::cancelled(int64_t job) {
  {
    std::lock_guard lock(mutex_);
    for (const auto& h : held_)
      if (h->id() == job && h->why == Abort::None) h->why = Abort::Cancelled, h->abort = true;
  }
  wake_.notify_all();
}

void JobRunner::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && workers_.empty()) return;
    stopping_ = true;
    for (const auto& h : held_)
      if (h->why == Abort::None) h->why = Abort::Stop, h->abort = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
  workers_.clear();
  if (renewer_.joinable()) renewer_.join();
  // Jobs held with conditions left that no worker was running: back to the queue too.
  std::list<std::shared_ptr<Held>> left;
  {
    std::lock_guard lock(mutex_);
    left.swap(held_);
  }
  for (const auto& h : left)
    if (auto r = store_.release(h->id(), o_.worker_id); !r)
      note("job " + std::to_string(h->id()) + ": " + r.error());
}

void JobRunner::work() {
  if (o_.nice > 0) setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), o_.nice);
  std::shared_ptr<Held> job;
  size_t condition = 0;
  while (next_condition(job, condition)) {
    // An exception out of a run (a bug, or memory exhausted) fails its job with the cause: it must not end
    // the server, and a job that ended it would end it again at each restart, until out of attempts.
    try {
      run_condition(*job, condition);
    } catch (const std::exception& e) {
      std::lock_guard lock(mutex_);
      fail_held(*job, "condition " + std::to_string(condition + 1) + ": an internal error: " + e.what());
    }
    std::unique_lock lock(mutex_);
    --job->running;
    if (job->running == 0 && !job->settling && (job->pending.empty() || job->abort)) settle(job, lock);
    job.reset();
  }
}

bool JobRunner::next_condition(std::shared_ptr<Held>& job, size_t& condition) {
  std::unique_lock lock(mutex_);
  for (;;) {
    if (stopping_) return false;
    // A job cancelled or lost while none of its conditions ran: nobody else settles it.
    auto idle = std::find_if(held_.begin(), held_.end(),
                             [](const auto& h) { return h->abort && h->running == 0 && !h->settling; });
    if (idle != held_.end()) {
      settle(std::shared_ptr<Held>(*idle), lock);
      continue;
    }
    for (const auto& h : held_) {
      if (h->abort || h->pending.empty()) continue;
      job = h;
      condition = h->pending.front();
      h->pending.pop_front();
      ++h->running;
      return true;
    }
    if (!claiming_) {
      claiming_ = true;
      lock.unlock();
      bool got = false;
      try {  // (an exception leaves the job to its lease: it comes back, and fails once out of attempts)
        got = claim();
      } catch (const std::exception& e) {
        note(std::string("job queue: claiming a job: an internal error: ") + e.what());
      }
      lock.lock();
      claiming_ = false;
      if (got) {
        wake_.notify_all();  // the other workers may take its conditions too
        continue;
      }
    }
    wake_.wait_for(lock, std::chrono::duration<double>(o_.poll_s));
  }
}

bool JobRunner::claim() {
  auto claimed = store_.claim(o_.worker_id, o_.lease_s);
  if (!claimed) {
    note("job queue: " + claimed.error());
    return false;
  }
  if (!*claimed) return false;
  auto h = std::make_shared<Held>();
  h->claim = std::move(**claimed);
  // Its name goes into messages, the log and its results (JSON: UTF-8 only). The wire takes one line of
  // UTF-8 only, but a store may hold an older server's jobs.
  h->claim.job.name = one_line(h->claim.job.name);
  const int64_t id = h->id();
  const std::string& worker = o_.worker_id;
  auto fail = [&](const std::string& why) {
    note("job " + std::to_string(id) + " failed: " + why);
    if (auto r = store_.finish(id, worker, why); !r) note("job " + std::to_string(id) + ": " + r.error());
    if (o_.changed) o_.changed(id);
    return true;
  };
  auto checked = check_spec(h->claim.spec, h->claim.job.name, o_.models_dir);
  if (!checked) return fail(checked.error());  // it checked at submission: the server's model changed since
  h->checked = std::move(checked).value();
  if (h->checked.conditions() != h->claim.job.conditions_total)
    return fail("its spec has " + std::to_string(h->checked.conditions()) + " conditions now, " +
                std::to_string(h->claim.job.conditions_total) + " when it was submitted");
  auto stored = store_.results(id);
  if (!stored) return fail(stored.error());
  for (size_t k = 0; k < stored->size(); ++k)
    if ((*stored)[k].empty()) h->pending.push_back(k);
  note("job " + std::to_string(id) + " (" + h->claim.job.name + ") started, attempt " +
       std::to_string(h->claim.job.attempts) + ": " + std::to_string(h->pending.size()) + " of " +
       std::to_string(stored->size()) + " conditions to run");
  if (o_.changed) o_.changed(id);
  std::unique_lock lock(mutex_);
  if (stopping_) {
    store_.release(id, worker);
    return false;
  }
  held_.push_back(h);
  if (h->pending.empty()) settle(h, lock);  // every result stored before a crash: only the finish is left
  return true;
}

void JobRunner::run_condition(Held& h, size_t k) {
  // Interactive sessions first: a condition starts only while they leave room (the server's rule).
  while (o_.may_start && !h.abort && !o_.may_start())
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  if (h.abort) return;
  const iso::Spec& spec = h.checked.spec;
  const iso::Task& t = h.checked.plan->tasks[k];
  std::vector<iso::CycleRun> cycles;
  double simulated = 0;
  nlohmann::json run = iso::run_task(spec, t, cycles, simulated, &h.abort);
  if (h.abort) return;  // cancelled, lost or stopping: nothing of it is stored
  nlohmann::json stored = {{"run", std::move(run)}, {"simulated_s", simulated}};
  std::vector<File> files;
  if (!cycles.empty()) {
    stored["plot"] = iso::report_run(spec, *t.cube, *t.path, cycles.front());
    for (auto& [name, data] : iso::run_files(spec, t, cycles.front()))
      files.push_back({name, std::move(data)});
  }
  auto put = store_.put_result(h.id(), o_.worker_id, static_cast<int>(k), stored.dump(), files);
  if (put && *put) {
    if (o_.changed) o_.changed(h.id());
    return;
  }
  std::lock_guard lock(mutex_);
  if (!put) {  // the store cannot take it (a full disk): the job fails with the reason
    fail_held(h, put.error());
  } else {  // no longer held: cancelled (perhaps through another server) or its lease lost
    if (h.why == Abort::None) h.why = Abort::Lost, h.abort = true;
  }
}

void JobRunner::fail_held(Held& h, const std::string& why) {
  if (h.why == Abort::None) h.why = Abort::Failed, h.error = why, h.abort = true;
}

void JobRunner::settle(const std::shared_ptr<Held>& h, std::unique_lock<std::mutex>& lock) {
  // Still held meanwhile: its lease is renewed while the finish assembles a large job's results.
  h->settling = true;
  Abort why = h->why;
  std::string error = h->error;
  lock.unlock();
  const std::string job = "job " + std::to_string(h->id());
  if (why == Abort::None) {
    try {  // (as a run's, an exception fails the job: it must not end the server)
      finish(*h);
    } catch (const std::exception& e) {
      why = Abort::Failed, error = std::string("its results: an internal error: ") + e.what();
    }
  }
  if (why == Abort::Failed) {
    note(job + " failed: " + error);
    if (auto r = store_.finish(h->id(), o_.worker_id, error); !r) note(job + ": " + r.error());
  } else if (why == Abort::Stop) {
    if (auto r = store_.release(h->id(), o_.worker_id); !r) note(job + ": " + r.error());
    note(job + " back in the queue (the server stops)");
  } else if (why != Abort::None) {
    note(job + (why == Abort::Cancelled ? " cancelled" : " no longer held (cancelled, or its lease lost)"));
  }
  if (o_.changed) o_.changed(h->id());
  lock.lock();
  held_.remove(h);
}

void JobRunner::finish(Held& h) {
  const int64_t id = h.id();
  const std::string job = "job " + std::to_string(id);
  const auto t0 = std::chrono::steady_clock::now();
  auto stored = store_.results(id);
  if (!stored) return note(job + ": " + stored.error());  // (the lease expires; another attempt finishes it)
  std::vector<nlohmann::json> runs, plots;
  double simulated = 0;
  for (const std::string& text : *stored) {
    const nlohmann::json r = nlohmann::json::parse(text, nullptr, false);
    if (r.is_discarded() || !r.contains("run")) return note(job + ": a stored result does not parse");
    runs.push_back(r["run"]);
    plots.push_back(r.value("plot", nlohmann::json()));
    simulated += r.value("simulated_s", 0.0);
  }
  const double wall = std::max(
      0.0, std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count() -
               h.claim.job.started);
  iso::Batch batch = iso::assemble(*h.checked.plan, std::move(runs), wall, simulated, o_.workers);
  batch.results["job"] = {{"id", id}, {"name", h.claim.job.name}, {"attempts", h.claim.job.attempts}};
  auto page = iso::report_html(batch.results, plots);
  std::string error;
  std::vector<File> files;
  if (!page)
    error = "the report: " + page.error();
  else
    files = {{"results.json", batch.results.dump(1) + "\n"}, {"report.html", std::move(page).value()}};
  auto done = store_.finish(id, o_.worker_id, error, files);
  if (!done) {  // a full disk: the job fails with the reason (a small write the store still takes)
    error = done.error();
    done = store_.finish(id, o_.worker_id, error);
  }
  if (!done) return note(job + ": " + done.error());
  if (!*done) return note(job + ": not finished here: it was cancelled meanwhile, or its lease lost");
  const double assembled = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  note(job + (error.empty()
                  ? " done: " + std::to_string(stored->size()) + " conditions, " +
                        std::to_string(batch.failed) + " failed runs; results.json and the report (" +
                        std::to_string(files[1].data.size() / 1000) + " kB) assembled in " +
                        format_text("%.2f s", assembled)
                  : " failed: " + error));
}

void JobRunner::renew_leases() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    wake_.wait_for(lock, std::chrono::duration<double>(o_.lease_s / 3));
    if (stopping_) break;
    std::vector<std::shared_ptr<Held>> held(held_.begin(), held_.end());
    lock.unlock();
    for (const auto& h : held) {
      if (h->abort) continue;
      auto renewed = store_.renew(h->id(), o_.worker_id, o_.lease_s);
      if (!renewed) {
        note("job " + std::to_string(h->id()) + ": renewing its lease: " + renewed.error());
      } else if (!*renewed) {
        {
          std::lock_guard relock(mutex_);
          if (h->why == Abort::None) h->why = Abort::Lost, h->abort = true;
        }
        wake_.notify_all();
      }
    }
    lock.lock();
  }
}

}  // namespace rds::jobs
