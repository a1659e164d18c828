// The job queue through real rds-server processes on real SQLite files (docs/jobs.md): a job end to end
// over DDS with its files read back in chunks byte for byte; a bad spec refused at submission with nothing
// queued; owners; 3 clients × 20 jobs on 2 workers, each done once; kill -9 while jobs are queued and
// running, restart on the same directory, every job finished exactly once with all its conditions; cancel
// while running; a missing, corrupt or read-only data directory refused at start-up; a disk that fills
// mid-run failing the job with its reason and leaving the store consistent.
#include <sqlite3.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "client_cpp/client/job_queue.hpp"
#include "sim/model/load_model.hpp"
#include "sim/rcs/program_json.hpp"
#include "sim/session/program_runner.hpp"
#include "tests/fixtures/build_paths.hpp"
#include "tests/fixtures/temp_dir.hpp"
#include "tests/fixtures/tmpfs.hpp"
#include "tests/server/server_fixture.hpp"

namespace rds::test {
namespace {

using client::JobQueue;
using jobs::JobInfo;
using jobs::JobState;

std::string fresh_dir(const std::string& name) {
  return test::fresh_dir("server_jobs_" + name);
}

// "client2" (GCC 12 warns of a literal + std::to_string: a false -Wrestrict).
std::string numbered(const char* prefix, int k) {
  return std::string(prefix).append(std::to_string(k));
}

// The line test under `speeds` (smooth, exact stop), with the ODE or without dynamics ("none": quick), traced
// at the position-loop rate or at the IPO cycle ("ipo": 48 times fewer samples to evaluate and
// plot).
std::string spec(const std::string& speeds, const std::string& dynamics = "ode",
                 const std::string& trace = "position_loop") {
  // (The cube as the search finds it, given: a submission and a claim then check it instead of searching.)
  return R"({"format": "rds-iso9283/1", "model": "puma560", "rated": {"vel_cp": 0.3}, "tests": ["line"],
             "cube": {"centre_m": [0.655, 0, 0], "side_m": 0.357}, "conditions": {"speed_pct": )" +
         speeds + R"(, "load_pct": [100], "planner": ["smooth"], "flyby": ["exact"], "dynamics": [")" +
         dynamics + R"("]}, "measurement": {"trace": ")" + trace + R"("}})";
}

// The queued job's id; 0 (and a failure) when the submission was refused.
int64_t submit_ok(JobQueue& q, const std::string& text, const std::string& name) {
  const client::Reply r = q.submit(text, name);
  EXPECT_EQ(r.status, RrsStatus::Ok) << r.text;
  return r.status == RrsStatus::Ok ? r.jobs.front().id : 0;
}

// The job's status; a failure (and an empty status) when the call fails.
JobInfo status_of(JobQueue& q, int64_t id) {
  const client::Reply r = q.status(id);
  EXPECT_EQ(r.status, RrsStatus::Ok) << r.text;
  return r.status == RrsStatus::Ok ? r.jobs.front() : JobInfo{};
}

class JobServerTest : public ::testing::Test {
 protected:
  void start(const std::string& data, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"--data", data};
    args.insert(args.end(), extra.begin(), extra.end());
    server_ = std::make_unique<ServerProcess>(domain_.domain(), "rds-jobs", args);
  }
  std::unique_ptr<client::Client> connect() {
    auto c = client::Client::connect({domain_.domain(), 10, {}});
    EXPECT_TRUE(c.ok()) << c.error();
    if (!c.ok()) return nullptr;
    EXPECT_TRUE(c.value()->wait_for_server(server_->id(), 20)) << "server not discovered";
    return std::move(c).value();
  }
  // Until every job is over (or timeout_s); their last statuses.
  std::vector<JobInfo> wait_all(JobQueue& q, const std::vector<int64_t>& ids, double timeout_s = 120) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      std::vector<JobInfo> now;
      bool all_over = true;
      for (int64_t id : ids) {
        const client::Reply r = q.status(id);
        if (r.status != RrsStatus::Ok) {
          all_over = false;  // (a server restarting)
          break;
        }
        now.push_back(r.jobs.front());
        all_over &= now.back().state != JobState::Queued && now.back().state != JobState::Running;
      }
      if (all_over || std::chrono::steady_clock::now() > until) return now;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  DomainLock domain_;
  std::unique_ptr<ServerProcess> server_;
};

