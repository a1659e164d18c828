// Harness: requests as they reach rds-server. A real Server (the one rds-server runs: dispatcher, worker
// pool, sessions on real ODE worlds, a job queue on a real SQLite file) serves a DDS domain of its own in
// this process, on loopback. An input is up to kMaxCalls request samples in their CDR form
// (wire_records.hpp); each is taken apart by Cyclone's own deserialiser (the code a sample from the network
// goes through), then written to the server as this client's request, and its reply awaited. Then every
// session the input opened is terminated, every job it submitted cancelled and deleted.
//
// Findings besides crashes and sanitizer reports: a request without a reply (lost, or the server stalled),
// a reply text that is not one line of UTF-8, a GET_NEXT_STEP reply "ok" with a non-finite number, a server
// that dies.
// RDS_FUZZ_DOMAIN picks the DDS domain (default 231); RDS_FUZZ_WRITE_SEEDS=DIR writes the seed corpus and
// exits.
#include <dds/ddsi/ddsi_serdata.h>
#include <stdlib.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>

#include "idl/calls.hpp"
#include "idl/endpoints.hpp"
#include "idl/wire_convert.hpp"
#include "server/server.hpp"
#include "sim/core/input_text.hpp"
#include "tests/fixtures/build_paths.hpp"
#include "tests/fixtures/dds_loopback.hpp"
#include "tests/fuzz/fuzz_check.hpp"
#include "tests/fuzz/wire_records.hpp"

namespace rds::fuzz {
namespace {

// [s] in the fuzz build, about 100× slower than Release: ~0.9 s of Release, under the 1 s the issue counts as
// a hang. (A LIN slowed down 100-fold near the wrist singularity plans in 0.18 s in Release, within its
// motion's budget, and took over 17 s here: the 20 s this was before stopped the harness on it.)
constexpr double kReplyTimeoutS = 90;
constexpr const char* kServerId = "fuzz";

// The server and this client's endpoints, made once per process.
struct Harness {
  std::unique_ptr<server::Server> server;
  std::thread serving;
  dds::Entity participant;
  wire::Topics topics;
  dds::Entity writer, reader, cond, waitset;
  const ddsi_sertype* request_type = nullptr;
  dds::Guid self;
  int64_t seq = 0;

