#pragma once
// rds-server: many virtual robot controllers (sessions) in one process, served over DDS (docs/server.md,
// docs/wire.md). One dispatcher thread waits on a waitset for requests (no work in Cyclone's listeners) and
// routes each to its session's strand on the worker pool; replies and state samples are written from the
// workers. A session that fails or throws is reported and left in its error state; nothing one client sends
// stops the others.
#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "idl/calls.hpp"
#include "idl/endpoints.hpp"
#include "jobs/job_runner.hpp"
#include "server/server_config.hpp"
#include "server/worker_pool.hpp"

namespace rds::server {

struct Hosted;
struct Outlet;

class Server {
 public:
  static Expected<std::unique_ptr<Server>> create(const ServerConfig& config);
  ~Server();
  // Serves until stop(); then stops accepting, answers what is queued with "server shutting down",
  // withdraws the announcement, terminates every session and returns.
  void run();
  void stop();  // from any thread (not from a signal handler)
  const std::string& id() const { return config_.server_id; }

 private:
  explicit Server(const ServerConfig& config);
  std::string open_dds();
  void dispatch(const rds_wire_Request& request, const dds_sample_info_t& info);
  void route(wire::Call call);
  void open_session(wire::Call call);
  void list_sessions(const wire::Call& call);
  void run_call(const std::shared_ptr<Hosted>& h, const wire::Call& call);
  void start_stream(const std::shared_ptr<Hosted>& h, const wire::Call& call, wire::Reply& reply);
  void stream_step(const std::shared_ptr<Hosted>& h);
  void publish(Hosted& h, const StepOutput& out, int32_t stream_status = 0, double cycle_time = 0,
               const std::string& stopped = {});
  // A paced step started this long after it was due (the worst of a load-log period is logged).
  void note_start_delay(Clock::duration delay);
  void close_session(const std::shared_ptr<Hosted>& h, const char* why);
  void forget_state(const Hosted& h);  // on the session's strand; gives its slot back
  uint32_t take_slot();                // with sessions_mutex_ held
  // Closes the client's sessions; idle: not those it is streaming (returns whether there are such).
  bool reclaim(const dds::Guid& client, bool idle);
  void periodic();
  void announce(bool withdraw = false);
  void send(const wire::Reply& reply);
  bool reader_matched(const dds::Guid& client, dds_entity_t reply_writer);
  wire::Reply reply_to(const wire::Call& call) const;
  Expected<RobotModelPtr> model_named(const std::string& name);
  std::vector<std::string> model_names() const;
  // The job queue (job_host.cpp): the store and the workers, the job services, the progress topic.
  std::string open_jobs();
  void job_call(const wire::Call& call, wire::Reply& reply);
  void publish_job(int64_t id);

  bool jobs_may_start() const;

  // The writers of replies, state streams and job progress, in one partition. Without security there is one,
  // in the default partition; with security one per client identity, in the partition its permissions grant
  // it alone: no client reads another's replies, robot states or jobs (docs/security.md).
  // The outlet of an identity ("": without security), made on first use; nullptr if DDS refused it.
  Expected<Outlet*> outlet(const std::string& identity);
  Outlet* default_outlet_ = nullptr;  // without security: the one outlet
  // The outlet answers to `identity` go through: the default one without security, else the identity's
  // (nullptr, logged, if DDS refused it). Sessions' state and jobs' progress by their owner.
  Outlet* outlet_of(const std::string& identity);
  Outlet* client_outlet(const dds::Guid& client);  // the outlet of the client's identity (its last request)
  // Who wrote a request: its writer's participant and, with security, the partition it writes in (the
  // authenticated identity). nullptr: a writer that has gone or that no identity may own.
  struct Sender {
    dds::Guid participant;
    std::string identity;
    bool refused = false;         // (with security) its writer is not in exactly one partition
    mutable bool warned = false;  // its requests in another's name were logged once
  };
  const Sender* sender_of(dds_instance_handle_t writer);
  // With security: the outlet of the sender's identity is its client's (made first if need be); false if DDS
  // refused it. admit_writers: so for every client whose request writer has newly matched, before its first
  // request, so that its reply reader matches the reply writer it will be answered by.
  bool admit(const Sender& s);
  void admit_writers();

  ServerConfig config_;
  std::optional<wire::Security> security_;
  std::unique_ptr<WorkerPool> pool_;
  dds::Entity domain_;  // (first made, last deleted)
  dds::Entity participant_, request_subscriber_, request_reader_, request_cond_, announce_writer_, waitset_,
      stop_guard_;
  wire::Topics topics_;
  std::mutex outlets_mutex_;
  std::map<std::string, std::unique_ptr<Outlet>> outlets_;  // by identity
  std::map<dds_instance_handle_t, Sender> senders_;         // by request writer; dispatcher thread only
  std::unique_ptr<jobs::JobStore> store_;                   // (before the runner: it outlives the workers)
  std::unique_ptr<jobs::JobRunner> runner_;                 // none without --data or with --job-workers 0
  std::shared_ptr<Strand> jobs_strand_ = std::make_shared<Strand>();  // the job services, in order
  std::atomic<bool> stopping_{false};
  std::mutex sessions_mutex_;
  std::unordered_map<uint64_t, std::shared_ptr<Hosted>> sessions_;
  uint64_t next_session_ = 1;
  // The state topic's instances (Hosted::slot): a slot is given back once its session's last sample is
  // written, so there are at most as many as sessions open at once plus those closing.
  std::vector<uint32_t> free_slots_;
  uint32_t next_slot_ = 0;
  std::map<dds::Guid, Clock::time_point> last_seen_;  // dispatcher thread only
  std::mutex matched_mutex_;
  std::set<dds::Guid> matched_;    // clients whose reply reader the reply writer has matched
  std::set<dds::Guid> unmatched_;  // clients a reply has already waited for (the wait is once per client)
  std::map<dds::Guid, Outlet*> client_outlets_;  // with security: each client's identity's outlet
  // Clients whose writer went away, since when (kept a minute; written on the dispatcher thread only, under
  // matched_mutex_; send() reads it from the workers).
  std::map<dds::Guid, Clock::time_point> left_;
  std::mutex models_mutex_;
  std::map<std::string, RobotModelPtr> models_;
  std::atomic<uint64_t> missed_total_{0};
  // The latest start of a paced step after its due time [ns], since the last load line / the last second.
  struct Worst {
    std::atomic<int64_t> ns{0};
    void note(int64_t v);
    double take_ms() { return 1e-6 * static_cast<double>(ns.exchange(0)); }
  } worst_start_load_, worst_start_second_;
  uint64_t late_reported_ = 0;  // missed_total_ at the last "steps late" warning (dispatcher thread)
  std::atomic<double> load_{0};
  Clock::time_point started_ = Clock::now(), last_periodic_, last_load_log_;
};

}  // namespace rds::server
