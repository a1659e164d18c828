// What a plant network does to a server: other clients' sessions, a full server, unknown or malformed
// requests, clients that die or go silent, a server stopped or killed under its clients.
#include <gtest/gtest.h>

#include "idl/endpoints.hpp"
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

TEST_F(ServerTest, OnlyTheOwnerDrivesASession) {
  auto [r, mine] = client_->open(server_->id(), model("puma560", DynamicsBackend::None));
  ASSERT_TRUE(mine);
  ASSERT_EQ(mine->set_initial_position(home()).status, RrsStatus::Ok);
  auto other = connect();
  ASSERT_TRUE(other);
  client::RemoteSession theirs(*other, server_->id(), mine->id(), 6);
  for (int32_t service :
       {rds_wire_GET_NEXT_STEP, rds_wire_GET_MESSAGE, rds_wire_GET_RCS_DATA, rds_wire_TERMINATE}) {
    Call c;
    c.service = service;
    const Reply refused = theirs.call(c);
    EXPECT_EQ(refused.status, RrsStatus::NotOwner) << wire::service_name(service);
    EXPECT_NE(refused.text.find("belongs to another client"), std::string::npos) << refused.text;
  }
  EXPECT_EQ(mine->get_next_step().status, RrsStatus::FinalStep);  // untouched: still mine, still at rest
  // Anyone may list the sessions, with their owners.
  const Reply list = other->list_sessions(server_->id());
  ASSERT_EQ(list.sessions.size(), 1u);
  EXPECT_EQ(list.sessions[0].owner, client_->id());
  EXPECT_EQ(list.sessions[0].steps, 1u);
  theirs.terminate();  // (refused too: the session is mine)
  EXPECT_EQ(mine->get_next_step().status, RrsStatus::FinalStep);
}

TEST_F(ServerTest, UnknownSessionsModelsAndServicesAreRefusedWithTheirCode) {
  client::RemoteSession ghost(*client_, server_->id(), 987654, 6);
  EXPECT_EQ(ghost.get_next_step().status, RrsStatus::UnknownSession);
  auto [unknown, none] = client_->open(server_->id(), model("abb_irb6700"));
  EXPECT_EQ(unknown.status, RrsStatus::UnknownModel);
  EXPECT_NE(unknown.text.find("puma560"), std::string::npos) << unknown.text;  // the list offered
  auto [escape, none2] = client_->open(server_->id(), model("../CMakeLists"));
  EXPECT_EQ(escape.status, RrsStatus::UnknownModel);
  EXPECT_NE(escape.text.find("is not a model name"), std::string::npos) << escape.text;
  // A name with a line break is quoted escaped: a reply text is one line (the wire fuzzer's finding,
  // tests/fuzz/regressions/wire/model_name_line_break.bin).
  auto [broken, none3] = client_->open(server_->id(), model("p\nma560"));
  EXPECT_EQ(broken.status, RrsStatus::UnknownModel);
  EXPECT_EQ(broken.text.find('\n'), std::string::npos) << broken.text;
  EXPECT_NE(broken.text.find("\"p\\nma560\" is not a model name"), std::string::npos) << broken.text;
  client::Client::Open both = model("puma560");
  both.model_json = "{}";
  EXPECT_EQ(client_->open(server_->id(), both).first.status, RrsStatus::InvalidArgument);
  client::Client::Open huge;
  huge.model_json = "{\"name\": \"" + std::string(1536 * 1024, 'x') + "\"}";  // 1.5 MiB of machine data
  const Reply big = client_->open(server_->id(), huge).first;
  EXPECT_EQ(big.status, RrsStatus::InvalidArgument);
  EXPECT_EQ(big.text, "INITIALIZE: model_json is larger than 1 MiB");
  client::Client::Open bad_options = model("puma560");
  bad_options.options.substep_max = -1;
  const Reply opts = client_->open(server_->id(), bad_options).first;
  EXPECT_EQ(opts.status, RrsStatus::InvalidArgument);
  EXPECT_NE(opts.text.find("INITIALIZE: substep_max: "), std::string::npos) << opts.text;
  auto [r, s] = client_->open(server_->id(), model("puma560", DynamicsBackend::None));
  ASSERT_TRUE(s);
  Call unknown_service;
  unknown_service.service = 9999;
  const Reply u = s->call(unknown_service);
  EXPECT_EQ(u.status, RrsStatus::BadRequest);
  EXPECT_EQ(u.text, "service: unknown service 9999");
  Call bad_motion;
  bad_motion.service = rds_wire_SET_MOTION;
  bad_motion.motion.type = static_cast<MotionType>(42);
  const Reply b = s->call(bad_motion);
  EXPECT_EQ(b.status, RrsStatus::BadRequest);
  EXPECT_NE(b.text.find("motion.type: must be in [0, 3] (got 42)"), std::string::npos) << b.text;
  // Non-finite values reach the session, which refuses them as in process.
  VecX q = home();
  q[2] = std::nan("");
  const Reply n = s->set_initial_position(q);
  EXPECT_EQ(n.status, RrsStatus::InvalidArgument);
  EXPECT_EQ(n.code, 209);
  EXPECT_EQ(s->set_initial_position(home()).status, RrsStatus::Ok);  // and the session goes on
}

