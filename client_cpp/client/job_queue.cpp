#include "client_cpp/client/job_queue.hpp"

#include <pwd.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <deque>
#include <thread>

#include "idl/endpoints.hpp"

namespace rds::client {
namespace {

// Job samples are filtered where they arrive, to the server watched.
bool own_server(const void* sample, void* arg) {
  return std::strcmp(static_cast<const rds_wire_JobStatus*>(sample)->server_id,
                     static_cast<const std::string*>(arg)->c_str()) == 0;
}

std::string failure(const Reply& r) {
  return std::string(to_string(r.status)) + ": " + r.text;
}

}  // namespace

std::string default_identity() {
  if (const char* id = std::getenv("RDS_IDENTITY"); id && *id) return id;
  std::string user = std::to_string(getuid());
  passwd entry{}, *found = nullptr;
  char buffer[1024];
  if (getpwuid_r(getuid(), &entry, buffer, sizeof buffer, &found) == 0 && found) user = entry.pw_name;
  char host[64] = "localhost";
  gethostname(host, sizeof host - 1);
  return user + "@" + host;
}

Call JobQueue::make(int32_t service, int64_t job) const {
  Call c;
  c.service = service;
  c.identity = identity_;
  c.job = job;
  return c;
}

Reply JobQueue::submit(const std::string& spec_json, const std::string& name, int priority) {
  Call c = make(rds_wire_JOB_SUBMIT);
  c.spec_json = spec_json;
  c.job_name = name;
  c.priority = priority;
  return client_.call(server_, std::move(c), std::max(client_.default_timeout(), 30.0));
}

Reply JobQueue::list(bool all_owners) {
  Call c = make(rds_wire_JOB_LIST);
  c.all_owners = all_owners;
  return client_.call(server_, std::move(c));
}

Reply JobQueue::status(int64_t job) {
  return client_.call(server_, make(rds_wire_JOB_STATUS, job));
}

Reply JobQueue::cancel(int64_t job) {
  return client_.call(server_, make(rds_wire_JOB_CANCEL, job));
}

Reply JobQueue::remove(int64_t job) {
  return client_.call(server_, make(rds_wire_JOB_DELETE, job));
}

Reply JobQueue::files(int64_t job) {
  return client_.call(server_, make(rds_wire_JOB_FILES, job));
}

Expected<std::string> JobQueue::read(int64_t job, const std::string& file,
                                     const std::function<void(int64_t, int64_t)>& progress) {
  constexpr int64_t kChunk = rds_wire_JOB_CHUNK_MAX;
  constexpr size_t kInFlight = 4;
  auto ask = [&](int64_t offset) {
    Call c = make(rds_wire_JOB_READ, job);
    c.file = file;
    c.offset = offset;
    c.length = static_cast<int32_t>(kChunk);
    return client_.call_async(server_, std::move(c));
  };
  const Reply first = ask(0).get();
  if (first.status != RrsStatus::Ok) return Error{failure(first)};
  const int64_t total = first.chunk.total;
  std::string data = first.chunk.data;
  data.reserve(static_cast<size_t>(total));
  if (progress) progress(static_cast<int64_t>(data.size()), total);
  std::deque<std::future<Reply>> in_flight;
  int64_t next = kChunk;
  while (static_cast<int64_t>(data.size()) < total) {
    while (in_flight.size() < kInFlight && next < total) in_flight.push_back(ask(next)), next += kChunk;
    if (in_flight.empty()) break;
    if (in_flight.front().wait_for(std::chrono::duration<double>(client_.default_timeout())) !=
        std::future_status::ready)
      return Error{"JOB_READ " + file + ": no reply within " + std::to_string(client_.default_timeout()) +
                   " s"};
    const Reply r = in_flight.front().get();
    in_flight.pop_front();
    if (r.status != RrsStatus::Ok) return Error{failure(r)};
    if (r.chunk_offset != static_cast<int64_t>(data.size()) || r.chunk.total != total)
      return Error{"JOB_READ " + file + ": the file changed while it was read"};
    data += r.chunk.data;
    if (progress) progress(static_cast<int64_t>(data.size()), total);
    if (r.chunk.data.empty()) break;
  }
  if (static_cast<int64_t>(data.size()) != total)
    return Error{"JOB_READ " + file + ": " + std::to_string(data.size()) + " of " + std::to_string(total) +
                 " bytes"};
  return data;
}

struct JobWatch::Impl {
  std::string server;
  dds::FilteredReader r;
};

JobWatch::~JobWatch() = default;

std::unique_ptr<JobWatch> JobQueue::watch() {
  std::unique_ptr<JobWatch> w(new JobWatch);
  w->impl_ = std::make_unique<JobWatch::Impl>();
  w->impl_->server = server_;
  w->impl_->r.open(client_.subscriber(), &rds_wire_JobStatus_desc, wire::kJobTopic, own_server,
                   &w->impl_->server, wire::job_qos().get());
  return w;
}

std::optional<jobs::JobInfo> JobWatch::next(double timeout_s) {
  std::optional<jobs::JobInfo> got;
  impl_->r.take_one<rds_wire_JobStatus>(timeout_s,
                                        [&](const rds_wire_JobStatus& w) { got = wire::from_wire(w); });
  return got;
}

bool JobWatch::wait_matched(double timeout_s) {
  return impl_->r.wait_matched(timeout_s);
}

}  // namespace rds::client
