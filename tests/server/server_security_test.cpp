// rds-server with DDS Security (docs/security.md), against the PKI scripts/make-pki.sh makes: a secure client
// runs the RRS services and a stream as in process; a participant without a certificate, with one of another
// CA, or whose permissions do not grant the RRS topics gets no server and no state sample; a client cannot
// drive another's session by copying its id; and the packets of a secure run carry no joint value in clear.
// Each other identity is a probe process of its own (rds_secure_probe): Cyclone 0.10 holds one identity per
// domain in a process.
#include <arpa/inet.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <netinet/udp.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <future>
#include <set>
#include <sstream>

#include "client_cpp/client/job_queue.hpp"
#include "sim/model/load_model.hpp"
#include "sim/rcs/program_json.hpp"
#include "tests/fixtures/build_paths.hpp"
#include "tests/server/server_fixture.hpp"
#include "tests/server/test_pki.hpp"

namespace rds {
namespace {

using Clock = std::chrono::steady_clock;
using test::since;

std::string source(const std::string& rel) {
  return rds::test::source_dir() + "/" + rel;
}

using test::identity;

// A child process's exit status and its standard output.
std::pair<int, std::string> run(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return {-1, ""};
  char buf[512];
  while (fgets(buf, sizeof buf, p)) out += buf;
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

class SecureServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_LE(domain_.domain(), 230) << "Cyclone 0.10 secures domains 0..230 only";
    std::vector<std::string> args{"--secure", identity("server")};
    args.insert(args.end(), extra_args_.begin(), extra_args_.end());
    server_ = std::make_unique<test::ServerProcess>(domain_.domain(), "rds-secure", args);
    auto c = client::Client::connect({domain_.domain(), 10, identity("client_a")});
    ASSERT_TRUE(c.ok()) << c.error();
    client_ = std::move(c).value();
    ASSERT_TRUE(client_->wait_for_server(server_->id(), 20)) << "the secure server was not discovered";
  }
  std::string probe(const std::string& config, const std::string& args) const {
    return rds::test::programs().secure_probe + " " + std::to_string(domain_.domain()) + " " +
           (config == "-" ? "-" : identity(config)) + " " + args + " 2>/dev/null";
  }
  std::unique_ptr<client::RemoteSession> open_puma(DynamicsBackend dynamics = DynamicsBackend::None) {
    client::Client::Open o;
    o.model_name = "puma560";
    o.options.dynamics = dynamics;
    auto [r, s] = client_->open(server_->id(), o);
    EXPECT_TRUE(s) << r.text;
    return std::move(s);
  }
  std::vector<std::string> extra_args_;
  test::DomainLock domain_;
  std::unique_ptr<test::ServerProcess> server_;
  std::unique_ptr<client::Client> client_;
};

// With a job queue.
class SecureJobServerTest : public SecureServerTest {
 protected:
  void SetUp() override {
    data_ = "/tmp/rds-secure-jobs-" + std::to_string(getpid());
    std::filesystem::remove_all(data_);
    std::filesystem::create_directories(data_);
    extra_args_ = {"--data", data_};
    SecureServerTest::SetUp();
  }
  void TearDown() override {
    server_.reset();
    std::filesystem::remove_all(data_);
  }
  std::string data_;
};

TEST_F(SecureJobServerTest, AJobBelongsToTheAuthenticatedIdentityAndNoOtherSeesIt) {
  // The identity the request claims is not the one it authenticated as: the job is the authenticated one's.
  client::JobQueue q(*client_, server_->id(), "client_b");
  const std::string spec = R"({"format": "rds-iso9283/1", "model": "puma560", "rated": {"vel_cp": 0.3},
      "tests": ["line"], "cube": {"centre_m": [0.655, 0, 0], "side_m": 0.357}, "conditions": {"speed_pct": [100],
      "load_pct": [100], "planner": ["smooth"], "flyby": ["exact"], "dynamics": ["none"]},
      "measurement": {"trace": "ipo"}})";
  const client::Reply r = q.submit(spec, "line.json");
  ASSERT_EQ(r.status, RrsStatus::Ok) << r.text;
  const int64_t id = r.jobs.front().id;
  EXPECT_EQ(r.jobs.front().owner, "client_a");
  // client_b (its own process) sees no job, even asking for every owner's, and cannot read this one.
  const std::string as_b = " --server " + server_->id() + " --domain " + std::to_string(domain_.domain()) +
                           " --secure " + identity("client_b");
  const auto [list_rc, list] = run(rds::test::programs().cli + " job list --all" + as_b + " 2>&1");
  EXPECT_EQ(list_rc, 0) << list;
  EXPECT_EQ(list.find("line.json"), std::string::npos) << list;
  const auto [status_rc, status] =
      run(rds::test::programs().cli + " job status " + std::to_string(id) + as_b + " 2>&1");
  EXPECT_NE(status_rc, 0) << status;
  // client_a lists it.
  const client::Reply mine = q.list(true);
  ASSERT_EQ(mine.status, RrsStatus::Ok) << mine.text;
  ASSERT_EQ(mine.jobs.size(), 1u);
  EXPECT_EQ(mine.jobs.front().id, id);
}