// A peer that sends requests but never reads replies (a broken or hostile client, written with the bare
// Cyclone API): the server answers into the void without stalling anyone else.
TEST_F(ServerTest, ARequesterWithoutAReplyReaderDoesNotStallTheOthers) {
  auto [r, s] = client_->open(server_->id(), model("puma560", DynamicsBackend::None));
  ASSERT_TRUE(s);
  ASSERT_EQ(s->set_initial_position(home()).status, RrsStatus::Ok);
  dds::Entity pp(dds_create_participant(domain_.domain(), nullptr, nullptr));
  ASSERT_TRUE(pp);
  auto topics = wire::make_topics(pp.get());
  ASSERT_TRUE(topics.ok());
  dds::Entity writer(
      dds_create_writer(pp.get(), topics.value().request.get(), wire::request_qos().get(), nullptr));
  ASSERT_TRUE(writer);
  const auto t_match = Clock::now();
  dds_publication_matched_status_t m{};
  while ((dds_get_publication_matched_status(writer.get(), &m), m.current_count == 0) && since(t_match) < 10)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const auto t0 = Clock::now();
  for (int k = 0; k < 200; ++k) {
    Call c;
    c.client = {0x1234, static_cast<uint64_t>(k % 4)};  // four fake clients
    c.seq = k;
    c.server_id = server_->id();
    c.session = 424242;
    c.service = rds_wire_GET_NEXT_STEP;
    wire::EncodedCall e;
    wire::encode(c, e);
    ASSERT_EQ(dds_write(writer.get(), &e.sample), 0);
  }
  // Meanwhile a real client's calls go through at their usual speed.
  double worst = 0;
  for (int k = 0; k < 50; ++k) {
    const auto t = Clock::now();
    ASSERT_GE(static_cast<int>(s->get_next_step().status), 0);
    worst = std::max(worst, since(t));
  }
  EXPECT_LT(worst, 0.5) << "a call waited behind the unanswerable requests";
  // ... and the server is done with them: it stops at once (waiting 100 ms for each of the 200 replies would
  // keep its dispatcher busy for 20 s).
  EXPECT_EQ(server_->stop(), 0);
  EXPECT_LT(server_->last_stop_s(), 1.0);
  EXPECT_LT(since(t0), 3.0);
}

class FullServerTest : public ServerTest {
  std::vector<std::string> server_args() const override { return {"--capacity", "2"}; }
};

TEST_F(FullServerTest, AFullServerRefusesTheNextSessionAndTakesOneWhenASlotIsFree) {
  auto [r1, s1] = client_->open(server_->id(), model("puma560", DynamicsBackend::None));
  auto [r2, s2] = client_->open(server_->id(), model("kr16", DynamicsBackend::None));
  ASSERT_TRUE(s1 && s2);
  auto [r3, s3] = client_->open(server_->id(), model("puma560", DynamicsBackend::None));
  EXPECT_EQ(r3.status, RrsStatus::ServerFull);
  EXPECT_NE(r3.text.find("capacity"), std::string::npos) << r3.text;
  EXPECT_FALSE(s3);
  ASSERT_EQ(s1->terminate().status, RrsStatus::Ok);
  auto [r4, s4] = client_->open(server_->id(), model("puma560", DynamicsBackend::None));
  EXPECT_EQ(r4.status, RrsStatus::Ok) << r4.text;
}

int sessions_of_others(client::Client& c, const std::string& server) {
  const Reply list = c.list_sessions(server);
  int n = 0;
  for (const auto& s : list.sessions) n += s.owner != c.id();
  return n;
}

