// Many clients at once: 16 clients, each with its own DDS participant and thread, drive 4 sessions each
// (one on ODE, three kinematic-only) through a program, interleaved; every session's steps must equal the
// same program run in this process. Sessions never see each other's work. And the load of issue #16: 64
// threads, each with a session of its own, make 10 000 calls each (GET_NEXT_STEP and settings, mixed): none
// fails or goes unanswered, and the server's memory stays flat (docs/reliability.md "Load").
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <thread>

#include "sim/model/load_model.hpp"
#include "sim/rcs/program_json.hpp"
#include "tests/fixtures/build_paths.hpp"
#include "tests/server/server_fixture.hpp"

namespace rds {
namespace {

struct Reference {
  std::vector<StepOutput> steps;
  double cycle_time = 0;
};

Reference local_run(const RobotModelPtr& m, const Program& p, DynamicsBackend d) {
  SessionOptions o;
  o.dynamics = d;
  o.planner = p.settings;
  auto s = Session::initialize(m, o);
  auto run = ProgramRunner::start(*s.value(), p, RunSetup{});
  Reference e;
  StepOutput out;
  while (run.value().next(out)) e.steps.push_back(out);
  e.cycle_time = run.value().result().cycle_time_s;
  return e;
}

using LoadTest = test::ServerTest;
using client::Reply;

TEST_F(LoadTest, SixteenClientsWithFourSessionsEachAllGetTheirOwnRun) {
  const RobotModelPtr m = load_model_file(rds::test::source_dir() + "/models/puma560.json").value();
  Program p = load_program(rds::test::source_dir() + "/models/programs/puma_corner.json", *m).value();
  p.motions.resize(3);  // PTP, LIN, LIN with fly-by: a short program with every kind of step
  const Reference want[2] = {local_run(m, p, DynamicsBackend::None), local_run(m, p, DynamicsBackend::Ode)};
  constexpr int kClients = 16, kSessions = 4;
  std::vector<std::string> failures(kClients);
  std::vector<std::thread> threads;
  for (int c = 0; c < kClients; ++c) {
    threads.emplace_back([&, c] {
      auto client = client::Client::connect({domain_.domain(), 30, {}});
      if (!client.ok() || !client.value()->wait_for_server(server_->id(), 30)) {
        failures[c] = "no connection";
        return;
      }
      std::vector<std::unique_ptr<client::RemoteSession>> sessions;
      std::vector<ProgramRunner> runners;
      std::vector<std::vector<StepOutput>> got(kSessions);
      for (int k = 0; k < kSessions; ++k) {
        client::Client::Open o;
        o.model_name = "puma560";
        o.options.dynamics = k == 0 ? DynamicsBackend::Ode : DynamicsBackend::None;
        o.options.planner = p.settings;
        auto [r, s] = client.value()->open(server_->id(), o);
        if (!s) {
          failures[c] = "open: " + r.text;
          return;
        }
        auto run = ProgramRunner::start(std::make_unique<client::RemotePort>(*s), *m, p.settings.ipo_cycle, p,
                                        RunSetup{});
        if (!run.ok()) {
          failures[c] = run.error();
          return;
        }
        sessions.push_back(std::move(s));
        runners.push_back(std::move(run).value());
      }
      // Round robin over the four: one step of each in turn.
      for (bool more = true; more;) {
        more = false;
        for (int k = 0; k < kSessions; ++k) {
          StepOutput o;
          if (runners[k].next(o)) {
            got[k].push_back(o);
            more = true;
          }
        }
      }
      for (int k = 0; k < kSessions; ++k) {
        const Reference& e = want[k == 0 ? 1 : 0];
        const RunResult& r = runners[k].result();
        if (!r.ok) failures[c] += " session " + std::to_string(k) + " failed: " + r.stopped;
        if (r.cycle_time_s != e.cycle_time) failures[c] += " session " + std::to_string(k) + ": cycle time";
        if (got[k].size() != e.steps.size()) {
          failures[c] += " session " + std::to_string(k) + ": " + std::to_string(got[k].size()) + " steps";
          continue;
        }
        for (size_t j = 0; j < e.steps.size(); ++j)
          if (got[k][j].q_act != e.steps[j].q_act || got[k][j].elapsed_s != e.steps[j].elapsed_s) {
            failures[c] += " session " + std::to_string(k) + ": step " + std::to_string(j) + " differs";
            break;
          }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (int c = 0; c < kClients; ++c) EXPECT_TRUE(failures[c].empty()) << "client " << c << ":" << failures[c];
  EXPECT_EQ(client_->list_sessions(server_->id()).sessions.size(), 0u);  // all closed by their clients
  EXPECT_EQ(server_->stop(), 0) << "the server exits cleanly after the load";
}

using test::rss_bytes;

// Calls per thread: 10 000 (the count); under the sanitizers (scripts/test.sh, CI) 1 000, the same
// mix in a tenth of the time. RDS_LOAD_CALLS overrides it.
int calls_per_thread() {
  if (const char* n = std::getenv("RDS_LOAD_CALLS")) return std::max(100, std::atoi(n));
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return 1000;
#else
  return 10000;
#endif
}

// One thread's calls on its own session: three GET_NEXT_STEPs then a settings call, by turns; every 400th
// call a new PTP target (the last one has long been reached: the arm keeps moving between two poses). As an
// RRS client does, it fetches the messages a step says are queued (GET_MESSAGE) before it goes on.
std::string drive(client::RemoteSession& s, int calls, std::vector<float>& latency_ms,
                  std::atomic<long>& done, int& queued_max) {
  int queued = 0;
  const VecX a = test::puma_start();
  const VecX b = (VecX(6) << 25, 40, -120, 0, 55, 0).finished() * kDegToRad;
  for (int k = 0; k < calls; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    Reply r;
    if (queued > 0) {
      r = s.get_message();
      queued--;
    } else if (k % 400 == 0) {
      Target t;
      t.q = (k / 400) % 2 ? a : b;
      r = s.set_next_target(k / 400 + 1, t);
    } else if (k % 4 != 3) {
      r = s.get_next_step();
    } else {
      switch ((k / 4) % 5) {
        case 0:
          r = s.set_value(rds_wire_SET_OVERRIDE_SPEED, 0.5 + 0.1 * (k % 5));
          break;
        case 1:
          r = s.select_planner(k % 8 < 4 ? ProfileKind::Smooth : ProfileKind::Ramp);
          break;
        case 2:
          r = s.set_value(rds_wire_SET_JOINT_SPEED_FRACTION, 0.8);
          break;
        case 3:
          r = s.select_flyby_mode(k % 3 == 0);
          break;
        default:
          r = s.get_rcs_data("ipo_cycle_s");
          break;
      }
    }
    if (r.service == rds_wire_GET_NEXT_STEP)
      queued = r.step.messages, queued_max = std::max(queued_max, queued);
    latency_ms.push_back(static_cast<float>(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()));
    done++;
    if (static_cast<int>(r.status) < 0)
      return "call " + std::to_string(k) + " (" + wire::service_name(r.service) +
             "): " + std::string(to_string(r.status)) + " " + r.text;
  }
  return {};
}

// Under ASan the server's allocator is ASan's: freed memory waits in a quarantine (256 MiB) before reuse, and
// the resident set would grow by it. Without the quarantine it reuses memory as the server's own does.
class HeavyLoadTest : public test::ServerTest {
  void SetUp() override {
    if (const char* asan = std::getenv("ASAN_OPTIONS"))
      setenv("ASAN_OPTIONS", (std::string(asan) + ":quarantine_size_mb=0").c_str(), 1);
    test::ServerTest::SetUp();
  }
};

TEST_F(HeavyLoadTest, SixtyFourThreadsMakeTheirCallsWithNoErrorNoLostReplyAndFlatMemory) {
  constexpr int kClients = 16, kThreadsPerClient = 4, kThreads = kClients * kThreadsPerClient;
  const int calls = calls_per_thread();
  const VecX home = test::puma_start();
  std::vector<std::unique_ptr<client::Client>> clients;
  for (int c = 0; c < kClients; ++c) {
    clients.push_back(connect(30));
    ASSERT_TRUE(clients.back());
  }
  std::vector<std::unique_ptr<client::RemoteSession>> sessions;
  for (int t = 0; t < kThreads; ++t) {
    // One in eight on ODE, the others kinematic-only: the server's two cores keep up with the callers.
    auto [r, s] = clients[t / kThreadsPerClient]->open(
        server_->id(), model("puma560", t % 8 ? DynamicsBackend::None : DynamicsBackend::Ode), 30);
    ASSERT_TRUE(s) << r.text;
    ASSERT_EQ(s->set_initial_position(home).status, RrsStatus::Ok);
    sessions.push_back(std::move(s));
  }
  // Warm-up: every thread's first 800 calls (two motions, each setting): the sessions' buffers, the arenas
  // of the server's threads and Cyclone's caches reach their working size. Their RSS is reported, not judged.
  const double rss_before = rss_bytes(server_->pid());
  {
    std::atomic<long> warm{0};
    std::vector<std::thread> threads;
    std::vector<std::string> failures(kThreads);
    for (int t = 0; t < kThreads; ++t)
      threads.emplace_back([&, t] {
        std::vector<float> ignored;
        int queued = 0;
        failures[t] = drive(*sessions[t], 800, ignored, warm, queued);
      });
    for (std::thread& t : threads) t.join();
    for (int t = 0; t < kThreads; ++t)
      ASSERT_TRUE(failures[t].empty()) << "warm-up, thread " << t << ": " << failures[t];
  }
  const double rss_warm = rss_bytes(server_->pid());
  const long total = static_cast<long>(kThreads) * calls;
  std::atomic<long> done{0};
  std::atomic<bool> running{true};
  std::vector<std::pair<long, double>> rss;  // (calls done, server RSS [bytes]), every 50 ms
  std::thread sampler([&] {
    while (running) {
      rss.emplace_back(done.load(), rss_bytes(server_->pid()));
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  std::vector<std::vector<float>> latency(kThreads);
  std::vector<std::string> failures(kThreads);
  std::vector<int> queued_max(kThreads);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    latency[t].reserve(calls);
    threads.emplace_back(
        [&, t] { failures[t] = drive(*sessions[t], calls, latency[t], done, queued_max[t]); });
  }
  for (std::thread& t : threads) t.join();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  running = false;
  sampler.join();
  for (int t = 0; t < kThreads; ++t)
    EXPECT_TRUE(failures[t].empty()) << "thread " << t << ": " << failures[t];
  ASSERT_EQ(done.load(), total) << "calls without a reply";

  std::vector<float> all;
  for (const auto& l : latency) all.insert(all.end(), l.begin(), l.end());
  std::sort(all.begin(), all.end());
  const auto pct = [&](double p) {
    return all[static_cast<size_t>(p * static_cast<double>(all.size() - 1))];
  };
  // RSS over the first and the last tenth of the calls.
  double first = 0, last = 0;
  int n_first = 0, n_last = 0;
  for (const auto& [calls_done, bytes] : rss) {
    if (calls_done <= total / 10) first += bytes, n_first++;
    if (calls_done >= total - total / 10) last += bytes, n_last++;
  }
  ASSERT_GT(n_first, 0);
  ASSERT_GT(n_last, 0);
  first /= n_first, last /= n_last;
  const double growth = last / first - 1;
  std::printf(
      "load: %d threads x %d calls = %ld calls in %.1f s (%.0f calls/s); latency p50 %.2f ms, p99 %.2f ms, "
      "max %.1f ms; server RSS %.1f MiB over the first tenth, %.1f MiB over the last (%+.2f %%); at most %d "
      "messages queued\n",
      kThreads, calls, total, seconds, static_cast<double>(total) / seconds, pct(0.5), pct(0.99), all.back(),
      first / (1 << 20), last / (1 << 20), 100 * growth,
      *std::max_element(queued_max.begin(), queued_max.end()));
  std::printf(
      "load: server RSS %.1f MiB with the sessions open, %.1f MiB after the warm-up; by tenth of the calls:",
      rss_before / (1 << 20), rss_warm / (1 << 20));
  for (int d = 0; d < 10; ++d) {
    double sum = 0;
    int n = 0;
    for (const auto& [calls_done, bytes] : rss)
      if (calls_done >= d * total / 10 && calls_done < (d + 1) * total / 10) sum += bytes, n++;
    std::printf(" %.1f", n ? sum / n / (1 << 20) : 0.0);
  }
  std::printf("\n");
  EXPECT_LT(growth, 0.05) << "the server's memory grew under a steady load";
  EXPECT_LT(pct(0.99), 250) << "p99 latency [ms]";  // (a bound a stall fails, not a performance target)
  for (auto& s : sessions) EXPECT_EQ(s->terminate().status, RrsStatus::Ok);
  // A clean exit; under ASan this is also LeakSanitizer's verdict on the server after the load.
  EXPECT_EQ(server_->stop(), 0) << "rds-server's exit status";
}

}  // namespace
}  // namespace rds
