// The server's job queue (docs/jobs.md): the store in --data, the job workers running ISO 9283 specs in this
// process, the job services (checked here: a bad spec never enters the queue) and the progress topic.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>

#include "idl/wire_convert.hpp"
#include "server/hosted.hpp"
#include "server/server.hpp"
#include "sim/core/input_text.hpp"

namespace rds::server {
namespace {

// A client's identity: what the jobs it submits belong to (docs/jobs.md "Owners").
std::string check_identity(const std::string& id) {
  if (id.empty()) return "identity: empty (the client must say who it is)";
  for (const char ch : id)
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) return "identity: a control character";
  return {};
}

std::string job_text(int64_t id) {
  return "job " + std::to_string(id);
}

}  // namespace

std::string Server::open_jobs() {
  if (config_.data_dir.empty()) return {};
  auto store = jobs::open_sqlite_store(config_.data_dir);
  if (!store) return "--data: " + store.error();
  store_ = std::move(store).value();
  if (config_.job_workers == 0) return {};
  jobs::RunnerOptions o;
  o.workers = config_.job_workers;
  // Unique per start: a restarted server's leases are not its predecessor's.
  o.worker_id = config_.server_id + "/" + std::to_string(getpid()) + "/" +
                std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
  o.models_dir = config_.models_dir;
  o.lease_s = config_.job_lease_s;
  o.may_start = [this] { return jobs_may_start(); };
  o.changed = [this](int64_t id) { publish_job(id); };
  o.log = [](const std::string& line) { spdlog::info("{}", line); };
  runner_ = std::make_unique<jobs::JobRunner>(*store_, std::move(o));
  return {};
}

// Interactive sessions first: while the session workers are busier than --job-yield-load over the last
// second, a job worker starts no new condition (the one it runs goes on, at nice 10).
bool Server::jobs_may_start() const {
  return !stopping_ && load_ <= config_.job_yield_load;
}

void Server::publish_job(int64_t id) {
  if (!store_) return;
  auto job = store_->get(id);
  if (!job || !*job) return;
  rds_wire_JobStatus w{};
  wire::to_wire(**job, config_.server_id, w);
  if (Outlet* o = outlet_of((*job)->owner)) dds_write(o->job.get(), &w);
}