TEST_F(ServerTest, AKilledClientsSessionsAreReclaimed) {
  const pid_t child =
      test::spawn({rds::test::programs().test_client, std::to_string(domain_.domain()), server_->id(), "3"});
  const auto t0 = Clock::now();
  while (sessions_of_others(*client_, server_->id()) < 3 && since(t0) < 20)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(sessions_of_others(*client_, server_->id()), 3);
  auto [r, mine] = client_->open(server_->id(), model("puma560", DynamicsBackend::None));
  ASSERT_TRUE(mine);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  const auto killed = Clock::now();
  while (sessions_of_others(*client_, server_->id()) > 0 && since(killed) < 15)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const double reclaimed_after = since(killed);
  EXPECT_EQ(sessions_of_others(*client_, server_->id()), 0);
  EXPECT_LT(reclaimed_after,
            5.0);  // the 1.5 s liveliness lease / 2 s participant lease, not the reclaim time
  ASSERT_EQ(mine->set_initial_position(home()).status, RrsStatus::Ok);  // ours is untouched
  std::printf("reclaimed %.2f s after the SIGKILL\n", reclaimed_after);
}

class QuickReclaimTest : public ServerTest {
  std::vector<std::string> server_args() const override { return {"--reclaim", "1"}; }
};

TEST_F(QuickReclaimTest, ASilentClientLosesItsSessions) {
  auto [r, s] = client_->open(server_->id(), model("puma560", DynamicsBackend::None));
  ASSERT_TRUE(s);
  ASSERT_EQ(s->set_initial_position(home()).status, RrsStatus::Ok);
  std::this_thread::sleep_for(std::chrono::milliseconds(3000));  // silent for 3 reclaim times
  const Reply late = s->get_next_step();
  EXPECT_EQ(late.status, RrsStatus::UnknownSession) << late.text;
}

TEST_F(ServerTest, SigtermWithSessionsOpenExitsCleanlyAndTellsTheClients) {
  std::vector<std::unique_ptr<client::RemoteSession>> open;
  for (int k = 0; k < 3; ++k) {
    auto [r, s] = client_->open(server_->id(), model("puma560", DynamicsBackend::Ode));
    ASSERT_TRUE(s) << r.text;
    ASSERT_EQ(s->set_initial_position(home()).status, RrsStatus::Ok);
    open.push_back(std::move(s));
  }
  // A call in flight while the server stops gets a reply, not a hang.
  std::future<Reply> in_flight = open[0]->get_next_step_async();
  const int status = server_->stop(5);
  EXPECT_EQ(status, 0);
  EXPECT_LT(server_->last_stop_s(), 1.0);
  ASSERT_EQ(in_flight.wait_for(std::chrono::seconds(5)), std::future_status::ready);
  const RrsStatus st = in_flight.get().status;
  EXPECT_TRUE(st == RrsStatus::FinalStep || st == RrsStatus::ShuttingDown) << to_string(st);
  // The announcement is withdrawn: the server drops out of the list, later calls fail at once.
  const auto t0 = Clock::now();
  while (client_->pick_server(server_->id()) && since(t0) < 5)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(client_->pick_server(server_->id()));
  const auto t1 = Clock::now();
  const Reply after = open[1]->get_next_step();
  EXPECT_EQ(after.status, RrsStatus::ShuttingDown) << after.text;
  EXPECT_LT(since(t1), 0.5);
}

TEST_F(ServerTest, AKilledServerGivesItsClientsTheLostServerCodeWithinTheirTimeout) {
  auto [r, s] = client_->open(server_->id(), model("puma560", DynamicsBackend::None));
  ASSERT_TRUE(s);
  ASSERT_EQ(s->set_initial_position(home()).status, RrsStatus::Ok);
  server_->kill_hard();
  const auto t0 = Clock::now();
  Call step;
  step.service = rds_wire_GET_NEXT_STEP;
  const Reply lost = s->call(step, 4.0);
  const double waited = since(t0);
  EXPECT_EQ(lost.status, RrsStatus::ServerLost) << lost.text;
  EXPECT_LT(waited, 4.5);
  // Once it is known gone, calls fail at once.
  const auto t1 = Clock::now();
  EXPECT_EQ(s->call(step, 4.0).status, RrsStatus::ServerLost);
  EXPECT_LT(since(t1), 0.1);
}

}  // namespace
}  // namespace rds