  Harness();
  ~Harness() {  // at exit: the server answers what is queued, then stops
    server->stop();
    serving.join();
  }
  void open_client(int domain);
  void find_request_type();
  wire::Reply call(rds_wire_Request& sample);
};

int domain_id() {
  const char* d = getenv("RDS_FUZZ_DOMAIN");
  return d ? atoi(d) : 231;
}

Harness::Harness() {
  setenv("CYCLONEDDS_URI", test::kLoopbackConfig, 0);
  spdlog::set_level(spdlog::level::err);  // (a session opened per input: the log would be most of the run)
  char dir[] = "/tmp/rds-fuzz-wire-XXXXXX";
  if (!mkdtemp(dir)) finding("cannot make the data directory");
  server::ServerConfig config;
  config.domain_id = domain_id();
  config.server_id = kServerId;
  config.threads = 2;
  config.models_dir = rds::test::source_dir() + "/models";
  config.data_dir = dir;
  config.job_workers = 0;  // the queue takes jobs; none run (the spec harness covers checking them)
  config.load_log_s = 0;
  config.log_level = "error";
  auto made = server::Server::create(config);
  if (!made) finding("the server does not start: " + made.error());
  server = std::move(made).value();
  serving = std::thread([this] { server->run(); });
  open_client(config.domain_id);
  find_request_type();
}

void Harness::open_client(int domain) {
  participant = dds::Entity(dds_create_participant(domain, nullptr, nullptr));
  auto t = wire::make_topics(participant.get());
  if (!t || !participant) finding("no client participant");
  topics = std::move(t).value();
  writer = dds::Entity(
      dds_create_writer(participant.get(), topics.request.get(), wire::request_qos().get(), nullptr));
  reader =
      dds::Entity(dds_create_reader(participant.get(), topics.reply.get(), wire::reply_qos().get(), nullptr));
  cond = dds::Entity(dds_create_readcondition(reader.get(), DDS_ANY_STATE));
  waitset = dds::Entity(dds_create_waitset(participant.get()));
  dds_waitset_attach(waitset.get(), cond.get(), 0);
  self = dds::guid_of(participant.get()).value();
  if (!dds::wait_matched(reader.get(), 10)) finding("the server's reply writer never matched");
}

// The request type's serialiser, as the server's reader holds it: taken from a sample written to a topic of
// the same type that only this participant has (so the server sees nothing of it).
void Harness::find_request_type() {
  dds::Entity topic(
      dds_create_topic(participant.get(), &rds_wire_Request_desc, "rds_fuzz_probe", nullptr, nullptr));
  dds::Entity w(dds_create_writer(participant.get(), topic.get(), nullptr, nullptr));
  dds::Entity r(dds_create_reader(participant.get(), topic.get(), nullptr, nullptr));
  rds_wire_Request probe{};
  dds_write(w.get(), &probe);
  ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  for (int k = 0; k < 1000 && dds_takecdr(r.get(), &sd, 1, &info, DDS_ANY_STATE) != 1; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  if (!sd) finding("no probe sample");
  request_type = sd->type;  // (held by the topic, which outlives the probe: "rds_request" shares the type)
  ddsi_serdata_unref(sd);
}

wire::Reply Harness::call(rds_wire_Request& sample) {
  sample.client_hi = self.hi;
  sample.client_lo = self.lo;
  sample.seq = ++seq;
  if (dds_write(writer.get(), &sample) < 0) finding("the request cannot be written");
  wire::Reply reply;
  bool got = false;
  const auto t0 = std::chrono::steady_clock::now();
  const auto until = t0 + std::chrono::duration<double>(kReplyTimeoutS);
  while (!got && std::chrono::steady_clock::now() < until)
    dds::take_one<rds_wire_Reply>(cond.get(), waitset.get(), 0.5, [&](const rds_wire_Reply& r) {
      if (r.seq == seq) got = true, reply = wire::decode(r);
    });
  if (!got)
    finding(std::string("no reply to ") + wire::service_name(sample.call._d) + " in " +
            std::to_string(static_cast<int>(kReplyTimeoutS)) + " s");
  note(std::string(wire::service_name(sample.call._d)) + " answered in " +
       std::to_string(
           std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()) +
       " ms");
  return reply;
}

Harness& harness() {
  static Harness h;
  return h;
}

void check_reply(const wire::Reply& r) {
  note(std::string(wire::service_name(r.service)) + " " + std::to_string(static_cast<int>(r.status)) + " " +
       r.text);
  // Every message is one line (no forged second line in a client's log) of UTF-8 (a client may put it
  // into JSON, or decode it strictly).
  if (!one_line_text(r.text)) finding("a reply text that is not one line of UTF-8: " + one_line(r.text, 300));
  if (r.service == rds_wire_GET_NEXT_STEP && static_cast<int>(r.status) >= 0) {
    check_finite(r.step.q_act, "GET_NEXT_STEP's q_act");
    check_finite(r.step.q_cmd, "GET_NEXT_STEP's q_cmd");
    check_finite(r.step.tau_motor, "GET_NEXT_STEP's tau_motor");
    check_finite(r.step.X_act, "GET_NEXT_STEP's X_act");
  }
}

// A request of the harness's own (the clean-up), by service.
wire::Reply own_call(int32_t service, uint64_t session, int64_t job = 0, const std::string& owner = {}) {
  wire::Call c;
  c.server_id = kServerId;
  c.service = service;
  c.session = session;
  c.job = job;
  c.identity = owner;
  wire::EncodedCall e;
  wire::encode(c, e);
  return harness().call(e.sample);
}

}  // namespace
}  // namespace rds::fuzz

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* dir = getenv("RDS_FUZZ_WRITE_SEEDS")) {
    rds::fuzz::write_wire_seeds(dir, rds::fuzz::harness().request_type);
    std::exit(0);
  }
  (void)rds::fuzz::harness();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rds;
  fuzz::Harness& h = fuzz::harness();
  std::vector<uint64_t> sessions;
  std::vector<std::pair<int64_t, std::string>> jobs;  // (id, owner)
  for (const std::string_view& record : fuzz::split_records(data, size)) {
    ddsrt_iovec_t iov{const_cast<char*>(record.data()), static_cast<ddsrt_iov_len_t>(record.size())};
    ddsi_serdata* sd = ddsi_serdata_from_ser_iov(h.request_type, SDK_DATA, 1, &iov, record.size());
    if (!sd) continue;  // refused by Cyclone's deserialiser, as from the network
    rds_wire_Request sample{};
    const bool ok = ddsi_serdata_to_sample(sd, &sample, nullptr, nullptr);
    ddsi_serdata_unref(sd);
    if (ok) {
      sample.session = fuzz::session_for(sample.session, sessions);
      wire::copy_text(sample.server_id, fuzz::kServerId);
      const wire::Reply r = h.call(sample);
      fuzz::check_reply(r);
      if (r.service == rds_wire_INITIALIZE && r.status == RrsStatus::Ok) sessions.push_back(r.session);
      if (r.service == rds_wire_JOB_SUBMIT && r.status == RrsStatus::Ok && !r.jobs.empty())
        jobs.push_back({r.jobs.front().id, sample.call._u.job.identity});
    }
    dds_sample_free(&sample, &rds_wire_Request_desc, DDS_FREE_CONTENTS);
  }
  for (uint64_t s : sessions) fuzz::own_call(rds_wire_TERMINATE, s);
  for (const auto& [id, owner] : jobs) {
    fuzz::own_call(rds_wire_JOB_CANCEL, 0, id, owner);
    fuzz::own_call(rds_wire_JOB_DELETE, 0, id, owner);
  }
  return 0;
}
