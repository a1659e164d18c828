// The job queue's workers in this process, on a real SQLite store: a job runs end to end into results.json,
// the report and the traces; a job claimed again after its worker died resumes at the conditions not stored
// (the stored one is kept, not run again); a cancelled job stops; a stopping runner gives its job back
// without counting the attempt; a spec that no longer checks fails with its reason; a name that is not UTF-8
// and a stored result that is corrupt end neither the job's worker nor the process.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "jobs/iso_report.hpp"
#include "jobs/job_runner.hpp"
#include "tests/fixtures/build_paths.hpp"
#include "tests/fixtures/temp_dir.hpp"

namespace rds::jobs {
namespace {

const std::string kModels = rds::test::source_dir() + "/models";

std::string fresh_dir(const std::string& name) {
  return test::fresh_dir("runner_" + name);
}

// Three runs of the line test without dynamics (a kinematic run is quick and follows its command exactly).
std::string spec_text(const std::string& speeds = "[100, 50, 30]") {
  return R"({"format": "rds-iso9283/1", "model": "puma560", "rated": {"vel_cp": 0.3}, "tests": ["line"],
             "conditions": {"speed_pct": )" +
         speeds + R"(, "load_pct": [100], "planner": ["smooth"], "flyby": ["exact"], "dynamics": ["none"]}})";
}

std::unique_ptr<JobStore> open_store(const std::string& dir) {
  auto s = open_sqlite_store(dir);
  EXPECT_TRUE(s.ok()) << s.error();
  return std::move(s).value();
}

int64_t submit(JobStore& store, const std::string& text) {
  auto checked = check_spec(text, "line.json", kModels);
  EXPECT_TRUE(checked.ok()) << checked.error();
  return *store.submit("ann", "line.json", text, 0, checked->conditions());
}

RunnerOptions options(int workers, std::vector<std::string>* log = nullptr) {
  RunnerOptions o;
  o.workers = workers;
  o.worker_id = "test-" + std::to_string(getpid());
  o.models_dir = kModels;
  o.poll_s = 0.05;
  if (log) o.log = [log](const std::string& line) { log->push_back(line); };  // (workers: one at a time)
  return o;
}

// Until the job is over (done, failed, cancelled), at most `timeout_s`.
JobInfo wait_over(JobStore& store, int64_t id, double timeout_s = 60) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const JobInfo j = **store.get(id);
    if (j.state != JobState::Queued && j.state != JobState::Running) return j;
    if (std::chrono::steady_clock::now() > until) return j;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

TEST(JobRunner, AJobRunsEndToEndIntoItsResultsReportAndTraces) {
  const std::string dir = fresh_dir("e2e");
  auto store = open_store(dir);
  const int64_t id = submit(*store, spec_text());
  std::vector<int64_t> changes;
  RunnerOptions o = options(2);
  std::mutex m;
  o.changed = [&](int64_t job) {
    std::lock_guard lock(m);
    changes.push_back(job);
  };
  JobRunner runner(*store, o);
  runner.wake();
  const JobInfo j = wait_over(*store, id);
  runner.stop();
  ASSERT_EQ(j.state, JobState::Done) << j.error;
  EXPECT_EQ(j.conditions_done, 3);
  EXPECT_EQ(j.attempts, 1);
  EXPECT_GE(changes.size(), 4u);  // started, 3 conditions, done
  const auto files = *store->files(id);
  ASSERT_EQ(files.size(), 8u);  // results.json, report.html, 3 × (program, trace)
  auto results = store->read_file(id, "results.json", 0, 1 << 24);
  const nlohmann::json r = nlohmann::json::parse((*results)->data);
  ASSERT_EQ(r["runs"].size(), 3u);
  EXPECT_EQ(r["job"]["id"], id);
  for (const auto& run : r["runs"]) {
    ASSERT_TRUE(run["ok"].get<bool>()) << run.dump();
    // Kinematic: the TCP is on its command, so the line's accuracy AT_p is 0 to rounding (1 nm).
    EXPECT_LT(run["sections"][0]["AT_p_mm"].get<double>(), 1e-4) << run.dump();
  }
  EXPECT_EQ(r["runs"][1]["condition"]["label"], "v50 l100 smooth exact none");
  auto report = store->read_file(id, "report.html", 0, 64);
  EXPECT_EQ((*report)->data.substr(0, 15), "<!doctype html>");
  auto trace = store->read_file(id, "traces/2_line_v50_l100_smooth_exact_none.csv", 0, 2);
  ASSERT_TRUE(trace->has_value());
  EXPECT_EQ((*trace)->data, "t,");
}

TEST(JobRunner, AJobWhoseWorkerDiedResumesAtTheConditionsNotStored) {
  const std::string dir = fresh_dir("resume");
  StoreOptions so;
  so.max_attempts = 3;
  auto opened = open_sqlite_store(dir, so);
  ASSERT_TRUE(opened.ok());
  JobStore& store = **opened;
  const int64_t id = submit(store, spec_text());
  // A worker that stored condition 1 and died: its lease runs out 0.2 s after the claim.
  ASSERT_TRUE(store.claim("dead", 0.2)->has_value());
  const auto claimed = std::chrono::steady_clock::now();
  // Its result as a worker stores it (run and plot), marked.
  auto checked = check_spec(spec_text(), "line.json", kModels);
  const iso::Task& t = checked->plan->tasks[1];
  std::vector<iso::CycleRun> cycles;
  double simulated = 0;
  nlohmann::json run = iso::run_task(checked->spec, t, cycles, simulated);
  run["marker"] = "stored before the crash";
  const nlohmann::json marker = {{"run", run},
                                 {"simulated_s", simulated},
                                 {"plot", iso::report_run(checked->spec, *t.cube, *t.path, cycles.front())}};
  ASSERT_TRUE(*store.put_result(id, "dead", 1, marker.dump(), {{"traces/from_before.csv", "x"}}));
  std::this_thread::sleep_until(claimed + std::chrono::milliseconds(300));
  std::vector<std::string> log;
  JobRunner runner(store, options(1, &log));
  const JobInfo j = wait_over(store, id);
  runner.stop();
  ASSERT_EQ(j.state, JobState::Done) << j.error;
  EXPECT_EQ(j.attempts, 2);
  EXPECT_EQ(j.conditions_done, 3);
  bool resumed = false;
  for (const std::string& line : log)
    resumed |= line.find("attempt 2: 2 of 3 conditions to run") != line.npos;
  EXPECT_TRUE(resumed);
  const nlohmann::json r = nlohmann::json::parse((**store.read_file(id, "results.json", 0, 1 << 24)).data);
  ASSERT_EQ(r["runs"].size(), 3u);
  EXPECT_EQ(r["runs"][1]["marker"], "stored before the crash");  // kept, not run again
  EXPECT_EQ(r["runs"][0]["condition"]["label"], "v100 l100 smooth exact none");
  EXPECT_GT(r["simulated_s"].get<double>(), simulated);
  EXPECT_EQ(store.results(id)->size(), 3u);
}

TEST(JobRunner, ACancelledJobStopsAndAStoppingRunnerGivesItsJobBack) {
  const std::string dir = fresh_dir("cancel");
  auto store = open_store(dir);
  // 20 conditions with the ODE: long enough to be caught running.
  const std::string slow = R"({"format": "rds-iso9283/1", "model": "puma560", "rated": {"vel_cp": 0.3},
      "tests": ["line"], "conditions": {"speed_pct": [5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
      21, 22, 23, 24], "load_pct": [100], "planner": ["smooth"], "flyby": ["exact"]}})";
  const int64_t a = submit(*store, slow), b = submit(*store, slow);
  {
    JobRunner runner(*store, options(1));
    while ((**store->get(a)).conditions_done < 1) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_TRUE(*store->cancel(a, "ann"));
    runner.cancelled(a);
    // The next job starts once the cancelled one has stopped.
    while ((**store->get(b)).state != JobState::Running)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    runner.stop();
  }
  const JobInfo ja = **store->get(a), jb = **store->get(b);
  EXPECT_EQ(ja.state, JobState::Cancelled);
  EXPECT_LT(ja.conditions_done, 20);
  EXPECT_EQ(jb.state, JobState::Queued);  // given back
  EXPECT_EQ(jb.attempts, 0);              // not counted
  EXPECT_EQ((**store->claim("next", 30)).job.id, b);
}

