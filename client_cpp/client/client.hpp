#pragma once
// librds_client: the virtual controllers of rds-server, from C++ (docs/wire.md). A Client is one DDS
// participant: it discovers servers from their announcements, opens sessions on a named or the least-loaded
// server, calls every service synchronously (with a timeout) or asynchronously (a future), and subscribes
// to a session's state stream. Every call gives a Reply: the server's status, code and text, or the client's
// own Timeout / ServerLost / NoServer.
#include <chrono>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "idl/calls.hpp"

namespace rds::client {

using wire::Call;
using wire::Reply;

struct ServerInfo {
  std::string id, version;
  std::vector<std::string> models;
  int sessions = 0, capacity = 0, threads = 0;
  double load = 0;  // busy fraction of its workers, [0, 1]
  std::string address_hints;
  long long pid = 0;
  uint64_t missed = 0;   // paced streaming steps late since its start
  int job_workers = -1;  // its job queue's workers; -1: no job queue
};

struct ClientOptions {
  int domain_id = 0;       // CYCLONEDDS_URI configures the rest
  double timeout_s = 5.0;  // a synchronous call's default timeout
  // DDS Security: the identity's file (docs/security.md); "": none. Cyclone 0.10 holds one identity per DDS
  // domain in a process: a second client of another identity on the same domain is refused.
  std::string secure;
};

// One sample of a session's state stream.
struct StateSample {
  uint64_t session = 0, step = 0;  // step: 1, 2, ... (a gap: samples this reader missed)
  StepOutput out;
  int32_t stream_status = 0;  // streaming: 0 running; the last sample: 1 done, < 0 how it failed
  double cycle_time_s = 0;
  std::string stopped;
};

class StateSubscription;
class RemoteSession;

class Client {
 public:
  static Expected<std::unique_ptr<Client>> connect(const ClientOptions& options = {});
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  // The servers announced and alive now; wait_for_server: until `id` ("auto": any) is, or the timeout.
  std::vector<ServerInfo> servers() const;
  std::optional<ServerInfo> wait_for_server(const std::string& id, double timeout_s);
  // "auto": the alive server with the most free capacity (then the lowest load); else `id` itself.
  std::optional<ServerInfo> pick_server(const std::string& id) const;

  // INITIALIZE on `server` ("auto": pick_server): by model name, or the model document (JSON) itself.
  struct Open {
    std::string model_name, model_json;
    SessionOptions options;
  };
  std::pair<Reply, std::unique_ptr<RemoteSession>> open(const std::string& server, const Open& open,
                                                        double timeout_s = -1);
  // LIST_SESSIONS of one server.
  Reply list_sessions(const std::string& server, double timeout_s = -1);

  // Any call: correlation fields are filled here. Synchronous: the reply within timeout_s (< 0: the
  // default), else Timeout (ServerLost when the server's liveliness was lost meanwhile).
  std::future<Reply> call_async(const std::string& server, Call call);
  Reply call(const std::string& server, Call call, double timeout_s = -1);

  // The state stream of `session` on `server` (a server's own id, not "auto": handles are per server).
  std::unique_ptr<StateSubscription> subscribe(const std::string& server, uint64_t session);
  const dds::Guid& id() const;
  double default_timeout() const;
  dds_entity_t participant() const;
  // Where readers of the server's topics go (the job queue's progress): with security the subscriber in
  // this client's partition, else the participant.
  dds_entity_t subscriber() const;

 private:
  struct Impl;
  explicit Client(std::unique_ptr<Impl> impl);
  std::future<Reply> start(const std::string& server, Call& call);  // sets call's correlation fields
  std::unique_ptr<Impl> impl_;
  friend class StateSubscription;
};

// A session's state stream (its own reader, filtered to the session).
class StateSubscription {
 public:
  ~StateSubscription();
  // The next sample within timeout_s, or nullopt.
  std::optional<StateSample> next(double timeout_s);
  // Until the server's state writer has matched this reader (samples written before are not seen).
  bool wait_matched(double timeout_s);

 private:
  friend class Client;
  StateSubscription() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A session on a server: the services of sim/session/session.hpp over the wire, each giving its Reply.
class RemoteSession {
 public:
  RemoteSession(Client& client, std::string server, uint64_t session, int axes)
      : client_(client), server_(std::move(server)), session_(session), axes_(axes) {}
  ~RemoteSession();  // TERMINATE unless terminated
  uint64_t id() const { return session_; }
  const std::string& server() const { return server_; }
  int axes() const { return axes_; }

  Reply set_initial_position(const VecX& q);
  Reply set_next_target(const MotionSpec& motion);  // SET_MOTION: a complete motion
  Reply set_next_target(int target_id, const Target& target);
  Reply select_motion_type(MotionType type);
  Reply select_planner(ProfileKind planner);
  Reply select_target_type(TargetType type, const Target& position = {});
  Reply set_value(int32_t service, double value);  // the one-number setters (SET_OVERRIDE_SPEED, ...)
  Reply set_joint_values(int32_t service, const VecX& values);  // SET_JOINT_SPEEDS / ACCELERATIONS / JERKS
  Reply select_flyby_mode(bool on);
  Reply set_flyby_criterion(const Approx& criterion);
  Reply select_point_accuracy(PointAccuracy accuracy);
  Reply get_next_step();  // .step
  std::future<Reply> get_next_step_async();
  Reply finish_program();
  Reply get_message();  // .message (nullopt: none queued)
  Reply set_payload(const Payload& payload);
  Reply get_rcs_data(const std::string& id, int first_next = 0);  // .parameter
  Reply modify_rcs_data(const std::string& id, const std::string& contents);
  Reply forward_kinematic(const VecX& q);                         // .pose, .status_bits, .turn_bits
  Reply inverse_kinematic(const Target& pose, const VecX& seed);  // .joints
  Reply robot_stamp();                                            // .stamp
  Reply start_stream(const Program& program, const RunSetup& setup, double pace);
  Reply stop_stream();
  Reply reset();
  Reply terminate();
  // Any service of this session (`call.session` is set here).
  Reply call(Call call, double timeout_s = -1);

 private:
  Call make(int32_t service) const;
  Client& client_;
  std::string server_;
  uint64_t session_;
  int axes_;
  bool terminated_ = false;
};

// The program runner's port onto a remote session (rds simulate --server).
class RemotePort : public SessionPort {
 public:
  explicit RemotePort(RemoteSession& s) : s_(s) {}
  RrsStatus set_payload(const Payload& p) override { return keep(s_.set_payload(p)); }
  RrsStatus select_point_accuracy(PointAccuracy a) override { return keep(s_.select_point_accuracy(a)); }
  RrsStatus set_initial_position(const VecX& q) override { return keep(s_.set_initial_position(q)); }
  RrsStatus set_next_target(const MotionSpec& m) override { return keep(s_.set_next_target(m)); }
  RrsStatus finish_program() override { return keep(s_.finish_program()); }
  RrsStatus get_next_step(StepOutput& out) override;
  std::optional<RcsMessage> get_message() override;
  std::string call_failure() const override { return failure_; }

 private:
  RrsStatus keep(const Reply& r);
  RemoteSession& s_;
  std::string failure_;
};

}  // namespace rds::client
