// JobStore on SQLite: one file in WAL mode (readers do not block the writer), every change in one
// transaction. The claim is portable SQL: a conditional UPDATE ... WHERE state = 'queued' that only one
// claimer can win (a PostgreSQL store would SELECT ... FOR UPDATE SKIP LOCKED the candidate instead of BEGIN
// IMMEDIATE).
#include <sqlite3.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <filesystem>
#include <mutex>

#include "jobs/job_store.hpp"

namespace rds::jobs {
namespace {

// Version 1's tables (created on a new store), then one step per version after it: a store of version k is
// brought to kStoreSchemaVersion by steps k+1.., in the transaction that opens it.
constexpr const char* kSchemaV1 = R"SQL(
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
INSERT INTO meta (key, value) VALUES ('schema_version', '1');
)SQL";

constexpr std::array<const char*, kStoreSchemaVersion - 1> kMigrations = {
    // 2: a job's files (report, traces, programs), with the condition that brought them (-1: the job's own).
    R"SQL(
CREATE TABLE files (
  job INTEGER NOT NULL REFERENCES jobs (id) ON DELETE CASCADE, name TEXT NOT NULL,
  condition INTEGER NOT NULL, data BLOB NOT NULL, PRIMARY KEY (job, name));
)SQL",
};

// A prepared statement, bound by position; reset for reuse by its owner.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK) s_ = nullptr;
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  bool ok() const { return s_ != nullptr; }
  Stmt& bind(int i, int64_t v) { return sqlite3_bind_int64(s_, i, v), *this; }
  Stmt& bind(int i, double v) { return sqlite3_bind_double(s_, i, v), *this; }
  Stmt& bind(int i, const std::string& v) {
    return sqlite3_bind_text(s_, i, v.c_str(), -1, SQLITE_TRANSIENT), *this;
  }
  Stmt& blob(int i, const std::string& v) {
    return sqlite3_bind_blob64(s_, i, v.data(), v.size(), SQLITE_STATIC), *this;
  }
  int step() { return sqlite3_step(s_); }
  void reset() { sqlite3_reset(s_); }
  int64_t i64(int c) const { return sqlite3_column_int64(s_, c); }
  double real(int c) const { return sqlite3_column_double(s_, c); }
  std::string text(int c) const {
    const unsigned char* t = sqlite3_column_text(s_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  std::string bytes(int c) const {
    const void* b = sqlite3_column_blob(s_, c);
    return b ? std::string(static_cast<const char*>(b), static_cast<size_t>(sqlite3_column_bytes(s_, c)))
             : "";
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

constexpr const char* kJobColumns =
    "id, owner, name, priority, state, submitted, started, finished, attempts, conditions_done, "
    "conditions_total, "
    "error";

JobInfo read_job(const Stmt& s) {
  JobInfo j;
  j.id = s.i64(0), j.owner = s.text(1), j.name = s.text(2), j.priority = static_cast<int>(s.i64(3));
  j.state = value_in(kJobStateNames, s.text(4)).value_or(JobState::Failed);
  j.submitted = s.real(5), j.started = s.real(6), j.finished = s.real(7);
  j.attempts = static_cast<int>(s.i64(8));
  j.conditions_done = static_cast<int>(s.i64(9)), j.conditions_total = static_cast<int>(s.i64(10));
  j.error = s.text(11);
  return j;
}

class SqliteStore : public JobStore {
 public:
  SqliteStore(sqlite3* db, std::string file, StoreOptions o)
      : db_(db), file_(std::move(file)), o_(std::move(o)) {
    if (!o_.clock)
      o_.clock = [] {
        return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
      };
  }
  ~SqliteStore() override { sqlite3_close_v2(db_); }

  Expected<int64_t> submit(const std::string& owner, const std::string& name, const std::string& spec,
                           int priority, int conditions_total) override {
    const std::lock_guard lock(mutex_);
    Stmt s(db_,
           "INSERT INTO jobs (owner, name, spec, priority, state, submitted, conditions_total) "
           "VALUES (?, ?, ?, ?, 'queued', ?, ?)");
    if (!s.ok()) return fail("submit");
    s.bind(1, owner).bind(2, name).bind(3, spec).bind(4, int64_t{priority}).bind(5, o_.clock());
    s.bind(6, int64_t{conditions_total});
    if (s.step() != SQLITE_DONE) return fail("submit");
    return int64_t{sqlite3_last_insert_rowid(db_)};
  }

  Expected<std::optional<JobInfo>> get(int64_t id) override {
    const std::lock_guard lock(mutex_);
    Stmt s(db_, (std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ?").c_str());
    if (!s.ok()) return fail("get");
    s.bind(1, id);
    const int r = s.step();
    if (r == SQLITE_DONE) return std::optional<JobInfo>();
    if (r != SQLITE_ROW) return fail("get");
    return std::optional<JobInfo>(read_job(s));
  }

  Expected<std::vector<JobInfo>> list(const std::string& owner) override {
    const std::lock_guard lock(mutex_);
    Stmt s(
        db_,
        (std::string("SELECT ") + kJobColumns + " FROM jobs WHERE ? = '' OR owner = ? ORDER BY id").c_str());
    if (!s.ok()) return fail("list");
    s.bind(1, owner).bind(2, owner);
    std::vector<JobInfo> out;
    int r;
    while ((r = s.step()) == SQLITE_ROW) out.push_back(read_job(s));
    if (r != SQLITE_DONE) return fail("list");
    return out;
  }

  Expected<std::optional<Claim>> claim(const std::string& worker, double lease_s) override {
    const std::lock_guard lock(mutex_);
    const double now = o_.clock();
    if (!begin()) return fail("claim");
    Stmt expire_failed(db_,
                       "UPDATE jobs SET state = 'failed', finished = ?, lease_worker = '', "
                       "error = 'its lease expired ' || attempts || ' times (the worker died or stalled)' || "
                       "CASE WHEN error = '' THEN '' ELSE ': ' || error END "
                       "WHERE state = 'running' AND lease_expires < ? AND attempts >= ?");
    Stmt expire_requeue(db_,
                        "UPDATE jobs SET state = 'queued', lease_worker = '' "
                        "WHERE state = 'running' AND lease_expires < ? AND attempts < ?");
    Stmt pick(db_, "SELECT id FROM jobs WHERE state = 'queued' ORDER BY priority DESC, id LIMIT 1");
    Stmt take(
        db_,
        "UPDATE jobs SET state = 'running', lease_worker = ?, lease_expires = ?, attempts = attempts + 1, "
        "started = CASE WHEN started = 0 THEN ? ELSE started END WHERE id = ? AND state = 'queued'");
    if (!expire_failed.ok() || !expire_requeue.ok() || !pick.ok() || !take.ok()) return rollback("claim");
    expire_failed.bind(1, now).bind(2, now).bind(3, int64_t{o_.max_attempts});
    expire_requeue.bind(1, now).bind(2, int64_t{o_.max_attempts});
    if (expire_failed.step() != SQLITE_DONE || expire_requeue.step() != SQLITE_DONE) return rollback("claim");
    const int r = pick.step();
    if (r == SQLITE_DONE) {
      if (!commit()) return fail("claim");
      return std::optional<Claim>();
    }
    if (r != SQLITE_ROW) return rollback("claim");
    const int64_t id = pick.i64(0);
    take.bind(1, worker).bind(2, now + lease_s).bind(3, now).bind(4, id);
    if (take.step() != SQLITE_DONE || sqlite3_changes(db_) != 1) return rollback("claim");
    Stmt spec(db_, "SELECT spec FROM jobs WHERE id = ?");
    if (!spec.ok() || spec.bind(1, id).step() != SQLITE_ROW) return rollback("claim");
    Claim c;
    c.spec = spec.text(0);
    if (!commit()) return fail("claim");
    auto job = get(id);
    if (!job || !*job) return fail("claim");
    c.job = **job;
    return std::optional<Claim>(c);
  }

  Expected<bool> renew(int64_t id, const std::string& worker, double lease_s) override {
    const std::lock_guard lock(mutex_);
    const double now = o_.clock();
    // Held means running under this worker's name: a lease that lapsed without a claim taking the job back
    // (a stall, not a death) is still this worker's; a claim that requeued it changed lease_worker.
    Stmt s(db_, "UPDATE jobs SET lease_expires = ? WHERE id = ? AND state = 'running' AND lease_worker = ?");
    if (!s.ok()) return fail("renew");
    s.bind(1, now + lease_s).bind(2, id).bind(3, worker);
    if (s.step() != SQLITE_DONE) return fail("renew");
    return sqlite3_changes(db_) == 1;
  }

  Expected<bool> put_result(int64_t id, const std::string& worker, int condition, const std::string& result,
                            const std::vector<File>& files) override {
    const std::lock_guard lock(mutex_);
    if (!begin()) return fail("put_result");
    Stmt held(db_,
              "UPDATE jobs SET conditions_done = conditions_done + 1 WHERE id = ? AND state = 'running' AND "
              "lease_worker = ? AND ? >= 0 AND ? < conditions_total AND NOT EXISTS "
              "(SELECT 1 FROM results WHERE job = ? AND condition = ?)");
    if (!held.ok()) return rollback("put_result");
    held.bind(1, id).bind(2, worker).bind(3, int64_t{condition}).bind(4, int64_t{condition});
    held.bind(5, id).bind(6, int64_t{condition});
    if (held.step() != SQLITE_DONE) return rollback("put_result");
    if (sqlite3_changes(db_) != 1) {  // not held, out of range or stored before: nothing changes
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      return false;
    }
    Stmt put(db_, "INSERT INTO results (job, condition, result) VALUES (?, ?, ?)");
    if (!put.ok() || put.bind(1, id).bind(2, int64_t{condition}).bind(3, result).step() != SQLITE_DONE)
      return rollback("put_result");
    if (!put_files(id, condition, files)) return rollback("put_result");
    if (!commit()) return rollback("put_result");
    return true;
  }

  Expected<std::vector<std::string>> results(int64_t id) override {
    const std::lock_guard lock(mutex_);
    auto job = get(id);
    if (!job) return Error{job.error()};
    if (!*job) return std::vector<std::string>();
    std::vector<std::string> out(static_cast<size_t>((*job)->conditions_total));
    Stmt s(db_, "SELECT condition, result FROM results WHERE job = ? ORDER BY condition");
    if (!s.ok()) return fail("results");
    s.bind(1, id);
    int r;
    while ((r = s.step()) == SQLITE_ROW) {
      const int64_t k = s.i64(0);
      if (k >= 0 && k < static_cast<int64_t>(out.size())) out[static_cast<size_t>(k)] = s.text(1);
    }
    if (r != SQLITE_DONE) return fail("results");
    return out;
  }

  Expected<bool> finish(int64_t id, const std::string& worker, const std::string& error,
                        const std::vector<File>& files) override {
    const std::lock_guard lock(mutex_);
    if (!begin()) return fail("finish");
    Stmt s(db_,
           "UPDATE jobs SET state = ?, finished = ?, error = ?, lease_worker = '' WHERE id = ? AND "
           "state = 'running' AND lease_worker = ?");
    if (!s.ok()) return rollback("finish");
    s.bind(1, std::string(error.empty() ? "done" : "failed")).bind(2, o_.clock()).bind(3, error).bind(4, id);
    s.bind(5, worker);
    if (s.step() != SQLITE_DONE) return rollback("finish");
    if (sqlite3_changes(db_) != 1) {
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      return false;
    }
    if (!put_files(id, -1, files)) return rollback("finish");
    if (!commit()) return rollback("finish");
    return true;
  }

  Expected<std::vector<FileInfo>> files(int64_t id) override {
    const std::lock_guard lock(mutex_);
    Stmt s(db_, "SELECT name, length(data), condition FROM files WHERE job = ? ORDER BY condition, name");
    if (!s.ok()) return fail("files");
    s.bind(1, id);
    std::vector<FileInfo> out;
    int r;
    while ((r = s.step()) == SQLITE_ROW) out.push_back({s.text(0), s.i64(1), static_cast<int>(s.i64(2))});
    if (r != SQLITE_DONE) return fail("files");
    return out;
  }

  Expected<std::optional<Chunk>> read_file(int64_t id, const std::string& name, int64_t offset,
                                           int64_t length) override {
    const std::lock_guard lock(mutex_);
    // substr counts from 1; on a BLOB it counts bytes.
    Stmt s(db_, "SELECT length(data), substr(data, ?, ?) FROM files WHERE job = ? AND name = ?");
    if (!s.ok()) return fail("read_file");
    s.bind(1, std::max<int64_t>(offset, 0) + 1)
        .bind(2, std::max<int64_t>(length, 0))
        .bind(3, id)
        .bind(4, name);
    const int r = s.step();
    if (r == SQLITE_DONE) return std::optional<Chunk>();
    if (r != SQLITE_ROW) return fail("read_file");
    return std::optional<Chunk>(Chunk{s.i64(0), s.bytes(1)});
  }

  Expected<bool> release(int64_t id, const std::string& worker) override {
    const std::lock_guard lock(mutex_);
    Stmt s(db_,
           "UPDATE jobs SET state = 'queued', lease_worker = '', attempts = max(attempts - 1, 0) "
           "WHERE id = ? AND state = 'running' AND lease_worker = ?");
    if (!s.ok()) return fail("release");
    s.bind(1, id).bind(2, worker);
    if (s.step() != SQLITE_DONE) return fail("release");
    return sqlite3_changes(db_) == 1;
  }

  Expected<bool> cancel(int64_t id, const std::string& owner) override {
    const std::lock_guard lock(mutex_);
    Stmt s(
        db_,
        "UPDATE jobs SET state = 'cancelled', finished = ?, lease_worker = '' WHERE id = ? AND owner = ? AND "
        "state IN ('queued', 'running')");
    if (!s.ok()) return fail("cancel");
    s.bind(1, o_.clock()).bind(2, id).bind(3, owner);
    if (s.step() != SQLITE_DONE) return fail("cancel");
    return sqlite3_changes(db_) == 1;
  }

  Expected<bool> remove(int64_t id, const std::string& owner) override {
    const std::lock_guard lock(mutex_);
    Stmt s(db_, "DELETE FROM jobs WHERE id = ? AND owner = ? AND state IN ('done', 'failed', 'cancelled')");
    if (!s.ok()) return fail("remove");
    s.bind(1, id).bind(2, owner);
    if (s.step() != SQLITE_DONE) return fail("remove");
    return sqlite3_changes(db_) == 1;
  }

 private:
  // Inside a transaction.
  bool put_files(int64_t id, int condition, const std::vector<File>& files) {
    if (files.empty()) return true;
    Stmt put(db_, "INSERT INTO files (job, name, condition, data) VALUES (?, ?, ?, ?)");
    if (!put.ok()) return false;
    for (const File& f : files) {
      put.bind(1, id).bind(2, f.name).bind(3, int64_t{condition}).blob(4, f.data);
      if (put.step() != SQLITE_DONE) return false;
      put.reset();
    }
    return true;
  }
  bool begin() { return sqlite3_exec(db_, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr) == SQLITE_OK; }
  bool commit() { return sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr) == SQLITE_OK; }
  Error fail(const char* what) const { return Error{file_ + ": " + what + ": " + sqlite3_errmsg(db_)}; }
  Error rollback(const char* what) {
    Error e = fail(what);
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    return e;
  }
  // One connection for every thread of the process (the server's workers and its API): a call is one
  // transaction, and two threads' transactions must not interleave on it.
  std::recursive_mutex mutex_;  // (claim and results call get)
  sqlite3* db_;
  std::string file_;
  StoreOptions o_;
};

// Runs `sql`; the error text, "" when it ran.
std::string exec(sqlite3* db, const char* sql) {
  char* msg = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &msg) == SQLITE_OK) return "";
  std::string why = msg ? msg : sqlite3_errmsg(db);
  sqlite3_free(msg);
  return why;
}

// The store's schema version; 0 for a new (empty) database.
Expected<int> schema_version(sqlite3* db) {
  Stmt tables(db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'");
  if (!tables.ok() || tables.step() != SQLITE_ROW) return Error{sqlite3_errmsg(db)};
  if (tables.i64(0) == 0) {
    Stmt any(db, "SELECT count(*) FROM sqlite_master");
    if (!any.ok() || any.step() != SQLITE_ROW) return Error{sqlite3_errmsg(db)};
    if (any.i64(0) > 0) return Error{"not an RDS job store (a database with other tables)"};
    return 0;
  }
  Stmt v(db, "SELECT value FROM meta WHERE key = 'schema_version'");
  if (!v.ok()) return Error{sqlite3_errmsg(db)};
  if (v.step() != SQLITE_ROW) return Error{"not an RDS job store (no schema version)"};
  const int version = std::atoi(v.text(0).c_str());
  if (version < 1) return Error{"schema version \"" + v.text(0) + "\" is not one"};
  return version;
}

}  // namespace

Expected<std::unique_ptr<JobStore>> open_sqlite_store(const std::string& dir, const StoreOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return Error{dir + ": the data directory does not exist"};
  if (access(dir.c_str(), W_OK) != 0) return Error{dir + ": the data directory is not writable"};
  const std::string file = (std::filesystem::path(dir) / "jobs.sqlite").string();
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string why = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close_v2(db);
    return Error{file + ": cannot open: " + why};
  }
  auto failed = [&](const std::string& what) {
    sqlite3_close_v2(db);  // (v2: closes once a statement still in scope is finalized)
    return Error{file + ": " + what};
  };
  sqlite3_busy_timeout(db, 5000);  // another process's transaction: wait for it, do not fail at once
  if (std::string why = exec(db, "PRAGMA journal_mode = WAL"); !why.empty()) return failed(why);
  if (std::string why = exec(db, "PRAGMA foreign_keys = ON; PRAGMA synchronous = NORMAL"); !why.empty())
    return failed(why);
  if (std::string why = exec(db, "BEGIN IMMEDIATE"); !why.empty()) return failed(why);
  auto version = schema_version(db);
  if (!version) return failed(version.error());
  if (*version > kStoreSchemaVersion)
    return failed("schema version " + std::to_string(*version) + " is newer than this RDS's " +
                  std::to_string(kStoreSchemaVersion) + " (written by a newer rds-server)");
  if (*version == 0)
    if (std::string why = exec(db, kSchemaV1); !why.empty()) return failed("creating the schema: " + why);
  for (int v = std::max(*version, 1) + 1; v <= kStoreSchemaVersion; ++v) {
    const std::string step = std::string(kMigrations[static_cast<size_t>(v - 2)]) +
                             "UPDATE meta SET value = '" + std::to_string(v) +
                             "' WHERE key = 'schema_version';";
    if (std::string why = exec(db, step.c_str()); !why.empty())
      return failed("migrating to schema version " + std::to_string(v) + ": " + why);
  }
  if (std::string why = exec(db, "COMMIT"); !why.empty()) return failed(why);
  return std::unique_ptr<JobStore>(std::make_unique<SqliteStore>(db, file, options));
}

}  // namespace rds::jobs
