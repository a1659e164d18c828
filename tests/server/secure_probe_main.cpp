// rds_secure_probe: a participant of one identity (or none) on a secured domain, for the DDS Security tests,
// each in a process of its own (Cyclone 0.10 holds one identity per domain in a process). It prints what it
// got on one line and exits 0, or 4 when DDS refused it (the reason on the line).
// Usage: rds_secure_probe DOMAIN CONFIG MODE ARGS...   (CONFIG: an identity's file, or - for none)
//   discover SERVER SECONDS   the client library: "found" once SERVER is usable, else "none" (exit 3)
//   state SECONDS             a reader of rds_state in the default partition and (where the permissions let
//                             it) in every partition: "state samples: N"
//   run SERVER                the client library: a PTP on demand on a kinematic Puma 560; every joint value
//                             the replies carried (q_cmd, q_act), as exact hex floats on one line
//   hijack SERVER HI LO SESSION
//                             requests in the name of client HI:LO (hex) to its SESSION, from this identity's
//                             own partition, then one in its own name: "replies to the copied id: N, to its
//                             own id: STATUS, sessions listed: M"
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "client_cpp/client/client.hpp"
#include "idl/endpoints.hpp"

namespace rds {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

int discover(int domain, const std::string& config, const std::string& server, double seconds) {
  auto c = client::Client::connect({domain, 5, config == "-" ? "" : config});
  if (!c) {
    std::printf("connect: %s\n", c.error().c_str());
    return 4;
  }
  const bool found = c.value()->wait_for_server(server, seconds).has_value();
  std::printf("%s\n", found ? "found" : "none");
  return found ? 0 : 3;
}

int run(int domain, const std::string& config, const std::string& server) {
  auto c = client::Client::connect({domain, 5, config == "-" ? "" : config});
  if (!c || !c.value()->wait_for_server(server, 20)) {
    std::printf("connect: %s\n", c ? "no server" : c.error().c_str());
    return 4;
  }
  client::Client::Open o;
  o.model_name = "puma560";
  o.options.dynamics = DynamicsBackend::None;
  auto [r, s] = c.value()->open(server, o);
  if (!s) {
    std::printf("INITIALIZE: %s\n", r.text.c_str());
    return 4;
  }
  const VecX q0 = (VecX(6) << 10, 50, -135, 15, 40, -15).finished() * kDegToRad;
  MotionSpec m;
  m.target.q = q0 + VecX::Constant(6, 0.4);
  if (s->set_initial_position(q0).status != RrsStatus::Ok || s->set_next_target(m).status != RrsStatus::Ok)
    return 4;
  for (int k = 0; k < 2000; ++k) {
    const client::Reply step = s->get_next_step();
    if (static_cast<int>(step.status) < 0) break;
    for (int j = 0; j < 6; ++j) std::printf("%a %a ", step.step.q_cmd[j], step.step.q_act[j]);
    if (step.status == RrsStatus::FinalStep) break;
  }
  std::printf("\n");
  return 0;
}

// A participant of its own on `domain`, with the identity of `config` (if any): raw readers and writers on
// every topic, or (`state_only`) on rds_state alone.
struct Raw {
  dds::Entity domain, participant;
  wire::Topics topics;
  std::string identity, failed;
  Raw(int domain_id, const std::string& config, bool state_only = false) {
    std::optional<wire::Security> security;
    if (config != "-") {
      auto s = wire::read_security_file(config);
      if (!s) {
        failed = s.error();
        return;
      }
      security = s.value();
      identity = s->identity;
    }
    domain = dds::Entity(dds_create_domain(domain_id, wire::dds_config("", security).c_str()));
    participant = dds::Entity(dds_create_participant(domain_id, nullptr, nullptr));
    if (participant.get() < 0) {
      failed = "creating the participant: " + std::string(dds_strretcode(participant.get()));
      return;
    }
    if (state_only) {
      topics.state = dds::Entity(
          dds_create_topic(participant.get(), &rds_wire_State_desc, wire::kStateTopic, nullptr, nullptr));
      if (topics.state.get() < 0)
        failed = "creating the state topic: " + std::string(dds_strretcode(topics.state.get()));
      return;
    }
    auto t = wire::make_topics(participant.get());
    if (!t) failed = t.error();
    if (t) topics = std::move(t).value();
  }
};

int state(int domain, const std::string& config, double seconds) {
  Raw raw(domain, config, true);
  if (!raw.failed.empty()) {
    std::printf("%s\n", raw.failed.c_str());
    return 4;
  }
  std::vector<dds::Entity> readers;
  for (const char* partition : {"", "*"}) {
    dds::Entity sub(wire::in_partition(raw.participant.get(), partition, false));
    const dds_entity_t r =
        dds_create_reader(sub.get(), raw.topics.state.get(), wire::state_qos().get(), nullptr);
    if (r > 0) readers.push_back(std::move(sub));  // (deleting the subscriber would delete its reader)
  }
  uint64_t samples = 0;
  for (const auto t0 = Clock::now(); since(t0) < seconds;) {
    for (const dds::Entity& sub : readers) {
      dds_entity_t children[4];
      const dds_return_t n = dds_get_children(sub.get(), children, 4);
      for (dds_return_t k = 0; k < std::min<dds_return_t>(n, 4); ++k)
        samples += dds::take_each<rds_wire_State>(children[k],
                                                  [](const rds_wire_State&, const dds_sample_info_t&) {});
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("state samples: %" PRIu64 " (%zu readers)\n", samples, readers.size());
  return 0;
}

int hijack(int domain, const std::string& config, const std::string& server, const dds::Guid& victim,
           uint64_t session) {
  Raw raw(domain, config);
  if (!raw.failed.empty()) {
    std::printf("%s\n", raw.failed.c_str());
    return 4;
  }
  const dds_entity_t p = raw.participant.get();
  dds::Entity pub(wire::in_partition(p, raw.identity, true)), sub(wire::in_partition(p, raw.identity, false));
  dds::Entity writer(
      dds_create_writer(pub.get(), raw.topics.request.get(), wire::request_qos().get(), nullptr));
  dds::Entity reader(dds_create_reader(sub.get(), raw.topics.reply.get(), wire::reply_qos().get(), nullptr));
  if (writer.get() < 0 || reader.get() < 0) {
    std::printf("creating the endpoints: %s\n",
                dds_strretcode(writer.get() < 0 ? writer.get() : reader.get()));
    return 4;
  }
  if (!dds::wait_matched(reader.get(), 10)) {
    std::printf("no server matched\n");
    return 4;
  }
  const dds::Guid self = dds::guid_of(p).value();
  auto send = [&](const dds::Guid& as, int64_t seq, int32_t service, uint64_t to) {
    wire::Call c;
    c.client = as, c.seq = seq, c.server_id = server, c.service = service, c.session = to;
    wire::EncodedCall e;
    wire::encode(c, e);
    dds_write(writer.get(), &e.sample);
  };
  for (int64_t seq = 1; seq <= 5; ++seq) send(victim, seq, rds_wire_GET_NEXT_STEP, session);
  send(self, 100, rds_wire_GET_NEXT_STEP, session);
  send(self, 101, rds_wire_LIST_SESSIONS, 0);
  int copied = 0, listed = -1;
  std::string own = "none";
  for (const auto t0 = Clock::now(); since(t0) < 3 && (own == "none" || listed < 0);) {
    dds::take_each<rds_wire_Reply>(reader.get(), [&](const rds_wire_Reply& w, const dds_sample_info_t& i) {
      if (!i.valid_data) return;
      const wire::Reply r = wire::decode(w);
      if (r.client == victim) copied++;
      if (r.client == self && r.seq == 100) own = to_string(r.status);
      if (r.client == self && r.seq == 101) listed = static_cast<int>(r.sessions.size());
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("replies to the copied id: %d, to its own id: %s, sessions listed: %d\n", copied, own.c_str(),
              listed);
  return 0;
}

}  // namespace
}  // namespace rds

int main(int argc, char** argv) {
  if (argc < 4) return 2;
  const int domain = std::atoi(argv[1]);
  const std::string config = argv[2], mode = argv[3];
  if (mode == "discover" && argc == 6) return rds::discover(domain, config, argv[4], std::atof(argv[5]));
  if (mode == "state" && argc == 5) return rds::state(domain, config, std::atof(argv[4]));
  if (mode == "run" && argc == 5) return rds::run(domain, config, argv[4]);
  if (mode == "hijack" && argc == 8)
    return rds::hijack(domain, config, argv[4],
                       {std::strtoull(argv[5], nullptr, 16), std::strtoull(argv[6], nullptr, 16)},
                       std::strtoull(argv[7], nullptr, 10));
  return 2;
}
