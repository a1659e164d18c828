// A second DDS vendor on the wire: rds-fastdds (client_cpp/fastdds), built on eProsima Fast DDS from the same
// idl/rds.idl, against a real rds-server on Cyclone DDS. It discovers the server, opens a session with the
// model document sent inline (large enough to be fragmented), runs a program by GET_NEXT_STEP or streamed
// by the server, and reads the session's state stream; each trace must be the in-process run's, byte for
// byte (`rds simulate` without a server).
#include <filesystem>
#include <fstream>

#include "idl/endpoints.hpp"
#include "idl/wire_convert.hpp"
#include "tests/cli/cli_run.hpp"
#include "tests/fixtures/build_paths.hpp"
#include "tests/server/server_fixture.hpp"
#include "tests/server/test_pki.hpp"

namespace rds {
namespace {

std::string source(const std::string& rel) {
  return rds::test::source_dir() + "/" + rel;
}

class FastDdsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/rds-fastdds-" + std::to_string(getpid());
    std::filesystem::create_directories(dir_);
    server_ = std::make_unique<test::ServerProcess>(domain_.domain(), "rds-fastdds-test", server_args_);
  }
  void TearDown() override {
    server_.reset();
    std::filesystem::remove_all(dir_);
  }
  CliRun fastdds(const std::string& args) const {
    return run_program(rds::test::programs().fastdds, args + " --domain " + std::to_string(domain_.domain()));
  }
  // The in-process trace of the program: `rds simulate` with no server.
  std::string local_trace(const std::string& program) const {
    const std::string csv = dir_ + "/local.csv";
    const CliRun r =
        run_program(rds::test::programs().cli,
                    "simulate --model models/puma560.json --program " + program + " --out " + csv);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return slurp(csv);
  }
  // The Puma 560's model document padded to over 64 KiB with trailing blanks (still the same JSON): the
  // INITIALIZE request that carries it is sent in fragments.
  std::string padded_model() const {
    const std::string path = dir_ + "/puma560_padded.json";
    std::ofstream(path) << slurp(source("models/puma560.json")) << std::string(96 << 10, ' ') << "\n";
    return path;
  }
  std::vector<std::string> server_args_;
  test::DomainLock domain_;
  std::unique_ptr<test::ServerProcess> server_;
  std::string dir_;
};

// rds-server with DDS Security (docs/security.md): Fast DDS's builtin plugins against Cyclone's.
class SecureFastDdsTest : public FastDdsTest {
 protected:
  void SetUp() override {
    ASSERT_LE(domain_.domain(), 230) << "Cyclone 0.10 secures domains 0..230 only";
    server_args_ = {"--secure", test::identity("server")};
    FastDdsTest::SetUp();
  }
};

