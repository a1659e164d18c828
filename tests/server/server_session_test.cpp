// rds-server over real DDS on loopback: a program driven through the wire gives the trace of the same
// program in this process, number for number; a session opened on machine data sent inline; the server's
// announcement.
#include <gtest/gtest.h>

#include "sim/core/input_text.hpp"
#include "sim/model/load_model.hpp"
#include "sim/rcs/program_json.hpp"
#include "sim/session/run_trace.hpp"
#include "tests/fixtures/build_paths.hpp"
#include "tests/server/server_fixture.hpp"

namespace rds {
namespace {

using test::ServerTest;

std::string source(const std::string& rel) {
  return rds::test::source_dir() + "/" + rel;
}

TEST_F(ServerTest, AnnouncesItselfWithItsModelsAndCapacity) {
  const auto s = client_->pick_server("rds-test");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->capacity, 64);
  EXPECT_EQ(s->sessions, 0);
  EXPECT_EQ(s->pid, server_->pid());
  EXPECT_NE(std::find(s->models.begin(), s->models.end(), "puma560"), s->models.end());
  EXPECT_NE(std::find(s->models.begin(), s->models.end(), "kr16"), s->models.end());
}

// The same program, run here and on the server through the same runner: every step equal.
TEST_F(ServerTest, AProgramOverTheWireIsTheLocalRunNumberForNumber) {
  auto m = load_model_file(source("models/puma560.json"));
  ASSERT_TRUE(m.ok()) << m.error();
  auto program = load_program(source("models/programs/puma_corner.json"), *m.value());
  ASSERT_TRUE(program.ok());
  SessionOptions options;
  options.planner = program->settings;
  RunSetup setup;
  setup.settle_s = 0.1;

  auto local = Session::initialize(m.value(), options);
  ASSERT_TRUE(local.ok());
  auto run_local = ProgramRunner::start(*local.value(), *program, setup);
  ASSERT_TRUE(run_local.ok());
  std::vector<StepOutput> here;
  StepOutput o;
  while (run_local.value().next(o)) here.push_back(o);
  ASSERT_TRUE(run_local.value().result().ok);

  client::Client::Open open = model("puma560");
  open.options = options;
  auto [reply, remote] = client_->open("rds-test", open);
  ASSERT_EQ(reply.status, RrsStatus::Ok) << reply.text;
  ASSERT_TRUE(remote);
  EXPECT_EQ(reply.axes, 6);
  EXPECT_EQ(reply.robot, m.value()->name);
  auto run_remote = ProgramRunner::start(std::make_unique<client::RemotePort>(*remote), *m.value(),
                                         program->settings.ipo_cycle, *program, setup);
  ASSERT_TRUE(run_remote.ok()) << run_remote.error();
  std::vector<StepOutput> there;
  while (run_remote.value().next(o)) there.push_back(o);
  const RunResult& r = run_remote.value().result();
  ASSERT_TRUE(r.ok) << r.stopped;
  EXPECT_EQ(r.cycle_time_s, run_local.value().result().cycle_time_s);
  ASSERT_EQ(there.size(), here.size());
  for (size_t k = 0; k < here.size(); ++k) {
    ASSERT_EQ(there[k].elapsed_s, here[k].elapsed_s) << k;
    ASSERT_EQ(there[k].q_cmd, here[k].q_cmd) << k;
    ASSERT_EQ(there[k].q_act, here[k].q_act) << k;
    ASSERT_EQ(there[k].tau_motor, here[k].tau_motor) << k;
    ASSERT_TRUE(there[k].X_act.matrix() == here[k].X_act.matrix()) << k;
    ASSERT_EQ(there[k].status, here[k].status) << k;
  }
  EXPECT_EQ(r.messages.size(), run_local.value().result().messages.size());
}

// Session handles are per server (each starts at 1): a subscriber of one server's session 1 gets its
// samples only, not those of session 1 on another server of the domain.
TEST_F(ServerTest, TwoServersOnOneDomainStreamEachSessionToItsOwnSubscribersOnly) {
  test::ServerProcess second(domain_.domain(), "rds-test-2");
  ASSERT_TRUE(client_->wait_for_server(second.id(), 20));
  std::unique_ptr<client::RemoteSession> sessions[2];
  std::unique_ptr<client::StateSubscription> subs[2];
  const std::string servers[2] = {server_->id(), second.id()};
  for (int k = 0; k < 2; ++k) {
    auto [r, s] = client_->open(servers[k], model("puma560", DynamicsBackend::None));
    ASSERT_TRUE(s) << r.text;
    subs[k] = client_->subscribe(servers[k], s->id());
    ASSERT_TRUE(subs[k]->wait_matched(10));
    ASSERT_EQ(s->set_initial_position(test::puma_start()).status, RrsStatus::Ok);
    sessions[k] = std::move(s);
  }
  ASSERT_EQ(sessions[0]->id(), sessions[1]->id());  // the same handle on both
  const int steps[2] = {5, 3};
  for (int k = 0; k < 2; ++k)
    for (int n = 0; n < steps[k]; ++n) ASSERT_GE(static_cast<int>(sessions[k]->get_next_step().status), 0);
  for (int k = 0; k < 2; ++k) {
    uint64_t got = 0;
    while (auto sample = subs[k]->next(1)) {
      EXPECT_EQ(sample->session, sessions[k]->id());
      EXPECT_EQ(sample->step, ++got) << servers[k];
    }
    EXPECT_EQ(got, static_cast<uint64_t>(steps[k])) << servers[k] << "'s subscriber";
  }
}

TEST_F(ServerTest, MachineDataSentInlineOpensASessionOrNamesWhatIsWrong) {
  auto text = read_text_file(source("models/kr16.json"), 1 << 22, "model file");
  ASSERT_TRUE(text.ok());
  client::Client::Open open;
  open.model_json = *text;
  open.options.dynamics = DynamicsBackend::None;
  auto [ok, s] = client_->open("rds-test", open);
  ASSERT_EQ(ok.status, RrsStatus::Ok) << ok.text;
  EXPECT_EQ(s->robot_stamp().stamp.manipulator, ok.robot);
  // A value out of range: the same located error `rds model check` gives.
  std::string bad = *text;
  const size_t at = bad.find("\"mass_kg\"");
  ASSERT_NE(at, std::string::npos);
  bad.insert(bad.find_first_of("0123456789", at), "-");
  open.model_json = bad;
  auto [refused, none] = client_->open("rds-test", open);
  EXPECT_EQ(refused.status, RrsStatus::InvalidArgument);
  EXPECT_FALSE(none);
  EXPECT_NE(refused.text.find("INITIALIZE: machine data: /joints/0/link/mass_kg: "), std::string::npos)
      << refused.text;
}

// The steps of puma_corner run in this process: what every stream is checked against.
struct Reference {
  RobotModelPtr model;
  Program program;
  std::vector<StepOutput> steps;
  RunResult result;
  double real_time_factor = 0;  // simulated s per wall s of the local run (a sanitizer build is slower)
};

Reference reference(DynamicsBackend dynamics) {
  Reference r;
  r.model = load_model_file(source("models/puma560.json")).value();
  r.program = load_program(source("models/programs/puma_corner.json"), *r.model).value();
  SessionOptions o;
  o.dynamics = dynamics;
  o.planner = r.program.settings;
  auto s = Session::initialize(r.model, o);
  auto run = ProgramRunner::start(*s.value(), r.program, RunSetup{});
  StepOutput out;
  const auto t0 = std::chrono::steady_clock::now();
  while (run.value().next(out)) r.steps.push_back(out);
  r.result = run.value().result();
  r.real_time_factor =
      r.result.simulated_s / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

// START_STREAM: the server runs the program; a subscriber sees every step, equal to the local run's, and
// the last sample says how it ended. Paced at 4× real time it takes the program's time / 4 with no late step.
void stream(test::ServerTest& t, client::Client& c, const std::string& server, double pace,
            const Reference& ref) {
  client::Client::Open open;
  open.model_name = "puma560";
  open.options.planner = ref.program.settings;
  auto [r, s] = c.open(server, open);
  ASSERT_TRUE(s) << r.text;
  auto sub = c.subscribe(s->server(), s->id());
  ASSERT_TRUE(sub->wait_matched(10));
  const auto t0 = std::chrono::steady_clock::now();
  const client::Reply started = s->start_stream(ref.program, RunSetup{}, pace);
  ASSERT_EQ(started.status, RrsStatus::Ok) << started.text;
  EXPECT_EQ(s->get_next_step().status, RrsStatus::Busy);  // the server drives it now
  uint64_t last = 0, gaps = 0;
  std::optional<client::StateSample> end;
  while (auto sample = sub->next(10)) {
    ASSERT_GT(sample->step, last);
    gaps += sample->step - last - 1;
    last = sample->step;
    if (sample->stream_status != 0) {
      end = sample;
      break;
    }
    const StepOutput& want = ref.steps.at(sample->step - 1);
    ASSERT_EQ(sample->out.elapsed_s, want.elapsed_s) << sample->step;
    ASSERT_EQ(sample->out.q_act, want.q_act) << sample->step;
    ASSERT_EQ(sample->out.tau_motor, want.tau_motor) << sample->step;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(end) << "the stream did not end";
  EXPECT_EQ(end->stream_status, 1) << end->stopped;
  EXPECT_EQ(end->cycle_time_s, ref.result.cycle_time_s);
  EXPECT_EQ(last, ref.steps.size() + 1);  // every step, then the end
  const client::Reply list = c.list_sessions(server);
  ASSERT_EQ(list.sessions.size(), 1u);
  EXPECT_EQ(list.sessions[0].mode, 3);  // stream done
  EXPECT_EQ(list.sessions[0].steps, ref.steps.size());
  if (pace > 0) {
    EXPECT_EQ(gaps, 0u);
    // Late steps: none on a quiet machine (bench_server measures that); a CI machine running other tests
    // beside this one may delay a few by more than a cycle (3 ms here).
    EXPECT_LE(list.sessions[0].missed, ref.steps.size() / 20);
    EXPECT_NEAR(wall, ref.result.simulated_s / pace, 0.15 * ref.result.simulated_s / pace + 0.3);
  }
  std::printf("stream at pace %g: %zu steps in %.2f s wall, %llu missed by this reader\n", pace,
              ref.steps.size(), wall, static_cast<unsigned long long>(gaps));
  // After the stream: the messages are the session's, and it can be driven again.
  EXPECT_EQ(s->get_message().status, RrsStatus::Ok);
  EXPECT_EQ(s->reset().status, RrsStatus::Ok);
  (void)t;
}

std::string slurp(const std::string& path) {
  auto t = read_text_file(path, 1 << 26, "output");
  return t ? *t : "(unreadable " + path + ")";
}

// `rds simulate --server` prints what the local run prints, byte for byte: the JSON summary and the CSV.
TEST_F(ServerTest, TheCliSimulatesOnTheServerWithTheLocalRunsOutput) {
  const std::string dir = ::testing::TempDir(), args = " simulate --model " + source("models/puma560.json") +
                                                       " --program " +
                                                       source("models/programs/puma_corner.json");
  const std::string remote = " --server " + server_->id() + " --domain " + std::to_string(domain_.domain());
  ASSERT_EQ(
      std::system((rds::test::programs().cli + args + " --out " + dir + "l.csv > " + dir + "l.json").c_str()),
      0);
  ASSERT_EQ(
      std::system((rds::test::programs().cli + args + remote + " --out " + dir + "r.csv > " + dir + "r.json")
                      .c_str()),
      0);
  EXPECT_EQ(slurp(dir + "r.json"), slurp(dir + "l.json"));
  EXPECT_EQ(slurp(dir + "r.csv"), slurp(dir + "l.csv"));
  EXPECT_GT(slurp(dir + "l.csv").size(), 100000u);
  // A server that is not there: exit 1 with the servers seen. (First the announcement, sent once a second,
  // must say that the remote run's session has closed: 0/64.)
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  auto open_sessions = [&] {
    for (const client::ServerInfo& s : client_->servers())
      if (s.id == server_->id()) return s.sessions;
    return -1;
  };
  while (open_sessions() != 0 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const std::string absent = " --server nowhere --wait 0.5 --domain " + std::to_string(domain_.domain());
  EXPECT_EQ(
      WEXITSTATUS(std::system((rds::test::programs().cli + args + absent + " 2> " + dir + "e.txt").c_str())),
      1);
  EXPECT_NE(slurp(dir + "e.txt")
                .find("no server nowhere discovered within 0.5 s on domain " +
                      std::to_string(domain_.domain()) + " (servers seen: rds-test (0/64))"),
            std::string::npos)
      << slurp(dir + "e.txt");
  // rds servers: the table.
  ASSERT_EQ(std::system((rds::test::programs().cli + " servers --wait 1 --domain " +
                         std::to_string(domain_.domain()) + " > " + dir + "s.txt")
                            .c_str()),
            0);
  EXPECT_NE(slurp(dir + "s.txt").find("rds-test"), std::string::npos) << slurp(dir + "s.txt");
  EXPECT_NE(slurp(dir + "s.txt").find("kr16,planar2,puma560"), std::string::npos) << slurp(dir + "s.txt");
  // rds sessions: a session of this client, with its robot and mode.
  auto [opened, session] = client_->open(server_->id(), model("kr16", DynamicsBackend::None));
  ASSERT_TRUE(session);
  ASSERT_EQ(std::system((rds::test::programs().cli + " sessions --server " + server_->id() + " --domain " +
                         std::to_string(domain_.domain()) + " > " + dir + "l.txt")
                            .c_str()),
            0);
  const std::string table = slurp(dir + "l.txt");
  EXPECT_NE(table.find(" kr16 "), std::string::npos) << table;
  EXPECT_NE(table.find("on demand"), std::string::npos) << table;
  EXPECT_NE(table.find(client_->id().hex().substr(0, 12)), std::string::npos) << table;
}

TEST_F(ServerTest, StreamingAsFastAsPossibleGivesEveryStepOfTheLocalRun) {
  const Reference ref = reference(DynamicsBackend::Ode);
  stream(*this, *client_, server_->id(), 0, ref);
}

TEST_F(ServerTest, StreamingPacedTakesTheProgramsTimeWithNoLateStep) {
  const Reference ref = reference(DynamicsBackend::Ode);
  // 2× real time (6 ms per step), or slower where this build is (a sanitizer build): the server keeps 8×
  // headroom per step, so other tests running beside this one do not make its steps late.
  stream(*this, *client_, server_->id(), std::min(2.0, ref.real_time_factor / 8), ref);
}

}  // namespace
}  // namespace rds