// The store as a second connection sees it (WAL: readers beside the server's writer).
std::unique_ptr<jobs::JobStore> open_store(const std::string& dir) {
  auto s = jobs::open_sqlite_store(dir);
  EXPECT_TRUE(s.ok()) << s.error();
  return s.ok() ? std::move(s).value() : nullptr;
}

TEST_F(JobServerTest, AJobRunsEndToEndAndItsFilesComeBackInChunksByteForByte) {
  const std::string data = fresh_dir("e2e");
  start(data, {"--job-workers", "2"});
  auto c = connect();
  JobQueue ann(*c, server_->id(), "ann"), bob(*c, server_->id(), "bob");
  // A bad spec: refused with its pointer, nothing queued.
  const client::Reply bad = ann.submit(spec("[100, 0]"), "bad.json");
  EXPECT_EQ(bad.status, RrsStatus::InvalidArgument);
  EXPECT_EQ(bad.text, "JOB_SUBMIT: bad.json: /conditions/speed_pct/1: must be in (0, 100] % (got 0)");
  // A name or an identity that is not one line of UTF-8 (listings, logs and the results show them): refused
  // as the request's fault, nothing queued.
  const client::Reply named = ann.submit(spec("[100]"), "bad\xc2\nname.json");
  EXPECT_EQ(named.status, RrsStatus::BadRequest);
  EXPECT_EQ(named.text, R"(name: "bad\xc2\nname.json" is not one line of UTF-8 text)");
  JobQueue forged(*c, server_->id(), "ann\nbob");
  const client::Reply who = forged.submit(spec("[100]"), "line.json");
  EXPECT_EQ(who.status, RrsStatus::BadRequest);
  EXPECT_EQ(who.text, R"(identity: "ann\nbob" is not one line of UTF-8 text)");
  EXPECT_TRUE(ann.list(true).jobs.empty());
  auto watch = ann.watch();
  ASSERT_TRUE(watch->wait_matched(5));
  const client::Reply r = ann.submit(spec("[100, 70, 40]"), "line.json");
  ASSERT_EQ(r.status, RrsStatus::Ok) << r.text;
  const JobInfo queued = r.jobs.front();
  EXPECT_EQ(queued.owner, "ann");
  EXPECT_EQ(queued.conditions_total, 3);
  // Its progress as samples: each condition counted, in order, then done.
  std::vector<int> progress;
  for (JobState s = queued.state; s != JobState::Done;) {
    auto sample = watch->next(30);
    ASSERT_TRUE(sample) << "no progress sample within 30 s";
    if (progress.empty() || progress.back() != sample->conditions_done)
      progress.push_back(sample->conditions_done);
    s = sample->state;
    ASSERT_NE(s, JobState::Failed) << sample->error;
  }
  EXPECT_EQ(progress.back(), 3);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  // Others may read it, but not cancel or delete it.
  EXPECT_EQ(status_of(bob, queued.id).state, JobState::Done);
  EXPECT_EQ(bob.remove(queued.id).status, RrsStatus::NotOwner);
  EXPECT_EQ(bob.cancel(queued.id).status, RrsStatus::NotOwner);
  EXPECT_EQ(ann.cancel(queued.id).status, RrsStatus::WrongState);  // over: nothing to cancel
  // Every file, read over the wire in 256 KiB chunks, is the store's to the byte.
  const client::Reply files = ann.files(queued.id);
  ASSERT_EQ(files.files.size(), 8u);
  auto store = open_store(data);
  bool chunked = false;
  for (const jobs::FileInfo& f : files.files) {
    auto wire = ann.read(queued.id, f.name);
    ASSERT_TRUE(wire.ok()) << f.name << ": " << wire.error();
    const auto direct = store->read_file(queued.id, f.name, 0, int64_t{1} << 30);
    ASSERT_TRUE(direct.ok() && direct->has_value());
    EXPECT_EQ(*wire, (*direct)->data) << f.name;
    EXPECT_EQ(static_cast<int64_t>(wire->size()), f.size);
    chunked |= f.size > rds_wire_JOB_CHUNK_MAX;
  }
  EXPECT_TRUE(chunked) << "no file was larger than one chunk (the report inlines d3: ~280 KiB)";
  const nlohmann::json results = nlohmann::json::parse(*ann.read(queued.id, "results.json"));
  ASSERT_EQ(results["runs"].size(), 3u);
  for (const auto& run : results["runs"]) EXPECT_TRUE(run["ok"].get<bool>()) << run.dump();
  EXPECT_EQ(ann.read(queued.id, "nope.csv").error(),
            "unknown job: JOB_READ: job 1 has no file \"nope.csv\" (JOB_FILES lists them)");
  EXPECT_EQ(bob.remove(queued.id).status, RrsStatus::NotOwner);
  EXPECT_EQ(ann.remove(queued.id).status, RrsStatus::Ok);
  EXPECT_EQ(ann.status(queued.id).status, RrsStatus::UnknownJob);
  EXPECT_EQ(server_->stop(), 0);
}

