#pragma once
// The job queue's store (docs/jobs.md): batches of ISO 9283 runs as jobs with states,
// priority, owner, attempts and progress; a worker holds a running job by a lease it renews, and a job whose
// lease expires goes back to the queue (or fails after `max_attempts`). Each condition's result is stored in
// the same transaction that counts it done, so a restarted job resumes at the first condition not done and no
// result is stored twice. A small interface: SQLite (sqlite_store) is behind it here; a shared database can
// stand behind it later (the claim is a conditional UPDATE, portable SQL).
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/core/enum_names.hpp"
#include "sim/core/expected.hpp"

namespace rds::jobs {

enum class JobState { Queued, Running, Done, Failed, Cancelled };
inline constexpr std::array<EnumName<JobState>, 5> kJobStateNames = {{
    {JobState::Queued, "queued"},
    {JobState::Running, "running"},
    {JobState::Done, "done"},
    {JobState::Failed, "failed"},
    {JobState::Cancelled, "cancelled"},
}};
inline std::string_view to_string(JobState s) {
  return name_in(kJobStateNames, s);
}

struct JobInfo {
  int64_t id = 0;
  std::string owner, name;
  int priority = 0;  // higher runs first; equal: first submitted first
  JobState state = JobState::Queued;
  double submitted = 0, started = 0, finished = 0;  // [s] the store's clock (0: not yet)
  int attempts = 0;                                 // claims so far
  int conditions_done = 0, conditions_total = 0;
  std::string error;  // why it failed (or the last attempt's error)
};

// A named file of a job's results ("report.html", "traces/3_composite_....csv"): stored with a condition's
// result or when the job finishes, read back in chunks.
struct File {
  std::string name, data;
};
struct FileInfo {
  std::string name;
  int64_t size = 0;    // [bytes]
  int condition = -1;  // the condition it came with; -1: the job's own (results.json, report.html)
};
struct Chunk {
  int64_t total = 0;  // the file's size [bytes]
  std::string data;   // bytes [offset, offset + length) of it, fewer at its end
};

// A job a worker now holds.
struct Claim {
  JobInfo job;
  std::string spec;  // the spec text as submitted
};

class JobStore {
 public:
  virtual ~JobStore() = default;
  // A new queued job; the id.
  virtual Expected<int64_t> submit(const std::string& owner, const std::string& name, const std::string& spec,
                                   int priority, int conditions_total) = 0;
  virtual Expected<std::optional<JobInfo>> get(int64_t id) = 0;
  virtual Expected<std::vector<JobInfo>> list(const std::string& owner = "") = 0;  // "": every owner's
  // Requeues the jobs whose lease expired (failing those out of attempts), then gives `worker` the first
  // queued job by priority and age with a lease of lease_s; none when the queue is empty.
  virtual Expected<std::optional<Claim>> claim(const std::string& worker, double lease_s) = 0;
  // Extends the lease; false when the worker no longer holds it: a claim took it back after its lease
  // expired, or it was cancelled. (A lease that lapsed with nobody claiming meanwhile is still held: a stall,
  // not a death, and only a claim acts on an expiry.)
  virtual Expected<bool> renew(int64_t id, const std::string& worker, double lease_s) = 0;
  // Condition k's result and the job's progress, in one transaction, while `worker` holds the lease; a
  // condition stored before is refused (nothing is stored twice).
  // The condition's files are stored in the same transaction.
  virtual Expected<bool> put_result(int64_t id, const std::string& worker, int condition,
                                    const std::string& result, const std::vector<File>& files = {}) = 0;
  // The stored results by condition (empty strings for conditions not done).
  virtual Expected<std::vector<std::string>> results(int64_t id) = 0;
  // The worker is done with the job: done (error empty) or failed with the error; only with its lease. The
  // job's own files (its results.json and report) are stored in the same transaction.
  virtual Expected<bool> finish(int64_t id, const std::string& worker, const std::string& error,
                                const std::vector<File>& files = {}) = 0;
  // The job's files by name, and a chunk of one (none: nullopt).
  virtual Expected<std::vector<FileInfo>> files(int64_t id) = 0;
  virtual Expected<std::optional<Chunk>> read_file(int64_t id, const std::string& name, int64_t offset,
                                                   int64_t length) = 0;
  // The worker gives the job back to the queue unfinished (the server stops): its attempt is not counted.
  virtual Expected<bool> release(int64_t id, const std::string& worker) = 0;
  // Cancelled by its owner: a queued job at once, a running one stops at its next condition (put_result and
  // renew then fail). False when not the owner's or already over.
  virtual Expected<bool> cancel(int64_t id, const std::string& owner) = 0;
  // Removes an ended job and its results (its owner only).
  virtual Expected<bool> remove(int64_t id, const std::string& owner) = 0;
};

struct StoreOptions {
  int max_attempts = 3;           // claims before a job whose leases keep expiring fails
  std::function<double()> clock;  // [s]; empty: the system clock (tests give their own)
};

// The schema this RDS writes; an older store is migrated to it when opened (docs/jobs.md "Schema").
inline constexpr int kStoreSchemaVersion = 2;

// The SQLite store in `dir` (which must exist and be writable): dir/jobs.sqlite in WAL mode, its schema
// created, checked or migrated. An error names the file and what is wrong (missing directory, read-only, not
// a database, a newer schema).
Expected<std::unique_ptr<JobStore>> open_sqlite_store(const std::string& dir,
                                                      const StoreOptions& options = {});

}  // namespace rds::jobs