TEST(JobRunner, ASpecThatNoLongerChecksFailsTheJobWithItsReason) {
  const std::string dir = fresh_dir("badspec");
  auto store = open_store(dir);
  // Queued (by an older server, say) with a model this server does not have.
  const int64_t id = *store->submit("ann", "old.json", R"({"format": "rds-iso9283/1", "model": "gone",
      "rated": {"vel_cp": 0.3}, "tests": ["line"]})",
                                    0, 12);
  JobRunner runner(*store, options(1));
  const JobInfo j = wait_over(*store, id);
  runner.stop();
  EXPECT_EQ(j.state, JobState::Failed);
  EXPECT_NE(j.error.find("old.json: /model: no model \"gone\" on this server"), std::string::npos) << j.error;
}

TEST(JobRunner, AJobNamedInBytesThatAreNotUtf8IsDoneUnderItsEscapedName) {
  // Queued by an older server (the wire now takes one line of UTF-8 only): its results are JSON, which
  // takes UTF-8 only. That ended the server with an uncaught exception, at each restart again.
  const std::string dir = fresh_dir("name");
  auto store = open_store(dir);
  const int64_t id = *store->submit("ann", "bad\xc2\nname.json", spec_text("[100]"), 0, 1);
  JobRunner runner(*store, options(1));
  const JobInfo j = wait_over(*store, id);
  runner.stop();
  ASSERT_EQ(j.state, JobState::Done) << j.error;
  const nlohmann::json r = nlohmann::json::parse((**store->read_file(id, "results.json", 0, 1 << 24)).data);
  EXPECT_EQ(r["job"]["name"], "bad\\xc2\\nname.json");
}

