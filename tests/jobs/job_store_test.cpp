// The job store on real SQLite files: priority order, leases that expire and requeue (a fake clock, no
// sleeping), results stored once with their progress, owners, concurrent claims over two connections, and the
// errors of a missing, corrupt, newer or read-only data directory.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "jobs/job_store.hpp"
#include "tests/fixtures/temp_dir.hpp"
#include "tests/fixtures/tmpfs.hpp"

namespace rds::jobs {
namespace {

std::string fresh_dir(const std::string& name) {
  return test::fresh_dir("store_" + name);
}

struct Fixture {
  double now = 1000;
  std::unique_ptr<JobStore> store;
  explicit Fixture(const std::string& dir, int max_attempts = 3) {
    StoreOptions o;
    o.max_attempts = max_attempts;
    o.clock = [this] { return now; };
    auto s = open_sqlite_store(dir, o);
    EXPECT_TRUE(s.ok()) << s.error();
    store = std::move(s).value();
  }
};

TEST(JobStore, ClaimsByPriorityThenAgeAndStoresEachResultOnceWithItsProgress) {
  Fixture f(fresh_dir("order"));
  JobStore& s = *f.store;
  const int64_t a = *s.submit("ann", "a", "{spec a}", 0, 3);
  const int64_t b = *s.submit("bob", "b", "{spec b}", 5, 2);
  const int64_t c = *s.submit("ann", "c", "{spec c}", 0, 1);
  auto first = s.claim("w1", 30);
  ASSERT_TRUE(first.ok() && first->has_value()) << (first.ok() ? "" : first.error());
  EXPECT_EQ((*first)->job.id, b);  // the higher priority
  EXPECT_EQ((*first)->spec, "{spec b}");
  EXPECT_EQ((*first)->job.state, JobState::Running);
  EXPECT_EQ((*first)->job.attempts, 1);
  EXPECT_EQ((*first)->job.started, 1000);
  EXPECT_EQ((**s.claim("w2", 30)).job.id, a);  // then the older of the equal ones
  EXPECT_TRUE(*s.put_result(b, "w1", 1, "r1"));
  EXPECT_FALSE(*s.put_result(b, "w1", 1, "again"));  // stored once
  EXPECT_FALSE(*s.put_result(b, "w2", 0, "not its lease"));
  EXPECT_FALSE(*s.put_result(b, "w1", 2, "out of range"));
  EXPECT_TRUE(*s.put_result(b, "w1", 0, "r0"));
  EXPECT_EQ((**s.get(b)).conditions_done, 2);
  EXPECT_EQ(*s.results(b), (std::vector<std::string>{"r0", "r1"}));
  f.now = 1010;
  EXPECT_TRUE(*s.finish(b, "w1", ""));
  const JobInfo done = **s.get(b);
  EXPECT_EQ(done.state, JobState::Done);
  EXPECT_EQ(done.finished, 1010);
  EXPECT_FALSE(*s.finish(b, "w1", ""));  // over
  EXPECT_EQ((*s.list("ann")).size(), 2u);
  EXPECT_EQ((*s.list()).size(), 3u);
  EXPECT_EQ((**s.claim("w1", 30)).job.id, c);
  EXPECT_FALSE(s.claim("w1", 30)->has_value());  // empty queue
  // Released (its server stops): queued again, the attempt not counted, then claimed anew.
  EXPECT_FALSE(*s.release(c, "w2"));
  EXPECT_TRUE(*s.release(c, "w1"));
  EXPECT_EQ((**s.get(c)).state, JobState::Queued);
  EXPECT_EQ((**s.get(c)).attempts, 0);
  EXPECT_EQ((**s.claim("w3", 30)).job.attempts, 1);
}

TEST(JobStore, AnExpiredLeaseRequeuesTheJobWhichResumesWithItsResultsAndFailsAfterItsAttempts) {
  Fixture f(fresh_dir("lease"), 2);
  JobStore& s = *f.store;
  const int64_t id = *s.submit("ann", "j", "{}", 0, 3);
  ASSERT_EQ((**s.claim("w1", 10)).job.id, id);
  EXPECT_TRUE(*s.put_result(id, "w1", 0, "r0"));
  f.now += 5;
  EXPECT_TRUE(*s.renew(id, "w1", 10));  // now held until +15
  f.now += 16;  // w1 stalled past its lease, and no claim took the job back meanwhile: still w1's
  EXPECT_TRUE(*s.renew(id, "w1", 10));  // held until +10 from now
  f.now += 11;                          // then w1 died
  auto again = s.claim("w2", 10);       // the claim requeues the expired job and takes it
  ASSERT_TRUE(again->has_value());
  EXPECT_EQ((*again)->job.id, id);
  EXPECT_EQ((*again)->job.attempts, 2);
  EXPECT_EQ((*again)->job.conditions_done, 1);       // resumes after condition 0
  EXPECT_FALSE(*s.renew(id, "w1", 10));              // w1 no longer holds it ...
  EXPECT_FALSE(*s.put_result(id, "w1", 1, "late"));  // ... nor stores anything
  EXPECT_EQ((*s.results(id))[0], "r0");
  f.now += 11;  // w2 dies too: out of attempts
  EXPECT_FALSE(s.claim("w3", 10)->has_value());
  const JobInfo failed = **s.get(id);
  EXPECT_EQ(failed.state, JobState::Failed);
  EXPECT_NE(failed.error.find("lease expired 2 times"), std::string::npos) << failed.error;
  EXPECT_EQ(failed.conditions_done, 1);
}

TEST(JobStore, OnlyTheOwnerCancelsOrRemovesAndACancelledJobTakesNoMoreResults) {
  Fixture f(fresh_dir("owner"));
  JobStore& s = *f.store;
  const int64_t id = *s.submit("ann", "j", "{}", 0, 2);
  ASSERT_TRUE(s.claim("w1", 30)->has_value());
  EXPECT_FALSE(*s.cancel(id, "bob"));
  EXPECT_FALSE(*s.remove(id, "ann"));  // running: not yet
  EXPECT_TRUE(*s.cancel(id, "ann"));
  EXPECT_FALSE(*s.put_result(id, "w1", 0, "r"));
  EXPECT_FALSE(*s.renew(id, "w1", 30));
  EXPECT_FALSE(*s.finish(id, "w1", ""));
  EXPECT_EQ((**s.get(id)).state, JobState::Cancelled);
  EXPECT_FALSE(*s.remove(id, "bob"));
  EXPECT_TRUE(*s.remove(id, "ann"));
  EXPECT_FALSE(s.get(id)->has_value());
}

TEST(JobStore, FilesComeWithTheirConditionOrTheFinishAndAreReadInChunksAndRemovedWithTheJob) {
  Fixture f(fresh_dir("files"));
  JobStore& s = *f.store;
  const int64_t id = *s.submit("ann", "j", "{}", 0, 2);
  ASSERT_TRUE(s.claim("w1", 30)->has_value());
  std::string trace(100000, '\0');  // binary-safe: every byte value, NULs included
  for (size_t k = 0; k < trace.size(); ++k) trace[k] = static_cast<char>(k * 7919 % 256);
  EXPECT_TRUE(*s.put_result(id, "w1", 1, "r1", {{"traces/1.csv", trace}}));
  // A condition refused (stored before) stores none of its files either.
  EXPECT_FALSE(*s.put_result(id, "w1", 1, "again", {{"traces/other.csv", "x"}}));
  EXPECT_TRUE(*s.put_result(id, "w1", 0, "r0", {{"traces/0.csv", "t0"}}));
  EXPECT_TRUE(*s.finish(id, "w1", "", {{"results.json", "{}"}, {"report.html", "<html>"}}));
  const auto listed = *s.files(id);
  ASSERT_EQ(listed.size(), 4u);
  EXPECT_EQ(listed[0].name, "report.html");
  EXPECT_EQ(listed[0].condition, -1);
  EXPECT_EQ(listed[3].name, "traces/1.csv");
  EXPECT_EQ(listed[3].size, 100000);
  EXPECT_EQ(listed[3].condition, 1);
  std::string back;
  for (int64_t at = 0; at < 100000; at += 30000) {
    auto c = s.read_file(id, "traces/1.csv", at, 30000);
    ASSERT_TRUE(c.ok() && c->has_value());
    EXPECT_EQ((*c)->total, 100000);
    back += (*c)->data;
  }
  EXPECT_EQ(back, trace);                                               // 30000 × 3 + the last 10000
  EXPECT_EQ((**s.read_file(id, "traces/1.csv", 200000, 10)).data, "");  // past the end: nothing
  EXPECT_FALSE(s.read_file(id, "traces/other.csv", 0, 10)->has_value());
  EXPECT_TRUE(*s.remove(id, "ann"));
  EXPECT_TRUE(s.files(id)->empty());
}

TEST(JobStore, AVersion1StoreIsMigratedWithItsJobsAndResultsKept) {
  const std::string dir = fresh_dir("migrate");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir + "/jobs.sqlite").c_str(), &db), SQLITE_OK);
  // Version 1 as the first store wrote it (57040ef): no files table.
  const char* v1 = R"SQL(