TEST_F(JobServerTest, ThreeClientsSubmittingTwentyJobsEachOnTwoWorkersHaveEveryJobDoneOnce) {
  const std::string data = fresh_dir("many");
  start(data, {"--job-workers", "2"});
  std::vector<std::future<std::vector<int64_t>>> clients;
  for (int k = 0; k < 3; ++k)
    clients.push_back(std::async(std::launch::async, [this, k] {
      auto c = connect();
      JobQueue q(*c, server_->id(), numbered("client", k));
      std::vector<int64_t> ids;
      for (int j = 0; j < 20; ++j) {
        const client::Reply r = q.submit(spec("[100]", "none", "ipo"), numbered("j", j) + ".json", j % 3);
        EXPECT_EQ(r.status, RrsStatus::Ok) << r.text;
        if (r.status == RrsStatus::Ok) ids.push_back(r.jobs.front().id);
      }
      return ids;
    }));
  std::vector<int64_t> all;
  for (auto& f : clients)
    for (int64_t id : f.get()) all.push_back(id);
  ASSERT_EQ(all.size(), 60u);
  EXPECT_EQ(std::set<int64_t>(all.begin(), all.end()).size(), 60u);
  auto c = connect();
  JobQueue q(*c, server_->id(), "watcher");
  for (const JobInfo& j : wait_all(q, all)) {
    EXPECT_EQ(j.state, JobState::Done) << j.id << ": " << j.error;
    EXPECT_EQ(j.attempts, 1) << j.id;
    EXPECT_EQ(j.conditions_done, 1) << j.id;
  }
  EXPECT_EQ(q.list(true).jobs.size(), 60u);
  EXPECT_EQ(q.list(false).jobs.size(), 0u);  // the watcher's own: none
  EXPECT_EQ(server_->stop(), 0);
  auto store = open_store(data);
  for (int64_t id : all) EXPECT_EQ(store->files(id)->size(), 4u) << id;  // once: results, report, 1 run
}