TEST(JobRunner, ACorruptStoredResultFailsItsJobWithTheCauseAndTheWorkerGoesOn) {
  StoreOptions so;
  so.max_attempts = 3;
  auto opened = open_sqlite_store(fresh_dir("corrupt"), so);
  ASSERT_TRUE(opened.ok());
  JobStore& store = **opened;
  // A worker stored the job's one result and died before the finish; the result's number is a string (a
  // damaged file, or another build's format).
  const int64_t bad = submit(store, spec_text("[100]"));
  ASSERT_TRUE(store.claim("dead", 0.2)->has_value());
  const auto claimed = std::chrono::steady_clock::now();
  ASSERT_TRUE(*store.put_result(bad, "dead", 0, R"({"run": {}, "simulated_s": "1.5"})", {}));
  std::this_thread::sleep_until(claimed + std::chrono::milliseconds(300));
  const int64_t good = submit(store, spec_text("[100]"));
  std::vector<std::string> log;
  JobRunner runner(store, options(1, &log));
  const JobInfo jb = wait_over(store, bad), jg = wait_over(store, good);
  runner.stop();
  EXPECT_EQ(jb.state, JobState::Failed);
  EXPECT_NE(jb.error.find("its results: an internal error: [json.exception.type_error.302]"),
            std::string::npos)
      << jb.error;
  EXPECT_EQ(jg.state, JobState::Done) << jg.error;  // the same worker, after it
}

}  // namespace
}  // namespace rds::jobs
