// Faults a plant network brings (issue #16, docs/reliability.md "Faults"), each against a real rds-server on
// a domain of its own: a session that diverges beside paced ones, a client killed in the middle of its calls
// (and the replies the server still owes it), requests far larger than any valid one, and the START_STREAM
// the wire fuzzer found crashing the server.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "idl/endpoints.hpp"
#include "sim/model/load_model.hpp"
#include "sim/rcs/program_json.hpp"
#include "tests/fixtures/build_paths.hpp"
#include "tests/server/server_fixture.hpp"

namespace rds {
namespace {

using client::Call;
using client::Reply;
using test::ServerTest;
using Clock = std::chrono::steady_clock;

using test::since;
VecX home() {
  return test::puma_start();
}
std::string source(const std::string& file) {
  return rds::test::source_dir() + "/" + file;
}
double rss_mib(pid_t pid) {
  return test::rss_bytes(pid) / (1 << 20);
}

// The Puma 560 with A2's speed loop a million times too stiff and its motor torque unlimited in practice: the
// first substep sends the arm past ten times its speed limit, which the session reports as a divergence.
std::string unstable_puma() {
  std::ifstream in(source("models/puma560.json"));
  nlohmann::json m = nlohmann::json::parse(in);
  m["name"] = "puma560_unstable";
  nlohmann::json& a2 = m["joints"][1];
  a2["drive"]["motor_torque_max_Nm"] = 1e5;
  a2["control"] = {{"gains", {{"K_PP_per_s", 5000}, {"K_P_Nms_per_rad", 1e8}, {"K_I_per_s", 5000}}}};
  return m.dump();
}

TEST_F(ServerTest, ADivergingSessionBesideFourPacedStreamsLeavesThemOnPaceAndFailsWithItsCause) {
  const RobotModelPtr puma = load_model_file(source("models/puma560.json")).value();
  const Program program = load_program(source("models/programs/puma_corner.json"), *puma).value();
  // The pace: real time, or slower where this build is (a sanitizer build). A stream's period must hold its
  // longest step, not its mean one: the steps that plan the next motion take ~20× the median (in the
  // sanitizer build 15-25 ms against 1 ms), and on two cores such a step of one stream can be queued behind
  // two others' and the diverging calls. So: 32× headroom on the mean step and 4× on the longest, measured
  // here in-process on the same program.
  double rtf = 0, simulated_s = 0, longest_step_s = 0, ipo_cycle = 0;  // [s]
  {
    SessionOptions o;
    o.planner = program.settings;
    auto s = Session::initialize(puma, o);
    auto run = ProgramRunner::start(*s.value(), program, RunSetup{});
    StepOutput out;
    const auto t0 = Clock::now();
    for (auto t_step = t0; run.value().next(out); t_step = Clock::now())
      longest_step_s = std::max(longest_step_s, since(t_step));
    simulated_s = run.value().result().simulated_s;
    rtf = simulated_s / since(t0);
    ipo_cycle = s.value()->timing().ipo_cycle;
  }
  const double pace = std::min({1.0, rtf / 32, ipo_cycle / (4 * longest_step_s)});
  std::vector<std::unique_ptr<client::RemoteSession>> healthy;
  std::vector<std::unique_ptr<client::StateSubscription>> streams;
  for (int k = 0; k < 4; ++k) {
    client::Client::Open o = model("puma560");
    o.options.planner = program.settings;
    auto [r, s] = client_->open(server_->id(), o);
    ASSERT_TRUE(s) << r.text;
    streams.push_back(client_->subscribe(s->server(), s->id()));
    ASSERT_TRUE(streams.back()->wait_matched(10));
    healthy.push_back(std::move(s));
  }
  // Every stream's samples are read as they come (a reader keeps only the last kStateDepth).
  struct Seen {
    uint64_t samples = 0, last_step = 0;
    int32_t status = 0;
    std::string stopped;
  };
  std::vector<Seen> seen(healthy.size());
  std::vector<std::thread> readers;
  const double program_s = simulated_s / pace;  // [s] of wall time the streams take
  for (size_t k = 0; k < healthy.size(); ++k)
    readers.emplace_back([&, k] {
      while (auto sample = streams[k]->next(program_s + 30)) {
        seen[k].samples++;
        seen[k].last_step = sample->step;
        if ((seen[k].status = sample->stream_status) != 0) {
          seen[k].stopped = sample->stopped;
          break;
        }
      }
    });
  for (auto& s : healthy) ASSERT_EQ(s->start_stream(program, RunSetup{}, pace).status, RrsStatus::Ok);
  // Meanwhile a second client drives two unstable sessions: one on demand until it fails, then RESET, again;
  // one streamed as fast as possible, which ends failed, then RESET and streamed again.
  auto other = connect();
  ASSERT_TRUE(other);
  client::Client::Open bad;
  bad.model_json = unstable_puma();
  auto [r1, on_demand] = other->open(server_->id(), bad);
  auto [r2, streamed] = other->open(server_->id(), bad);
  ASSERT_TRUE(on_demand && streamed) << r1.text << r2.text;
  auto failed_stream = other->subscribe(streamed->server(), streamed->id());
  ASSERT_TRUE(failed_stream->wait_matched(10));
  Program moving = program;
  moving.q_start = home();
  int diverged = 0, streams_failed = 0;
  std::string last_failure, stream_failure;
  const auto t0 = Clock::now();
  while (since(t0) < 0.8 * program_s) {
    ASSERT_EQ(on_demand->set_initial_position(home()).status, RrsStatus::Ok);
    Target t;
    t.q = home() + VecX::Constant(6, 0.3);
    ASSERT_EQ(on_demand->set_next_target(1, t).status, RrsStatus::Ok);
    Reply step;
    for (int k = 0; k < 100 && static_cast<int>((step = on_demand->get_next_step()).status) >= 0; ++k) {
    }
    ASSERT_EQ(step.status, RrsStatus::SimulationFailed) << step.text;
    last_failure = step.text;
    // The session stays, failed: it answers (no step until RESET), and RESET puts it back at its start.
    EXPECT_EQ(on_demand->get_next_step().status, RrsStatus::WrongState);
    EXPECT_EQ(on_demand->reset().status, RrsStatus::Ok);
    diverged++;
    ASSERT_EQ(streamed->start_stream(moving, RunSetup{}, 0).status, RrsStatus::Ok);
    while (auto sample = failed_stream->next(10))
      if (sample->stream_status != 0) {
        streams_failed += sample->stream_status < 0;
        stream_failure = sample->stopped;
        break;
      }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (std::thread& t : readers) t.join();
  EXPECT_NE(last_failure.find("diverged"), std::string::npos) << last_failure;
  EXPECT_GE(diverged, 3);
  EXPECT_EQ(streams_failed, diverged) << stream_failure;
  EXPECT_NE(stream_failure.find("diverged"), std::string::npos)
      << "a failed stream's end says why: " << stream_failure;
  for (size_t k = 0; k < seen.size(); ++k) {
    EXPECT_EQ(seen[k].status, 1) << "stream " << k << ": " << seen[k].stopped;
    EXPECT_EQ(seen[k].last_step, seen[k].samples) << "stream " << k << ": samples lost";
  }
  // On pace: at most 1 % of a stream's steps late. The diverging sessions, some 200–700 of them, would make a
  // stream late at every one that held up a worker; a machine running other heavy tests beside this one (as
  // CTest does, two at a time: the heavy load test's 64 threads) delays the whole server process now and
  // then by some 50 ms, which under the sanitizers is most of a period (CI: 1 step of 364 late, in one
  // stream of four, 54 ms).
  const Reply list = client_->list_sessions(server_->id());
  uint64_t missed = 0;
  for (const auto& s : list.sessions) {
    if (s.owner == client_->id()) {
      EXPECT_LE(s.missed, s.steps / 100) << "session " << s.session << " missed its pace";
      missed += s.missed;
    }
  }
  std::printf(
      "%d on-demand runs and %d streams diverged (\"%s\"; \"%s\") beside 4 streams at pace %.3f (longest "
      "step %.1f ms), %llu of their steps late\n",
      diverged, streams_failed, last_failure.c_str(), stream_failure.c_str(), pace, 1e3 * longest_step_s,
      static_cast<unsigned long long>(missed));
}

int steps_of_others(client::Client& c, const std::string& server, int* sessions = nullptr) {
  const Reply list = c.list_sessions(server);
  int steps = 0, n = 0;
  for (const auto& s : list.sessions)
    if (s.owner != c.id()) steps += static_cast<int>(s.steps), n++;
  if (sessions) *sessions = n;
  return steps;
}

TEST_F(ServerTest, AClientKilledInTheMiddleOfItsCallsLosesItsSessionsAndTheOthersGoOnUndisturbed) {
  auto [r, mine] = client_->open(server_->id(), model("puma560", DynamicsBackend::None));
  ASSERT_TRUE(mine);
  ASSERT_EQ(mine->set_initial_position(home()).status, RrsStatus::Ok);
  const pid_t child = test::spawn(
      {rds::test::programs().test_client, std::to_string(domain_.domain()), server_->id(), "3", "busy"});
  const auto t0 = Clock::now();
  while (steps_of_others(*client_, server_->id()) < 200 && since(t0) < 30)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GE(steps_of_others(*client_, server_->id()), 200) << "the busy client never got going";
  dds::Guid dead;
  for (const auto& s : client_->list_sessions(server_->id()).sessions)
    if (s.owner != client_->id()) dead = s.owner;
  // A reader of every reply: the dead client's instance of the reply topic must go (the server unregisters
  // it; a writer keeps each instance until then, one per client ever served).
  dds::Entity pp(dds_create_participant(domain_.domain(), nullptr, nullptr));
  auto topics = wire::make_topics(pp.get());
  ASSERT_TRUE(topics.ok());
  dds::Entity replies(dds_create_reader(pp.get(), topics.value().reply.get(),
                                        dds::Qos().reliable().keep_last(1).get(), nullptr));
  ASSERT_TRUE(dds::wait_matched(replies.get(), 10));
  bool heard = false;  // (a reply to the busy client reached this reader: it knows the instance)
  for (const auto t_heard = Clock::now(); !heard && since(t_heard) < 10;) {
    dds::take_each<rds_wire_Reply>(replies.get(),
                                   [&](const rds_wire_Reply& w, const dds_sample_info_t& info) {
                                     heard |= info.valid_data && dds::Guid{w.client_hi, w.client_lo} == dead;
                                   });
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(heard);
  kill(child, SIGKILL);  // with requests queued at the server and replies on their way to it
  waitpid(child, nullptr, 0);
  const auto killed = Clock::now();
  // The server still answers the dead client's queued calls, to a reader that is gone, until its lease runs
  // out: meanwhile every call of ours takes its usual time.
  double worst = 0;
  int n = 0, left = 3;
  while (since(killed) < 6) {
    const auto t = Clock::now();
    ASSERT_GE(static_cast<int>(mine->get_next_step().status), 0);
    worst = std::max(worst, since(t));
    n++;
    if (n % 50 == 0) steps_of_others(*client_, server_->id(), &left);
    if (left == 0 && since(killed) > 3) break;
  }
  steps_of_others(*client_, server_->id(), &left);
  EXPECT_EQ(left, 0) << "the killed client's sessions are still open: " << [&] {
    std::string open;
    for (const auto& s : client_->list_sessions(server_->id()).sessions)
      open += " session " + std::to_string(s.session) + " of " + s.owner.hex() + " mode " +
              std::to_string(s.mode) + " steps " + std::to_string(s.steps) + ";";
    return open;
  }();
  EXPECT_LT(worst, 0.5) << "a call of ours waited behind the dead client's";
  bool instance_gone = false;
  for (int k = 0; k < 100 && !instance_gone; ++k) {
    dds::take_each<rds_wire_Reply>(
        replies.get(), [&](const rds_wire_Reply& w, const dds_sample_info_t& info) {
          if (dds::Guid{w.client_hi, w.client_lo} == dead && info.instance_state != DDS_ALIVE_INSTANCE_STATE)
            instance_gone = true;
        });
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(instance_gone) << "the dead client's reply instance is still registered";
  EXPECT_GE(static_cast<int>(mine->get_next_step().status), 0);
  std::printf("after the kill: %d calls of ours, the slowest %.1f ms\n", n, 1e3 * worst);
}

TEST_F(ServerTest, AStreamStartingOutsideTheLimitsIsRefusedWithItsCodeAndTheServerGoesOn) {
  // The wire fuzzer's first finding (tests/fuzz/regressions/wire/start_stream_cleared_queue.bin):
  // START_STREAM's runner fetched the message its refused start queued, and the server read the emptied queue
  // (a crash).
  auto [r, s] = client_->open(server_->id(), model("puma560", DynamicsBackend::None));
  ASSERT_TRUE(s);
  Program p;
  p.q_start = home();
  p.q_start[3] = 10;  // [rad] A4 far outside its limits
  MotionSpec m;
  m.target.q = home();
  p.motions = {m};
  const Reply refused = s->start_stream(p, RunSetup{}, 0);
  EXPECT_EQ(refused.status, RrsStatus::InvalidArgument);
  EXPECT_NE(refused.text.find("q_start"), std::string::npos) << refused.text;
  EXPECT_NE(refused.text.find("A4"), std::string::npos) << refused.text;
  EXPECT_NE(refused.code, 0);
  EXPECT_EQ(s->set_initial_position(home()).status, RrsStatus::Ok);  // the server and the session go on
}

TEST_F(ServerTest, AStreamPaceTooSmallForTheClockIsRefused) {
  // The wire fuzzer's second finding (tests/fuzz/regressions/wire/denormal_pace.bin): at pace 1e-320 a step's
  // due time was an infinite duration, cast to the clock's integer (undefined behaviour; in Release, a due
  // time in the past, every step at once).
  auto [r, s] = client_->open(server_->id(), model("puma560", DynamicsBackend::None));
  ASSERT_TRUE(s);
  Program p;
  p.q_start = home();
  MotionSpec m;
  m.target.q = home();
  p.motions = {m};
  for (double pace : {1e-320, 1e-4, 1001.0, std::nan("")}) {
    const Reply refused = s->start_stream(p, RunSetup{}, pace);
    EXPECT_EQ(refused.status, RrsStatus::InvalidArgument) << pace;
    EXPECT_NE(refused.text.find("[0.001, 1000]"), std::string::npos) << refused.text;
  }
  EXPECT_EQ(s->start_stream(p, RunSetup{}, 0.001).status, RrsStatus::Ok);  // the slowest pace there is
  EXPECT_EQ(s->stop_stream().status, RrsStatus::Ok);
}

TEST_F(ServerTest, AClosedSessionsStateInstanceIsUnregisteredAndItsSlotTakenByTheNextSession) {
  // The soak found the server's RSS growing with every session it had streamed: Cyclone 0.10 keeps each key
  // a writer has written, and the state topic had one per session. Now its key is the session's slot on the
  // server, unregistered when the session closes (a reader of the whole topic sees the instance go not
  // alive) and taken by the next session: the keys stay as many as the sessions open at once.
  dds::Entity pp(dds_create_participant(domain_.domain(), nullptr, nullptr));
  auto topics = wire::make_topics(pp.get());
  ASSERT_TRUE(topics.ok());
  dds::Entity reader(
      dds_create_reader(pp.get(), topics.value().state.get(), wire::state_qos().get(), nullptr));
  ASSERT_TRUE(dds::wait_matched(reader.get(), 10));
  // Steps until one of the session's samples reaches the reader (the server writes state samples once its
  // writer has matched a reader, which it may see a little after this reader saw it): its slot.
  auto slot_of = [&](client::RemoteSession& s) -> std::optional<uint32_t> {
    std::optional<uint32_t> slot;
    for (const auto t0 = Clock::now(); !slot && since(t0) < 10;) {
      EXPECT_GE(static_cast<int>(s.get_next_step().status), 0);
      dds::take_each<rds_wire_State>(
          reader.get(), [&](const rds_wire_State& st, const dds_sample_info_t& info) {
            if (info.valid_data && st.session == s.id() && server_->id() == st.server_id) slot = st.slot;
          });
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return slot;
  };
  auto [r, s] = client_->open(server_->id(), model("puma560", DynamicsBackend::None));
  ASSERT_TRUE(s);
  ASSERT_EQ(s->set_initial_position(home()).status, RrsStatus::Ok);
  const uint64_t id = s->id();
  const std::optional<uint32_t> slot = slot_of(*s);
  ASSERT_TRUE(slot) << "no state sample of session " << id;
  ASSERT_EQ(s->terminate().status, RrsStatus::Ok);
  bool gone = false;
  for (const auto t0 = Clock::now(); !gone && since(t0) < 5;) {
    dds::take_each<rds_wire_State>(
        reader.get(), [&](const rds_wire_State& st, const dds_sample_info_t& info) {
          gone |= st.slot == *slot && info.instance_state != DDS_ALIVE_INSTANCE_STATE;
        });
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(gone) << "session " << id << "'s state instance is still registered after TERMINATE";
  auto [r2, next] = client_->open(server_->id(), model("puma560", DynamicsBackend::None));
  ASSERT_TRUE(next);
  EXPECT_NE(next->id(), id);  // a new handle
  ASSERT_EQ(next->set_initial_position(home()).status, RrsStatus::Ok);
  EXPECT_EQ(slot_of(*next), slot) << "the next session writes a new instance of the state topic";
}

// A request sample as a raw writer sends it, from a participant of its own (no client library in between).
struct RawRequester {
  dds::Entity participant, writer;
  explicit RawRequester(int domain) : participant(dds_create_participant(domain, nullptr, nullptr)) {
    auto topics = wire::make_topics(participant.get());
    writer = dds::Entity(dds_create_writer(participant.get(), topics.value().request.get(),
                                           wire::request_qos().get(), nullptr));
    dds_publication_matched_status_t m{};
    for (int k = 0; k < 2000 && (dds_get_publication_matched_status(writer.get(), &m), m.current_count == 0);
         ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // A call of `service` in the name of `client`, with `fill` setting its arguments.
  template <class F>
  dds_return_t write(const std::string& server, const dds::Guid& client, int32_t service, F&& fill) {
    Call c;
    c.client = client;
    c.seq = 1;
    c.server_id = server;
    c.service = service;
    fill(c);
    wire::EncodedCall e;
    wire::encode(c, e);
    return dds_write(writer.get(), &e.sample);
  }
  dds_return_t initialize_with(const std::string& server, const std::string& model_json) {
    return write(server, {0x5eed, 1}, rds_wire_INITIALIZE, [&](Call& c) { c.model_json = model_json; });
  }
  dds_return_t get_next_step_as(const std::string& server, const dds::Guid& client, uint64_t session) {
    return write(server, client, rds_wire_GET_NEXT_STEP, [&](Call& c) { c.session = session; });
  }
};

TEST_F(ServerTest, ARequestInAnotherClientsNameIsDropped) {
  // The client id a request carries must be its writer's participant: copying another client's id does not
  // drive its session (with DDS Security the participant is an authenticated one: server_security_test).
  auto [r, s] = client_->open(server_->id(), model("puma560", DynamicsBackend::None));
  ASSERT_TRUE(s);
  ASSERT_EQ(s->set_initial_position(home()).status, RrsStatus::Ok);
  RawRequester raw(domain_.domain());
  for (int k = 0; k < 5; ++k) ASSERT_EQ(raw.get_next_step_as(server_->id(), client_->id(), s->id()), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const Reply list = client_->list_sessions(server_->id());
  ASSERT_EQ(list.sessions.size(), 1u);
  EXPECT_EQ(list.sessions[0].steps, 0u) << "a copied client id drove the session";
  EXPECT_GE(static_cast<int>(s->get_next_step().status), 0);
}

TEST_F(ServerTest, ARequestFarLargerThanAnyValidOneIsDroppedUnreadAndTheServerGoesOn) {
  RawRequester raw(domain_.domain());
  auto [r, s] = client_->open(server_->id(), model("puma560", DynamicsBackend::None));
  ASSERT_TRUE(s);
  const double before = rss_mib(server_->pid());
  // 256 MiB: the server takes no sample above wire::kMaxSampleBytes (4.06 MiB); Cyclone drops it at its first
  // fragment, and the writer's reliable stream goes on past it (a GAP).
  const std::string huge(256u << 20, ' ');
  const auto t0 = Clock::now();
  ASSERT_EQ(raw.initialize_with(server_->id(), huge), 0);
  const double sent_s = since(t0);
  for (int k = 0; k < 20; ++k) {  // the server goes on, and takes calls during and after it
    ASSERT_EQ(s->set_initial_position(home()).status, RrsStatus::Ok);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const double after = rss_mib(server_->pid());
  EXPECT_LT(after - before, 32) << "the server's memory grew by the request (" << before << " → " << after
                                << " MiB)";
  int sessions = 0;
  steps_of_others(*client_, server_->id(), &sessions);
  EXPECT_EQ(sessions, 0) << "the oversized INITIALIZE opened a session";
  // Below the sample limit, above the model's: read, then refused by the reply.
  auto [big, none] = client_->open(server_->id(), [&] {
    client::Client::Open o;
    o.model_json = std::string(2u << 20, ' ');
    return o;
  }());
  EXPECT_EQ(big.status, RrsStatus::InvalidArgument);
  EXPECT_NE(big.text.find("larger than 1 MiB"), std::string::npos) << big.text;
  std::printf("server RSS %.1f MiB before the 256 MiB request, %.1f MiB after (written in %.2f s)\n", before,
              after, sent_s);
}

}  // namespace
}  // namespace rds