TEST_F(JobServerTest, KilledWithJobsQueuedAndRunningAndRestartedEveryJobFinishesExactlyOnce) {
  const std::string data = fresh_dir("kill");
  const std::vector<std::string> args = {"--job-workers", "2", "--job-lease", "3"};
  start(data, args);
  std::vector<int64_t> ids;
  {
    auto c = connect();
    JobQueue q(*c, server_->id(), "ann");
    for (int k = 0; k < 6; ++k) {
      const client::Reply r = q.submit(spec("[100, 80, 60, 50]"), numbered("job", k) + ".json");
      ASSERT_EQ(r.status, RrsStatus::Ok) << r.text;
      ids.push_back(r.jobs.front().id);
    }
    // Killed once some conditions are stored, with jobs running and others still queued.
    for (;;) {
      int done = 0, queued = 0;
      for (const JobInfo& j : q.list().jobs) done += j.conditions_done, queued += j.state == JobState::Queued;
      if (done >= 5 && queued > 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    server_->kill_hard();
  }
  std::map<int64_t, JobInfo> at_kill;
  {
    auto store = open_store(data);
    const auto listed = store->list();  // (kept: the loop must not run over a temporary's value)
    for (const JobInfo& j : *listed) at_kill[j.id] = j;
  }
  int running = 0;
  for (const auto& [id, j] : at_kill) running += j.state == JobState::Running;
  EXPECT_GE(running, 1);
  start(data, args);  // the same directory; another worker id
  auto c = connect();
  JobQueue q(*c, server_->id(), "ann");
  // (24 conditions on ODE: about a minute under ASan alone, more beside other test processes)
  const std::vector<JobInfo> end = wait_all(q, ids, 200);
  ASSERT_EQ(end.size(), ids.size());
  EXPECT_EQ(server_->stop(), 0);
  auto store = open_store(data);
  for (const JobInfo& j : end) {
    ASSERT_EQ(j.state, JobState::Done) << j.id << ": " << j.error;  // (else it has no results.json to read)
    EXPECT_EQ(j.conditions_done, 4) << j.id;
    // The jobs running at the kill were claimed again after their lease ran out; the others at least once
    // (a worker stalled past its lease while the other one claimed would count one more: no result twice).
    EXPECT_GE(j.attempts, at_kill[j.id].state == JobState::Running ? 2 : 1)
        << j.id << " at the kill: " << to_string(at_kill[j.id].state) << " " << at_kill[j.id].conditions_done
        << " done, attempts " << at_kill[j.id].attempts;
    // Every condition once: 4 results, 4 runs in results.json with the 4 grid points, 2 + 4 × 2 files.
    const auto results = *store->results(j.id);
    EXPECT_EQ(std::count_if(results.begin(), results.end(), [](const std::string& r) { return !r.empty(); }),
              4);
    EXPECT_EQ(store->files(j.id)->size(), 10u);
    const nlohmann::json r =
        nlohmann::json::parse((**store->read_file(j.id, "results.json", 0, 1 << 30)).data);
    std::set<std::string> labels;
    for (const auto& run : r["runs"]) labels.insert(run["condition"]["label"].get<std::string>());
    EXPECT_EQ(labels, (std::set<std::string>{"v100 l100 smooth exact ode", "v80 l100 smooth exact ode",
                                             "v60 l100 smooth exact ode", "v50 l100 smooth exact ode"}));
    // What was stored before the kill is what the results hold (not run again).
    EXPECT_GE(j.conditions_done, at_kill[j.id].conditions_done);
  }
}

TEST_F(JobServerTest, ACancelledRunningJobStopsAndStoresNothingMore) {
  const std::string data = fresh_dir("cancel");
  start(data, {"--job-workers", "1"});
  auto c = connect();
  JobQueue q(*c, server_->id(), "ann");
  const int64_t id =
      submit_ok(q, spec("[5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]"), "slow.json");
  const int64_t next = submit_ok(q, spec("[100]", "none"), "next.json");
  ASSERT_TRUE(id > 0 && next > 0);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (status_of(q, id).conditions_done < 1 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const client::Reply r = q.cancel(id);
  ASSERT_EQ(r.status, RrsStatus::Ok) << r.text;
  EXPECT_EQ(r.jobs.front().state, JobState::Cancelled);
  const int done_at_cancel = r.jobs.front().conditions_done;
  const std::vector<JobInfo> after = wait_all(q, {next});  // the worker is free for the next one
  EXPECT_EQ(after.front().state, JobState::Done);
  const JobInfo cancelled = status_of(q, id);
  EXPECT_EQ(cancelled.state, JobState::Cancelled);
  EXPECT_EQ(cancelled.conditions_done, done_at_cancel);
  EXPECT_LT(cancelled.conditions_done, 16);
  EXPECT_EQ(server_->stop(), 0);
}

TEST_F(JobServerTest, JobWorkersStartNoConditionWhileInteractiveSessionsKeepTheServerBusy) {
  const std::string data = fresh_dir("yield");
  start(data, {"--threads", "1", "--job-workers", "1", "--job-yield-load", "0.5"});
  auto c = connect();
  // One session streaming as fast as it can keeps the one session worker busy (load 1); a stream that ends
  // is started again at once.
  const RobotModelPtr m = load_model_file(rds::test::source_dir() + "/models/puma560.json").value();
  const Program p = load_program(rds::test::source_dir() + "/models/programs/puma_corner.json", *m).value();
  client::Client::Open o;
  o.model_name = "puma560";
  o.options.planner = p.settings;
  auto [opened, session] = c->open(server_->id(), o);
  ASSERT_TRUE(session) << opened.text;
  std::atomic<bool> busy{true};
  std::thread streamer([&] {
    while (busy) {
      session->start_stream(p, RunSetup{}, 0);  // (busy while one runs)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    session->stop_stream();
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));  // the load is measured over a second
  JobQueue q(*c, server_->id(), "ann");
  const int64_t id = submit_ok(q, spec("[100, 90, 80]", "none"), "quick.json");
  std::this_thread::sleep_for(std::chrono::seconds(2));  // its runs take ~50 ms each when they may start
  const JobInfo held = status_of(q, id);
  busy = false;
  streamer.join();
  EXPECT_EQ(held.conditions_done, 0) << "a job worker ran while the sessions kept the server busy";
  const JobInfo j = wait_all(q, {id}, 30).front();
  EXPECT_EQ(j.state, JobState::Done) << j.error;
  EXPECT_EQ(j.conditions_done, 3);
  session.reset();
  EXPECT_EQ(server_->stop(), 0);
}

// rds-server's exit code and its stderr.
std::pair<int, std::string> run_server(const std::string& args) {
  const std::string cmd = rds::test::programs().server + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[512];
  while (p && fgets(buf, sizeof buf, p)) out += buf;
  const int st = p ? pclose(p) : -1;
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

TEST_F(JobServerTest, AMissingCorruptOrReadOnlyDataDirectoryIsRefusedAtStartUp) {
  const std::string domain = " --domain " + std::to_string(domain_.domain());
  auto [missing, missing_err] = run_server("--data /nonexistent/rds" + domain);
  EXPECT_EQ(missing, 1);
  EXPECT_NE(missing_err.find("rds-server: --data: /nonexistent/rds: the data directory does not exist"),
            std::string::npos)
      << missing_err;
  const std::string corrupt = fresh_dir("corrupt");
  std::ofstream(corrupt + "/jobs.sqlite") << std::string(8192, 'x');
  auto [bad, bad_err] = run_server("--data " + corrupt + domain);
  EXPECT_EQ(bad, 1);
  EXPECT_NE(bad_err.find("--data: " + corrupt + "/jobs.sqlite: "), std::string::npos) << bad_err;
  EXPECT_NE(bad_err.find("not a database"), std::string::npos) << bad_err;
  if (!TmpfsMount::allowed())
    GTEST_SKIP() << "the read-only case needs root to mount a read-only tmpfs (CI is root)";
  const std::string ro = fresh_dir("readonly");
  std::pair<int, std::string> refused;
  {
    const TmpfsMount mounted(ro, "1m", true);
    ASSERT_TRUE(mounted.mounted()) << mounted.error();
    refused = run_server("--data " + ro + domain);
  }
  auto [read_only, ro_err] = refused;
  EXPECT_EQ(read_only, 1);
  EXPECT_NE(ro_err.find("--data: " + ro + ": the data directory is not writable"), std::string::npos)
      << ro_err;
}

TEST_F(JobServerTest, ADiskThatFillsMidRunFailsTheJobWithItsReasonAndLeavesTheStoreConsistent) {
  if (!TmpfsMount::allowed()) GTEST_SKIP() << "needs root to mount a size-limited tmpfs (CI runs as root)";
  const std::string data = fresh_dir("full");
  const TmpfsMount full(data, "1536k");
  ASSERT_TRUE(full.mounted()) << full.error();
  start(data, {"--job-workers", "1"});
  auto c = connect();
  JobQueue q(*c, server_->id(), "ann");
  // Each run stores ~0.7 MB (its plot, trace and program): the disk fills within a few.
  const client::Reply r = q.submit(spec("[100, 90, 80, 70, 60, 50, 40, 30, 20, 10]"), "big.json");
  ASSERT_EQ(r.status, RrsStatus::Ok) << r.text;
  const JobInfo j = wait_all(q, {r.jobs.front().id}).front();
  EXPECT_EQ(j.state, JobState::Failed);
  EXPECT_NE(j.error.find(data + "/jobs.sqlite: put_result: database or disk is full"), std::string::npos)
      << j.error;
  EXPECT_LT(j.conditions_done, 10);
  // The server goes on answering.
  EXPECT_EQ(q.list().status, RrsStatus::Ok);
  EXPECT_EQ(server_->stop(), 0);
  // What the store says is what it holds.
  auto store = open_store(data);
  ASSERT_TRUE(store);
  const JobInfo stored = **store->get(j.id);
  const auto results = *store->results(j.id);
  EXPECT_EQ(std::count_if(results.begin(), results.end(), [](const std::string& s) { return !s.empty(); }),
            stored.conditions_done);
  EXPECT_EQ(store->files(j.id)->size(), static_cast<size_t>(2 * stored.conditions_done));
  EXPECT_EQ(stored.state, JobState::Failed);
}

}  // namespace
}  // namespace rds::test