PRAGMA journal_mode = WAL;
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE jobs (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  owner TEXT NOT NULL, name TEXT NOT NULL, spec TEXT NOT NULL, priority INTEGER NOT NULL,
  state TEXT NOT NULL, submitted REAL NOT NULL, started REAL NOT NULL DEFAULT 0, finished REAL NOT NULL DEFAULT 0,
  attempts INTEGER NOT NULL DEFAULT 0, conditions_total INTEGER NOT NULL, conditions_done INTEGER NOT NULL DEFAULT 0,
  error TEXT NOT NULL DEFAULT '', lease_worker TEXT NOT NULL DEFAULT '', lease_expires REAL NOT NULL DEFAULT 0);
CREATE INDEX jobs_queue ON jobs (state, priority, id);
CREATE TABLE results (
  job INTEGER NOT NULL REFERENCES jobs (id) ON DELETE CASCADE, condition INTEGER NOT NULL, result TEXT NOT NULL,
  PRIMARY KEY (job, condition));
INSERT INTO meta VALUES ('schema_version', '1');
INSERT INTO jobs (owner, name, spec, priority, state, submitted, conditions_total, conditions_done)
  VALUES ('ann', 'old', '{spec}', 0, 'running', 5, 2, 1);
INSERT INTO results VALUES (1, 0, 'r0');
)SQL";
  ASSERT_EQ(sqlite3_exec(db, v1, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);
  Fixture f(dir);
  JobStore& s = *f.store;
  const JobInfo old = **s.get(1);
  EXPECT_EQ(old.name, "old");
  EXPECT_EQ(old.conditions_done, 1);
  EXPECT_EQ(*s.results(1), (std::vector<std::string>{"r0", ""}));
  // Its lease (0) has expired: claimed again, it resumes and stores files (the new table).
  const auto c = *s.claim("w1", 30);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->job.id, 1);
  EXPECT_TRUE(*s.put_result(1, "w1", 1, "r1", {{"traces/1.csv", "t"}}));
  EXPECT_EQ(s.files(1)->size(), 1u);
  ASSERT_EQ(sqlite3_open((dir + "/jobs.sqlite").c_str(), &db), SQLITE_OK);
  sqlite3_stmt* q = nullptr;
  sqlite3_prepare_v2(db, "SELECT value FROM meta WHERE key = 'schema_version'", -1, &q, nullptr);
  ASSERT_EQ(sqlite3_step(q), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(q, 0)), "2");
  sqlite3_finalize(q);
  sqlite3_close(db);
}

