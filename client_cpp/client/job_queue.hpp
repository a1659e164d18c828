#pragma once
// The job queue of one rds-server from C++ (docs/jobs.md): submit an ISO 9283 spec, follow its progress,
// cancel it, fetch its files (results.json, report.html, traces) in chunks, delete it. Jobs belong to the
// identity that submitted them: only it may cancel or delete them; anyone may read them.
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "client_cpp/client/client.hpp"

namespace rds::client {

// $RDS_IDENTITY, else "<login name>@<host>" (docs/jobs.md "Owners": not authenticated before DDS Security).
std::string default_identity();

class JobWatch;

class JobQueue {
 public:
  JobQueue(Client& client, std::string server, std::string identity)
      : client_(client), server_(std::move(server)), identity_(std::move(identity)) {}
  const std::string& server() const { return server_; }

  // The spec's text, self-contained (iso::self_contained_spec); `name` names it in its errors. The reply's
  // .jobs[0] is the queued job, or .text the spec's "<name>: <pointer>: <what>".
  Reply submit(const std::string& spec_json, const std::string& name, int priority = 0);
  Reply list(bool all_owners = false);  // .jobs, oldest first
  Reply status(int64_t job);            // .jobs[0]
  Reply cancel(int64_t job);            // .jobs[0]: cancelled
  Reply remove(int64_t job);            // an ended job and its files
  Reply files(int64_t job);             // .files
  // A whole file, in chunks of JOB_CHUNK_MAX with up to 4 in flight; `progress(bytes, total)` after each.
  // A failed call: its Reply (status and text) as the error.
  Expected<std::string> read(int64_t job, const std::string& file,
                             const std::function<void(int64_t, int64_t)>& progress = {});
  // The progress samples of this server's jobs from now on.
  std::unique_ptr<JobWatch> watch();

 private:
  Call make(int32_t service, int64_t job = 0) const;
  Client& client_;
  std::string server_, identity_;
};

// A reader of the job topic, filtered to one server.
class JobWatch {
 public:
  ~JobWatch();
  // The next sample within timeout_s (a job's state or progress changed), or nullopt.
  std::optional<jobs::JobInfo> next(double timeout_s);
  bool wait_matched(double timeout_s);

 private:
  friend class JobQueue;
  JobWatch() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rds::client