void Server::job_call(const wire::Call& c, wire::Reply& r) {
  const char* service = wire::service_name(c.service);
  auto refuse = [&](RrsStatus status, const std::string& text) {
    r.status = status;
    r.text = std::string(service) + ": " + text;
  };
  if (!store_)
    return refuse(RrsStatus::NoJobQueue,
                  "server " + config_.server_id + " has no job queue (start it with --data DIR)");
  if (const std::string bad = check_identity(c.identity); !bad.empty())
    return refuse(RrsStatus::InvalidArgument, bad);
  auto store_failed = [&](const std::string& error) { refuse(RrsStatus::StoreFailed, error); };
  // The job asked for, and whether the caller owns it (with security every job service is its owner's: no
  // identity reads another's results).
  auto find = [&](bool must_own) -> std::optional<jobs::JobInfo> {
    must_own |= security_.has_value();
    auto job = store_->get(c.job);
    if (!job) return store_failed(job.error()), std::nullopt;
    if (!*job)
      return refuse(RrsStatus::UnknownJob, "no " + job_text(c.job) + " on server " + config_.server_id),
             std::nullopt;
    if (must_own && (*job)->owner != c.identity)
      return refuse(RrsStatus::NotOwner, job_text(c.job) + " belongs to " + (*job)->owner), std::nullopt;
    return **job;
  };
  switch (c.service) {
    case rds_wire_JOB_SUBMIT: {
      if (c.spec_json.size() > static_cast<size_t>(rds_wire_JOB_SPEC_MAX))
        return refuse(RrsStatus::InvalidArgument, "the spec is larger than 4 MiB");
      if (c.priority < -1000 || c.priority > 1000)
        return refuse(RrsStatus::InvalidArgument, "priority: must be in [-1000, 1000]");
      const std::string name = c.job_name.empty() ? "spec" : c.job_name;
      auto checked = jobs::check_spec(c.spec_json, name, config_.models_dir);
      if (!checked) return refuse(RrsStatus::InvalidArgument, checked.error());
      auto id = store_->submit(c.identity, name, c.spec_json, c.priority, checked->conditions());
      if (!id) return store_failed(id.error());
      spdlog::info("{} submitted by {}: {} ({} conditions, priority {})", job_text(*id), c.identity, name,
                   checked->conditions(), c.priority);
      if (runner_) runner_->wake();
      publish_job(*id);
      if (auto job = store_->get(*id); job && *job) r.jobs.push_back(**job);
      return;
    }
    case rds_wire_JOB_LIST: {
      // (With security an identity sees its own jobs only, as its own sessions.)
      auto all = store_->list(c.all_owners && !security_ ? "" : c.identity);
      if (!all) return store_failed(all.error());
      const size_t keep = std::min<size_t>(all->size(), 1000);  // the newest (the wire's bound)
      r.jobs.assign(all->end() - static_cast<std::ptrdiff_t>(keep), all->end());
      return;
    }
    case rds_wire_JOB_STATUS:
      if (auto job = find(false)) r.jobs.push_back(*job);
      return;
    case rds_wire_JOB_CANCEL: {
      auto job = find(true);
      if (!job) return;
      auto cancelled = store_->cancel(c.job, c.identity);
      if (!cancelled) return store_failed(cancelled.error());
      if (!*cancelled)
        return refuse(RrsStatus::WrongState,
                      job_text(c.job) + " is " + std::string(to_string(job->state)) + ": nothing to cancel");
      if (runner_) runner_->cancelled(c.job);  // its runs stop at their next IPO step
      spdlog::info("{} cancelled by {}", job_text(c.job), c.identity);
      publish_job(c.job);
      if (auto now = store_->get(c.job); now && *now) r.jobs.push_back(**now);
      return;
    }
    case rds_wire_JOB_DELETE: {
      auto job = find(true);
      if (!job) return;
      if (job->state == jobs::JobState::Queued || job->state == jobs::JobState::Running)
        return refuse(RrsStatus::WrongState,
                      job_text(c.job) + " is " + std::string(to_string(job->state)) + ": cancel it first");
      auto removed = store_->remove(c.job, c.identity);
      if (!removed) return store_failed(removed.error());
      rds_wire_JobStatus w{};
      wire::to_wire(*job, config_.server_id, w);
      // Disposed and unregistered: the writer keeps no instance of a deleted job.
      if (Outlet* o = outlet_of(job->owner)) dds_unregister_instance(o->job.get(), &w);
      spdlog::info("{} deleted by {}", job_text(c.job), c.identity);
      return;
    }
    case rds_wire_JOB_FILES: {
      if (!find(false)) return;
      auto files = store_->files(c.job);
      if (!files) return store_failed(files.error());
      r.files = std::move(files).value();
      return;
    }
    case rds_wire_JOB_READ: {
      if (c.offset < 0) return refuse(RrsStatus::InvalidArgument, "offset: must be ≥ 0");
      if (c.length < 1 || c.length > rds_wire_JOB_CHUNK_MAX)
        return refuse(RrsStatus::InvalidArgument, "length: must be in [1, 262144] bytes");
      if (!find(false)) return;
      auto chunk = store_->read_file(c.job, c.file, c.offset, c.length);
      if (!chunk) return store_failed(chunk.error());
      if (!*chunk)
        return refuse(RrsStatus::UnknownJob,
                      job_text(c.job) + " has no file " + quoted_value(c.file) + " (JOB_FILES lists them)");
      r.chunk = std::move(**chunk);
      r.chunk_offset = c.offset;
      return;
    }
    default:
      return refuse(RrsStatus::BadRequest, "not a job service");
  }
}

}  // namespace rds::server