TEST_F(SecureServerTest, ASecureClientRunsTheProgramAsInProcessOnDemandAndStreamed) {
  // On demand, the way `rds simulate --server` runs it: the CLI's trace is the local run's, byte for byte.
  const std::string out = "/tmp/rds-secure-" + std::to_string(getpid());
  const std::string common = " --model " + source("models/puma560.json") + " --program " +
                             source("models/programs/puma_corner.json");
  const auto [remote_rc, remote] = run(rds::test::programs().cli + " simulate" + common + " --server " +
                                       server_->id() + " --domain " + std::to_string(domain_.domain()) +
                                       " --secure " + identity("client_b") + " --out " + out + "_remote.csv");
  ASSERT_EQ(remote_rc, 0) << remote;
  const auto [local_rc, local] =
      run(rds::test::programs().cli + " simulate" + common + " --out " + out + "_local.csv");
  ASSERT_EQ(local_rc, 0) << local;
  EXPECT_EQ(run("cmp " + out + "_remote.csv " + out + "_local.csv").first, 0)
      << "the secure run's trace differs";
  // Streamed to this client's subscription: every step, then the end.
  const RobotModelPtr puma = load_model_file(source("models/puma560.json")).value();
  const Program program = load_program(source("models/programs/puma_corner.json"), *puma).value();
  auto s = open_puma();
  auto sub = client_->subscribe(server_->id(), s->id());
  ASSERT_TRUE(sub->wait_matched(10));
  // At half real time: the reader keeps up (a keep-last reader that falls 64 steps behind loses the oldest).
  // At real time, under ASan beside the job-queue kill test, a run lost 6 of 364 samples: decrypting and
  // acknowledging fell 0.77 s behind there.
  ASSERT_EQ(s->start_stream(program, RunSetup{}, 0.5).status, RrsStatus::Ok);
  uint64_t samples = 0;
  std::optional<client::StateSample> end;
  while (auto got = sub->next(10)) {
    samples++;
    if (got->stream_status != 0) {
      end = got;
      break;
    }
  }
  ASSERT_TRUE(end);
  EXPECT_EQ(end->stream_status, 1) << end->stopped;
  EXPECT_EQ(end->step, samples);
  EXPECT_EQ(s->terminate().status, RrsStatus::Ok);
}

TEST_F(SecureServerTest, NoCertificateAnotherCaOrNoRrsPermissionGetsNoServerAndNoStateSample) {
  // A stream runs all along (pace 1, about 4 s), written to this client's partition.
  const RobotModelPtr puma = load_model_file(source("models/puma560.json")).value();
  const Program program = load_program(source("models/programs/puma_corner.json"), *puma).value();
  auto s = open_puma(DynamicsBackend::Ode);
  auto mine = client_->subscribe(server_->id(), s->id());
  ASSERT_TRUE(mine->wait_matched(10));
  ASSERT_EQ(s->start_stream(program, RunSetup{}, 1).status, RrsStatus::Ok);
  std::vector<std::future<std::pair<int, std::string>>> probes;
  for (const char* who : {"-", "intruder", "norrs"}) {
    probes.push_back(std::async(std::launch::async, [=, this] { return run(probe(who, "state 3")); }));
    probes.push_back(std::async(std::launch::async,
                                [=, this] { return run(probe(who, "discover " + server_->id() + " 3")); }));
  }
  uint64_t seen = 0;
  while (auto got = mine->next(10)) {
    seen++;
    if (got->stream_status != 0) break;
  }
  EXPECT_GT(seen, 300u) << "this client's own stream";
  const char* names[] = {"no certificate", "another CA", "no RRS permission"};
  for (int k = 0; k < 3; ++k) {
    const auto [state_rc, state] = probes[2 * k].get();
    const auto [found_rc, found] = probes[2 * k + 1].get();
    EXPECT_EQ(state_rc, 0) << names[k] << ": " << state;
    EXPECT_EQ(state.rfind("state samples: 0 ", 0), 0u) << names[k] << ": " << state;
    if (k < 2) {
      EXPECT_EQ(found_rc, 3) << names[k] << ": " << found;  // its participant is made, and matches nothing
      EXPECT_EQ(found, "none\n") << names[k];
    } else {  // refused by its own access control: it may not even make the request topic
      EXPECT_EQ(found_rc, 4) << found;
      EXPECT_NE(found.find("rds_request: Not Allowed By Security"), std::string::npos) << found;
    }
  }
}