TEST_F(FastDdsTest, TheServerIsDiscoveredByItsAnnouncement) {
  const CliRun r = fastdds("servers --wait 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json servers = r.json();
  ASSERT_EQ(servers.size(), 1u) << r.out;
  EXPECT_EQ(servers[0]["id"], server_->id());
  EXPECT_EQ(servers[0]["pid"], server_->pid());
  EXPECT_TRUE(wire::other_wire(server_->id(), servers[0]["version"].get<std::string>()).empty())
      << servers[0]["version"];  // the layout this build speaks
  EXPECT_EQ(servers[0]["sessions"], 0);
  EXPECT_GT(servers[0]["capacity"].get<int>(), 0);
  const auto models = servers[0]["models"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(models.begin(), models.end(), "puma560"), models.end()) << r.out;
}

TEST_F(FastDdsTest, AProgramRunOnDemandHasTheInProcessTraceAndEveryStepOnTheStateStream) {
  const std::string program = "models/programs/puma_corner.json";
  const CliRun r =
      fastdds("simulate --server " + server_->id() + " --model " + padded_model() + " --program " + program +
              " --out " + dir_ + "/replies.csv --state-out " + dir_ + "/state.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["ok"], true);
  EXPECT_EQ(j["terminated"], true);
  EXPECT_EQ(j["mode"], "on demand");
  const std::string local = local_trace(program);
  const size_t rows = static_cast<size_t>(std::count(local.begin(), local.end(), '\n')) - 1;  // (the header)
  EXPECT_EQ(j["steps"], rows);
  EXPECT_EQ(j["state_samples"], rows);
  EXPECT_EQ(j["state_missing"], 0);
  EXPECT_GT(rows, 300u);
  EXPECT_EQ(slurp(dir_ + "/replies.csv"), local)
      << "the trace from the replies differs from the in-process run";
  EXPECT_EQ(slurp(dir_ + "/state.csv"), local) << "the state stream differs from the in-process run";
}

TEST_F(FastDdsTest, AProgramStreamedByTheServerReachesTheFastDdsReaderWhole) {
  // At 4× real time (about 1 s): a keep-last reader that falls 64 steps behind would lose the oldest.
  const std::string program = "models/programs/puma_corner.json";
  const CliRun r =
      fastdds("simulate --stream --pace 4 --server " + server_->id() +
              " --model models/puma560.json --program " + program + " --state-out " + dir_ + "/state.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["mode"], "streamed");
  EXPECT_EQ(j["state_missing"], 0);
  const std::string local = local_trace(program);
  EXPECT_EQ(slurp(dir_ + "/state.csv"), local) << "the streamed steps differ from the in-process run";
  const CliRun here =
      run_program(rds::test::programs().cli, "simulate --model models/puma560.json --program " + program);
  ASSERT_EQ(here.exit_code, 0) << here.err;
  EXPECT_EQ(j["cycle_time_s"], here.json()["cycle_time_s"]);
}

TEST_F(FastDdsTest, AServerNotThereIsNamedWithTheServersThatAre) {
  const CliRun r = fastdds(
      "simulate --server nosuch --wait 2 --model models/puma560.json --program "
      "models/programs/puma_corner.json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no server nosuch discovered"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(server_->id()), std::string::npos) << r.err;
}

// The announcement a server built from another idl/rds.idl sends (rds-wire/1), offering more free sessions
// than the real one: no server behind it.
struct OtherWireAnnouncement {
  explicit OtherWireAnnouncement(int domain)
      : participant(dds_create_participant(domain, nullptr, nullptr)),
        topic(dds_create_topic(participant.get(), &rds_wire_Announcement_desc, wire::kAnnounceTopic, nullptr,
                               nullptr)),
        writer(dds_create_writer(participant.get(), topic.get(), wire::announce_qos().get(), nullptr)) {
    rds_wire_Announcement a{};
    wire::copy_text(a.server_id, "old-build");
    wire::copy_text(a.version, "rds-server 0.3 (RRS-I over DDS, rds-wire/1)");
    a.capacity = 1000;
    a.job_workers = -1;
    EXPECT_EQ(dds_write(writer.get(), &a), DDS_RETCODE_OK);
  }
  dds::Entity participant, topic, writer;
};

TEST_F(FastDdsTest, AServerOfAnotherWireLayoutIsNamedAndAutoPassesItBy) {
  OtherWireAnnouncement old(domain_.domain());
  ASSERT_GT(old.writer.get(), 0);
  const std::string domain = " --domain " + std::to_string(domain_.domain()),
                    run = " --wait 3 --model models/puma560.json --program models/programs/puma_corner.json";
  const std::string why = "server old-build speaks \"rds-wire/1\"",
                    ours = "this client " + std::string(wire::kWireVersion);
  // Named: refused at once by both clients, with both layouts (not a time-out of an unanswered INITIALIZE).
  for (const CliRun& r :
       {run_program(rds::test::programs().cli, "simulate --server old-build" + domain + run),
        fastdds("simulate --server old-build" + run)}) {
    EXPECT_EQ(r.exit_code, 1) << r.out;
    std::printf("%s", r.err.c_str());
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(ours), std::string::npos) << r.err;
  }
  // "auto": the server this client can talk to.
  const CliRun cyclone = run_program(rds::test::programs().cli, "simulate --server auto" + domain + run);
  EXPECT_EQ(cyclone.exit_code, 0) << cyclone.err;
  const CliRun fast = fastdds("simulate --server auto" + run);
  ASSERT_EQ(fast.exit_code, 0) << fast.err;
  EXPECT_EQ(fast.json()["server"], server_->id());
}

TEST_F(SecureFastDdsTest, AnAuthenticatedFastDdsClientRunsTheProgramAsInProcess) {
  // Authentication, access control and encryption as the server's governance asks (RTPS signed, the RRS
  // topics and discovery encrypted), with the RRS topics in the partition of client_b, the identity's own.
  const std::string program = "models/programs/puma_corner.json";
  const CliRun r = fastdds("simulate --secure " + test::identity("client_b") + " --server " + server_->id() +
                           " --wait 20 --model models/puma560.json --program " + program + " --out " + dir_ +
                           "/replies.csv --state-out " + dir_ + "/state.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["ok"], true);
  EXPECT_EQ(j["state_missing"], 0);
  const std::string local = local_trace(program);
  EXPECT_EQ(slurp(dir_ + "/replies.csv"), local) << "the secure trace from the replies differs";
  EXPECT_EQ(slurp(dir_ + "/state.csv"), local) << "the secure state stream differs";
}

TEST_F(SecureFastDdsTest, NoIdentityAnotherCaOrNoRrsPermissionFindsNoServer) {
  for (const char* who : {"", "intruder", "norrs"}) {
    const std::string secure = *who ? " --secure " + test::identity(who) : "";
    const CliRun r = fastdds("servers --wait 4" + secure);
    // Refused by the server (no server announced to it), or by Fast DDS's own access control (no reader).
    EXPECT_EQ(r.out.find(server_->id()), std::string::npos) << (*who ? who : "no identity") << ": " << r.out;
    if (r.exit_code == 0) {
      EXPECT_EQ(r.json().size(), 0u) << who << ": " << r.out;
    }
  }
  // The same command with an identity the permissions grant finds it.
  const CliRun granted = fastdds("servers --wait 8 --secure " + test::identity("client_a"));
  ASSERT_EQ(granted.exit_code, 0) << granted.err;
  EXPECT_NE(granted.out.find(server_->id()), std::string::npos) << granted.out;
}

}  // namespace
}  // namespace rds