TEST(JobStore, TwoConnectionsClaimingAtOnceTakeEveryJobExactlyOnceAndItAllSurvivesAReopen) {
  const std::string dir = fresh_dir("concurrent");
  constexpr int kJobs = 300;
  {
    auto s = open_sqlite_store(dir);
    ASSERT_TRUE(s.ok()) << s.error();
    for (int k = 0; k < kJobs; ++k) ASSERT_TRUE((*s)->submit("ann", "j", "{}", k % 3, 1).ok());
  }
  std::vector<int64_t> taken[2];
  std::atomic<int> errors{0};
  auto worker = [&](int w) {
    auto s = open_sqlite_store(dir);  // its own connection, as another server's would be
    if (!s.ok()) return void(++errors);
    const std::string name = std::string("w").append(std::to_string(w));
    for (;;) {
      auto c = (*s)->claim(name, 60);
      if (!c.ok()) return void(++errors);
      if (!c->has_value()) return;
      const int64_t id = (*c)->job.id;
      if (!*(*s)->put_result(id, name, 0, "r") || !*(*s)->finish(id, name, "")) ++errors;
      taken[w].push_back(id);
    }
  };
  std::thread t0(worker, 0), t1(worker, 1);
  t0.join(), t1.join();
  EXPECT_EQ(errors.load(), 0);
  std::set<int64_t> all(taken[0].begin(), taken[0].end());
  all.insert(taken[1].begin(), taken[1].end());
  EXPECT_EQ(all.size(), static_cast<size_t>(kJobs));
  EXPECT_EQ(taken[0].size() + taken[1].size(), static_cast<size_t>(kJobs));  // none twice
  auto reopened = open_sqlite_store(dir);
  ASSERT_TRUE(reopened.ok());
  const auto jobs = (*reopened)->list();  // (kept: the loop must not run over a temporary's value)
  ASSERT_TRUE(jobs.ok());
  for (const JobInfo& j : *jobs) {
    EXPECT_EQ(j.state, JobState::Done);
    EXPECT_EQ(j.conditions_done, 1);
  }
}