TEST_F(SecureServerTest, AClientCannotDriveAnothersSessionByCopyingItsIdNorListIt) {
  auto s = open_puma();
  ASSERT_EQ(s->set_initial_position(test::puma_start()).status, RrsStatus::Ok);
  const dds::Guid me = client_->id();
  char hi[20], lo[20];
  std::snprintf(hi, sizeof hi, "%llx", static_cast<unsigned long long>(me.hi));
  std::snprintf(lo, sizeof lo, "%llx", static_cast<unsigned long long>(me.lo));
  const auto [rc, out] =
      run(probe("client_b", "hijack " + server_->id() + " " + hi + " " + lo + " " + std::to_string(s->id())));
  ASSERT_EQ(rc, 0) << out;
  // In this client's name: dropped, no reply to anyone. In its own name: answered, "not the owner". Its
  // LIST_SESSIONS shows none of this identity's sessions.
  EXPECT_EQ(out, "replies to the copied id: 0, to its own id: not owner, sessions listed: 0\n");
  const client::Reply list = client_->list_sessions(server_->id());
  ASSERT_EQ(list.sessions.size(), 1u);
  EXPECT_EQ(list.sessions[0].steps, 0u) << "a copied id drove the session";
  EXPECT_GE(static_cast<int>(s->get_next_step().status), 0);  // its owner still does
}

// Every UDP payload on lo to or from the domain's ports (7400 + 250·domain + [0, 250)), until stopped.
class LoopbackCapture {
 public:
  explicit LoopbackCapture(int domain) : lo_port_(7400 + 250 * domain) {
    fd_ = socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    if (fd_ < 0) return;
    sockaddr_ll at{};
    at.sll_family = AF_PACKET;
    at.sll_protocol = htons(ETH_P_ALL);
    at.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    timeval tv{0, 100000};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    // A run is ~1 000 packets in bursts; the default buffer (~200 KiB) overflowed in a loaded CI run (204 of
    // 264 plain values seen). As root the buffer may be forced past rmem_max; drops() says if it still was
    // not enough.
    const int buffer = 64 << 20;
    if (setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &buffer, sizeof buffer) != 0)
      setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buffer, sizeof buffer);
    if (bind(fd_, reinterpret_cast<sockaddr*>(&at), sizeof at) != 0) {
      close(fd_);
      fd_ = -1;
      return;
    }
    thread_ = std::thread([this] { loop(); });
  }
  ~LoopbackCapture() { stop(); }
  bool ok() const { return fd_ >= 0; }
  std::string stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) {
      tpacket_stats stats{};
      socklen_t len = sizeof stats;
      if (getsockopt(fd_, SOL_PACKET, PACKET_STATISTICS, &stats, &len) == 0) drops_ = stats.tp_drops;
      close(fd_), fd_ = -1;
    }
    return bytes_;
  }
  size_t packets() const { return packets_; }
  // Frames the kernel dropped for a full buffer: a dropped frame's values were never looked at.
  size_t drops() const { return drops_; }

 private:
  void loop() {
    std::vector<unsigned char> frame(1 << 16);
    while (!stop_) {
      sockaddr_ll from{};
      socklen_t from_len = sizeof from;
      const ssize_t n =
          recvfrom(fd_, frame.data(), frame.size(), 0, reinterpret_cast<sockaddr*>(&from), &from_len);
      // lo shows each packet twice, going out and coming in: one copy is enough.
      if (from.sll_pkttype == PACKET_OUTGOING) continue;
      if (n < static_cast<ssize_t>(sizeof(ether_header) + sizeof(iphdr) + sizeof(udphdr))) continue;
      // (Copied out: the headers in a frame are not aligned for their structs.)
      ether_header eth;
      iphdr ip;
      udphdr udp;
      std::memcpy(&eth, frame.data(), sizeof eth);
      if (ntohs(eth.ether_type) != ETHERTYPE_IP) continue;
      std::memcpy(&ip, frame.data() + sizeof eth, sizeof ip);
      if (ip.protocol != IPPROTO_UDP) continue;
      const size_t udp_at = sizeof eth + 4 * ip.ihl;
      if (static_cast<size_t>(n) < udp_at + sizeof udp) continue;
      std::memcpy(&udp, frame.data() + udp_at, sizeof udp);
      const int src = ntohs(udp.source), dst = ntohs(udp.dest);
      auto ours = [&](int port) { return port >= lo_port_ && port < lo_port_ + 250; };
      if (!ours(src) && !ours(dst)) continue;
      packets_++;
      bytes_.append(reinterpret_cast<const char*>(frame.data() + udp_at + sizeof(udphdr)),
                    static_cast<size_t>(n) - udp_at - sizeof(udphdr));
    }
  }
  int lo_port_, fd_ = -1;
  size_t drops_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::string bytes_;
  std::atomic<size_t> packets_{0};
};

// The joint values a probe's run carried (its hex floats).
std::set<double> values_of(const std::string& line) {
  std::set<double> values;
  std::istringstream in(line);
  for (std::string word; in >> word;) values.insert(std::strtod(word.c_str(), nullptr));
  return values;
}

// How many of `values` appear in `bytes` as IEEE doubles, little-endian (as XCDR1 on x86 carries them).
size_t found_in(const std::string& bytes, const std::set<double>& values) {
  size_t n = 0;
  for (const double v : values) {
    char le[8];
    std::memcpy(le, &v, 8);
    n += bytes.find(std::string(le, 8)) != std::string::npos;
  }
  return n;
}

TEST_F(SecureServerTest, ThePacketsOfASecureRunCarryNoJointValueInClearAndThoseOfAPlainOneDo) {
  // Each run is a probe process (a process with a secure participant may have no plain one, even on another
  // domain: Cyclone 0.10's access control is the process's); this one captures.
  LoopbackCapture secure_wire(domain_.domain());
  if (!secure_wire.ok()) GTEST_SKIP() << "a raw socket on lo needs CAP_NET_RAW (CI runs as root)";
  const auto [secure_rc, secure_out] = run(probe("client_b", "run " + server_->id()));
  const std::string secure_bytes = secure_wire.stop();
  ASSERT_EQ(secure_rc, 0) << secure_out;
  const std::set<double> secure_values = values_of(secure_out);
  ASSERT_GT(secure_values.size(), 100u);
  // The control: the same run on a plain server, captured the same way; its values must show, or the check
  // above would prove nothing.
  test::DomainLock plain_domain;
  test::ServerProcess plain(plain_domain.domain(), "rds-plain");
  LoopbackCapture plain_wire(plain_domain.domain());
  const auto [plain_rc, plain_out] = run(rds::test::programs().secure_probe + " " +
                                         std::to_string(plain_domain.domain()) + " - run " + plain.id());
  const std::string plain_bytes = plain_wire.stop();
  ASSERT_EQ(plain_rc, 0) << plain_out;
  const std::set<double> plain_values = values_of(plain_out);
  const size_t in_secure = found_in(secure_bytes, secure_values),
               in_plain = found_in(plain_bytes, plain_values);
  std::printf(
      "secure: %zu packets (%zu dropped), %zu bytes, %zu of %zu joint values in clear; "
      "plain: %zu packets (%zu dropped), %zu of %zu\n",
      secure_wire.packets(), secure_wire.drops(), secure_bytes.size(), in_secure, secure_values.size(),
      plain_wire.packets(), plain_wire.drops(), in_plain, plain_values.size());
  EXPECT_EQ(secure_wire.drops() + plain_wire.drops(), 0u) << "the capture missed packets";
  EXPECT_GT(secure_bytes.size(), 100000u) << "the capture saw the secure run";
  EXPECT_EQ(in_secure, 0u);
  EXPECT_GT(in_plain, plain_values.size() * 9 / 10);
}

}  // namespace
}  // namespace rds