TEST(JobStore, AMissingCorruptOrNewerStoreIsAClearErrorAtOpening) {
  auto missing = open_sqlite_store("/nonexistent/rds-data");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error(), "/nonexistent/rds-data: the data directory does not exist");
  const std::string corrupt = fresh_dir("corrupt");
  std::ofstream(corrupt + "/jobs.sqlite") << std::string(8192, 'x');
  auto c = open_sqlite_store(corrupt);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().find(corrupt + "/jobs.sqlite: "), std::string::npos) << c.error();
  EXPECT_NE(c.error().find("not a database"), std::string::npos) << c.error();
  const std::string newer = fresh_dir("newer");
  ASSERT_TRUE(open_sqlite_store(newer).ok());
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((newer + "/jobs.sqlite").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(
      sqlite3_exec(db, "UPDATE meta SET value = '7' WHERE key = 'schema_version'", nullptr, nullptr, nullptr),
      SQLITE_OK);
  sqlite3_close(db);
  auto n = open_sqlite_store(newer);
  ASSERT_FALSE(n.ok());
  EXPECT_NE(n.error().find("schema version 7 is newer than this RDS's 2"), std::string::npos) << n.error();
}

TEST(JobStore, AReadOnlyDataDirectoryIsAClearErrorAtOpening) {
  if (!test::TmpfsMount::allowed()) GTEST_SKIP() << "needs root to mount a read-only tmpfs (CI runs as root)";
  const std::string dir = fresh_dir("readonly");
  Expected<std::unique_ptr<JobStore>> s = Error{""};
  {
    const test::TmpfsMount ro(dir, "1m", true);
    ASSERT_TRUE(ro.mounted()) << ro.error();
    s = open_sqlite_store(dir);
  }
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error(), dir + ": the data directory is not writable");
}

TEST(JobStore, AFullDiskFailsTheWriteWithItsReasonAndLeavesTheStoreConsistent) {
  if (!test::TmpfsMount::allowed())
    GTEST_SKIP() << "needs root to mount a size-limited tmpfs (CI runs as root)";
  const std::string dir = fresh_dir("full");
  const test::TmpfsMount full(dir, "512k");
  ASSERT_TRUE(full.mounted()) << full.error();
  std::string failure;
  int stored = 0;
  {
    Fixture f(dir);
    JobStore& s = *f.store;
    const int64_t id = *s.submit("ann", "big", "{}", 0, 1000);
    ASSERT_TRUE(s.claim("w1", 3600)->has_value());
    const std::string result(32 * 1024, 'r');  // a condition's results.json, 32 KiB
    for (int k = 0; k < 1000 && failure.empty(); ++k) {
      auto put = s.put_result(id, "w1", k, result);
      if (!put.ok())
        failure = put.error();
      else if (*put)
        ++stored;
    }
    ASSERT_FALSE(failure.empty()) << "512 KiB held " << stored << " results of 32 KiB";
    EXPECT_NE(failure.find(dir + "/jobs.sqlite: put_result: "), std::string::npos) << failure;
    EXPECT_NE(failure.find("full"), std::string::npos) << failure;
    // What was stored is counted, what was not is not: the job still answers, consistent.
    auto job = s.get(id);
    ASSERT_TRUE(job.ok()) << job.error();
    EXPECT_EQ((*job)->conditions_done, stored);
    // The worker fails the job with the reason: a small update, which the full disk still takes.
    auto failed = s.finish(id, "w1", failure);
    ASSERT_TRUE(failed.ok()) << failed.error();
    EXPECT_TRUE(*failed);
    EXPECT_EQ((**s.get(id)).state, JobState::Failed);
    EXPECT_EQ((**s.get(id)).error, failure);
  }
  auto reopened = open_sqlite_store(dir);
  if (reopened.ok()) {  // it may not even open on a full disk (its WAL): then the error says so
    const auto results = (*reopened)->results(1);
    ASSERT_TRUE(results.ok()) << results.error();
    int non_empty = 0;
    for (const std::string& r : *results) non_empty += !r.empty();
    EXPECT_EQ(non_empty, stored);
  } else {
    EXPECT_NE(reopened.error().find(dir + "/jobs.sqlite: "), std::string::npos) << reopened.error();
  }
}

}  // namespace
}  // namespace rds::jobs
