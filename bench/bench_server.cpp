// rds-server over DDS: what the wire adds to a session, and how many sessions one server keeps in real time.
// The binary starts rds-server (and Cyclone's ddsperf) as child processes on a private DDS domain with the
// loopback-only configuration of tests/server/server_fixture.hpp, and measures
//  - GET_NEXT_STEP round trip (RTT) p50 / p99 / p99.9 of the Puma swinging by PTP (bench_session's workload),
//    kinematic-only and ODE, beside the same step on a local Session (the server's compute) and ddsperf's
//    ping-pong round trip. Targets: overhead = RTT − compute ≤ 2× ddsperf's RTT at p50, ≤ 3× at p99.
//  - Hosting (bench_hosting.cpp): N sessions streaming models/programs/puma_corner.json (repeated) at pace 1
//    (12 ms IPO, paced real time) for a window (default 60 s), started in lockstep or staggered: the late
//    steps the server counts, steps done, server CPU. Target: no late step up to ≥ 90 % of cores × the
//    real-time factor of one local session run unpaced; ≥ 1000 kinematic-only sessions.
//  - Setup: INITIALIZE → SET_INITIAL_POSITION → SET_MOTION → first GET_NEXT_STEP, p50 / p99.
// Durations: --hosting_s= / RDS_BENCH_HOSTING_S (60), --rtt_s= / RDS_BENCH_RTT_S (10), --ddsperf_s= /
// RDS_BENCH_DDSPERF_S (10). Results in docs/PERFORMANCE.md, "rds-server over DDS".
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/server_rig.hpp"
#include "sim/model/load_model.hpp"
#include "sim/rcs/program_json.hpp"
#include "sim/session/program_runner.hpp"
#include "sim/session/session.hpp"
#include "tests/fixtures/build_paths.hpp"

#if !defined(RDS_SERVER)
#error "RDS_SERVER must be defined (bench/CMakeLists.txt)"
#endif

namespace rds::bench {
namespace {

// --- GET_NEXT_STEP: over DDS and in process ---

// The Puma swinging between two poses by PTP with fly-by (50 % axis speed), as bench_session: a target is
// sent, untimed, whenever the session answers "need more data" or "final step", so every step has work.
struct Swing {
  VecX a = (VecX(6) << 10, 50, -135, 15, 40, -15).finished() * kDegToRad;
  VecX b = (VecX(6) << -20, 40, -120, 30, 20, 10).finished() * kDegToRad;
  int n = 0;
  MotionSpec next() {
    MotionSpec m;
    m.target.q = n++ % 2 ? a : b;
    m.speeds.vel_axis = 0.5;
    m.approx = Approx::ptp(0.5);
    return m;
  }
};
constexpr int kWarmUpSteps = 200;

// The swing through `step()` (one GET_NEXT_STEP, its status), timed per iteration; `send` gives a target.
template <class Step, class Send>
void swing_loop(benchmark::State& state, Step&& step, Send&& send) {
  Swing swing;
  send(swing.next());
  std::vector<double> us;
  us.reserve(1 << 16);
  int failed = 0;
  auto one = [&](bool timed) {
    const auto t0 = Clock::now();
    const RrsStatus st = step();
    const double t = seconds_since(t0);
    if (timed) state.SetIterationTime(t), us.push_back(t * 1e6);
    if (st == RrsStatus::NeedMoreData || st == RrsStatus::FinalStep) send(swing.next());
    failed += static_cast<int>(st) < 0;
  };
  for (int k = 0; k < kWarmUpSteps; ++k) one(false);
  for (auto _ : state) one(true);
  if (failed) state.SkipWithError("a GET_NEXT_STEP failed");
  record_percentiles(state, std::move(us));
}

void rtt_benchmark(benchmark::State& state, DynamicsBackend dynamics) {
  if (!server_up(state)) return;
  client::Client::Open open;
  open.model_name = "puma560";
  open.options = session_options(dynamics, SessionOptions{}.substep_max);
  auto opened = rig.client->open(kServerId, open);
  if (!opened.second) return state.SkipWithError(opened.first.text.c_str());
  client::RemoteSession& s = *opened.second;
  s.set_initial_position(Swing{}.a);
  swing_loop(
      state, [&] { return s.get_next_step().status; }, [&](const MotionSpec& m) { s.set_next_target(m); });
}

void compute_benchmark(benchmark::State& state, DynamicsBackend dynamics) {
  auto opened = Session::initialize(rig.model, session_options(dynamics, SessionOptions{}.substep_max));
  if (!opened) return state.SkipWithError(opened.error().c_str());
  Session& s = *opened.value();
  s.set_initial_position(Swing{}.a);
  StepOutput out;
  swing_loop(
      state, [&] { return s.get_next_step(out); }, [&](const MotionSpec& m) { s.set_next_target(m); });
}

// ddsperf ping / pong on the same domain and configuration. ddsperf prints, once a second, the latency as
// half the round trip: "size 12 mean 19.6us min 11.4us 50% 18.5us 90% 20.6us 99% 43.6us max 1622us cnt
// 25220". The counters are round trips: 2× the count-weighted mean of the per-second percentiles (the
// first second, discovery, dropped) and 2× the largest max.
void ddsperf_benchmark(benchmark::State& state, const char* trigger) {
  const std::string out_path = "/tmp/rds-bench-ddsperf-" + std::to_string(getpid()) + ".txt";
  const std::string dom = std::to_string(rig.domain), dur = std::to_string(durations.ddsperf_s);
  for (auto _ : state) {
    const int fd = open(out_path.c_str(), O_CREAT | O_TRUNC | O_WRONLY, 0600);
    const int null = open("/dev/null", O_WRONLY);  // pong's once-a-second resource lines
    const pid_t pong = spawn(
        {"/usr/bin/ddsperf", "-i", dom, "-D", std::to_string(durations.ddsperf_s + 10), "pong", trigger},
        null);
    close(null);
    const pid_t ping = spawn({"/usr/bin/ddsperf", "-i", dom, "-D", dur, "ping", trigger}, fd);
    close(fd);
    int st = 0;
    waitpid(ping, &st, 0);
    stop_child(pong);
    state.SetIterationTime(durations.ddsperf_s);
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) return state.SkipWithError("ddsperf ping failed");
  }
  struct Second {
    double mean, p50, p99, max, count;
  };
  std::vector<Second> seconds;
  std::ifstream in(out_path);
  for (std::string line; std::getline(in, line);) {
    const char* size = std::strstr(line.c_str(), " size ");
    Second x;
    double lo, q90;
    if (size &&
        std::sscanf(size, " size %*d mean %lfus min %lfus 50%% %lfus 90%% %lfus 99%% %lfus max %lfus cnt %lf",
                    &x.mean, &lo, &x.p50, &q90, &x.p99, &x.max, &x.count) == 7)
      seconds.push_back(x);
  }
  if (seconds.size() > 1) seconds.erase(seconds.begin());  // the first second holds the discovery
  double n = 0, p50 = 0, p99 = 0, mean = 0, max = 0;
  for (const Second& x : seconds)
    n += x.count, p50 += x.count * x.p50, p99 += x.count * x.p99, mean += x.count * x.mean,
        max = std::max(max, x.max);
  std::remove(out_path.c_str());
  if (n == 0) return state.SkipWithError("no ddsperf latency lines (is cyclonedds-tools installed?)");
  state.counters["rtt_p50_us"] = 2 * p50 / n;
  state.counters["rtt_p99_us"] = 2 * p99 / n;
  state.counters["rtt_mean_us"] = 2 * mean / n;
  state.counters["rtt_max_us"] = 2 * max;
  state.counters["round_trips"] = n;
}

// How late this VM wakes a thread that sleeps 1 ms: a freeze longer than an IPO cycle makes every paced
// session late, whatever the server does. Counters: the oversleep [µs] and the wake-ups later than 12 ms.
void wakeup_benchmark(benchmark::State& state) {
  std::vector<double> late_us;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const double t = seconds_since(t0);
    state.SetIterationTime(t);
    late_us.push_back((t - 1e-3) * 1e6);
  }
  state.counters["over_12ms"] =
      static_cast<double>(std::count_if(late_us.begin(), late_us.end(), [](double us) { return us > 12e3; }));
  record_percentiles(state, std::move(late_us));
}

// --- Setup: INITIALIZE to the first simulated step ---

void setup_benchmark(benchmark::State& state, DynamicsBackend dynamics) {
  if (!server_up(state)) return;
  client::Client::Open open;
  open.model_name = "puma560";
  open.options = session_options(dynamics, SessionOptions{}.substep_max);
  Swing swing;
  MotionSpec exact = swing.next();  // an exact stop: its first step needs no next target
  exact.approx = {};
  std::vector<double> total, init, position, target, first;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    auto [r, s] = rig.client->open(kServerId, open);
    const auto t1 = Clock::now();
    if (!s) return state.SkipWithError(r.text.c_str());
    const RrsStatus p = s->set_initial_position(swing.a).status;
    const auto t2 = Clock::now();
    const RrsStatus m = s->set_next_target(exact).status;
    const auto t3 = Clock::now();
    const RrsStatus g = s->get_next_step().status;
    const auto t4 = Clock::now();
    if (p != RrsStatus::Ok || m != RrsStatus::Ok || g != RrsStatus::Ok) {
      const std::string why = std::string("SET_INITIAL_POSITION / SET_MOTION / GET_NEXT_STEP: ") +
                              std::string(to_string(p)) + " / " + std::string(to_string(m)) + " / " +
                              std::string(to_string(g));
      return state.SkipWithError(why.c_str());
    }
    auto us = [](Clock::time_point a, Clock::time_point b) {
      return std::chrono::duration<double, std::micro>(b - a).count();
    };
    total.push_back(us(t0, t4)), init.push_back(us(t0, t1)), position.push_back(us(t1, t2));
    target.push_back(us(t2, t3)), first.push_back(us(t3, t4));
    state.SetIterationTime(total.back() * 1e-6);
    s->terminate();  // (untimed: manual time)
  }
  record_percentiles(state, total);
  record_percentiles(state, init, "initialize_");
  record_percentiles(state, position, "initial_position_");
  record_percentiles(state, target, "set_motion_");
  record_percentiles(state, first, "first_step_");
}

// --- The summary after Google Benchmark's own lines ---

class ServerReporter : public benchmark::ConsoleReporter {
 public:
  ServerReporter() : ConsoleReporter(isatty(STDOUT_FILENO) ? OO_ColorTabular : OO_Tabular) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.error_occurred || r.run_type != Run::RT_Iteration) continue;
      const std::string name =
          r.run_name.function_name + (r.run_name.args.empty() ? "" : "/" + r.run_name.args);
      auto& into = figures_[name];
      for (const auto& [k, v] : r.counters) into[k] = v.value;
      order_.push_back(name);
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    // figures_[name][counter], NAN when that benchmark was filtered out
    auto f = [&](const std::string& name, const char* k) {
      const auto it = figures_.find(name);
      return it == figures_.end() || !it->second.count(k) ? NAN : it->second.at(k);
    };
    auto trio = [&](const std::string& name, const char* a, const char* b, const char* c) {
      return fmt("%.0f / ", f(name, a)) + fmt("%.0f / ", f(name, b)) + fmt("%.0f", f(name, c));
    };
    if (figures_.count("wakeup/1ms"))
      std::printf(
          "\nwake-up after a 1 ms sleep, late by p50 / p99 / p99.9 / max %s / %.0f µs; %.0f of %.0f > 12 "
          "ms\n",
          trio("wakeup/1ms", "p50_us", "p99_us", "p999_us").c_str(), f("wakeup/1ms", "max_us"),
          f("wakeup/1ms", "over_12ms"), f("wakeup/1ms", "samples"));
    std::printf(
        "\n| backend | GET_NEXT_STEP RTT p50 / p99 / p99.9 [µs] | server compute p50 / p99 / p99.9 | "
        "overhead p50 / "
        "p99 | ddsperf RTT p50 / p99 (waitset) | overhead / ddsperf p50 (≤ 2×) | p99 (≤ 3×) |\n"
        "|---|---|---|---|---|---|---|\n");
    for (const std::string b : {"kinematic", "ode"}) {
      const std::string rtt = "rtt/" + b, cmp = "compute/" + b, lst = "ddsperf/listener",
                        ws = "ddsperf/waitset";
      if (!figures_.count(rtt) || !figures_.count(cmp)) continue;
      const double o50 = f(rtt, "p50_us") - f(cmp, "p50_us"), o99 = f(rtt, "p99_us") - f(cmp, "p99_us");
      auto ratio = [&](double o, const char* k, double target) {  // vs listener (the target), (vs waitset)
        return fmt("%.1f×", o / f(lst, k)) + (o / f(lst, k) <= target ? " met" : " **missed**") +
               fmt(" (%.1f×)", o / f(ws, k));
      };
      std::printf("| %s | %s | %s | %.0f / %.0f | %.0f / %.0f (%.0f / %.0f) | %s | %s |\n", b.c_str(),
                  trio(rtt, "p50_us", "p99_us", "p999_us").c_str(),
                  trio(cmp, "p50_us", "p99_us", "p999_us").c_str(), o50, o99, f(lst, "rtt_p50_us"),
                  f(lst, "rtt_p99_us"), f(ws, "rtt_p50_us"), f(ws, "rtt_p99_us"),
                  ratio(o50, "rtt_p50_us", 2).c_str(), ratio(o99, "rtt_p99_us", 3).c_str());
    }
    std::printf(
        "\n| setup | INITIALIZE → first step p50 / p99 [µs] | INITIALIZE p50 | SET_INITIAL_POSITION p50 | "
        "SET_MOTION "
        "p50 | first GET_NEXT_STEP p50 |\n|---|---|---|---|---|---|\n");
    for (const std::string b : {"kinematic", "ode"})
      if (figures_.count("setup/" + b))
        std::printf("| %s | %.0f / %.0f | %.0f | %.0f | %.0f | %.0f |\n", b.c_str(),
                    f("setup/" + b, "p50_us"), f("setup/" + b, "p99_us"),
                    f("setup/" + b, "initialize_p50_us"), f("setup/" + b, "initial_position_p50_us"),
                    f("setup/" + b, "set_motion_p50_us"), f("setup/" + b, "first_step_p50_us"));
    std::printf(
        "\n| hosting | sessions | late steps (window) | sessions with a late step | late (ramp) | steps / "
        "expected "
        "| server CPU %% | predicted (cores × RTF) | N interleaved in one thread: cores × their RTF | 1 ms "
        "sleeps > 5 ms late (worst, ms) |\n|---|---|---|---|---|---|---|---|---|---|\n");
    std::map<std::string, std::pair<int, double>> best;  // by case: most sessions without a late step
    for (const std::string& name : order_) {
      if (name.rfind("hosting/", 0) != 0) continue;
      auto& m = figures_[name];
      const std::string c = name.substr(8, name.find("/sessions") - 8);
      std::printf("| %s | %.0f | %.0f | %.0f | %.0f | %.0f / %.0f | %.0f | %.0f | %.0f | %.0f (%.1f) |\n",
                  c.c_str(), m["sessions"], m["late"], m["sessions_late"], m["late_ramp"], m["steps"],
                  m["expected_steps"], m["cpu_pct"], m["predicted_sessions"], m["predicted_interleaved"],
                  m["probe_over_5ms"], m["probe_worst_ms"]);
      auto& b = best[c];
      b.second = m["predicted_sessions"];
      if (m["late"] == 0 && m["steps"] >= 0.99 * m["expected_steps"])
        b.first = std::max(b.first, static_cast<int>(m["sessions"]));
    }
    for (const auto& [c, b] : best)
      std::printf("%s: %d sessions without a late step = %.0f %% of the predicted %.0f (target ≥ 90 %%%s)\n",
                  c.c_str(), b.first, 100 * b.first / b.second, b.second,
                  c.rfind("kinematic", 0) == 0 ? " and ≥ 1000" : "");
    std::fflush(stdout);
  }

 private:
  static std::string fmt(const char* format, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
  }
  std::map<std::string, std::map<std::string, double>> figures_;
  std::vector<std::string> order_;
};

void register_benchmarks() {
  for (auto [name, dynamics] :
       {std::pair{"kinematic", DynamicsBackend::None}, {"ode", DynamicsBackend::Ode}}) {
    benchmark::RegisterBenchmark((std::string("rtt/") + name).c_str(), rtt_benchmark, dynamics)
        ->UseManualTime()
        ->MinTime(durations.rtt_s)
        ->Unit(benchmark::kMicrosecond);
    // A kinematic-only step takes ~0.2 µs: 1 s of it is millions of samples, and the untimed planning of the
    // targets between them takes longer than the steps.
    const double compute_s =
        dynamics == DynamicsBackend::None ? std::min(1.0, durations.rtt_s) : durations.rtt_s;
    benchmark::RegisterBenchmark((std::string("compute/") + name).c_str(), compute_benchmark, dynamics)
        ->UseManualTime()
        ->MinTime(compute_s)
        ->Unit(benchmark::kMicrosecond);
  }
  for (const char* trigger : {"listener", "waitset"})
    benchmark::RegisterBenchmark((std::string("ddsperf/") + trigger).c_str(), ddsperf_benchmark, trigger)
        ->UseManualTime()
        ->Iterations(1)
        ->Unit(benchmark::kSecond);
  benchmark::RegisterBenchmark("wakeup/1ms", wakeup_benchmark)
      ->UseManualTime()
      ->MinTime(durations.ddsperf_s)
      ->Unit(benchmark::kMicrosecond);
  for (auto [name, dynamics] : {std::pair{"kinematic", DynamicsBackend::None}, {"ode", DynamicsBackend::Ode}})
    benchmark::RegisterBenchmark((std::string("setup/") + name).c_str(), setup_benchmark, dynamics)
        ->UseManualTime()
        ->Iterations(300)
        ->Unit(benchmark::kMillisecond);
  register_hosting_benchmarks();
}

}  // namespace
}  // namespace rds::bench

int main(int argc, char** argv) {
  using namespace rds::bench;
  read_durations(argc, argv);
  if (!claim_domain()) {
    std::fprintf(stderr, "no free DDS domain in [100, 230)\n");
    return 2;
  }
  setenv("CYCLONEDDS_URI", kLoopbackConfig, 1);  // for this process and every child
  auto model = rds::load_model_file(rds::test::source_dir() + "/models/puma560.json");
  if (!model) return std::fprintf(stderr, "%s\n", model.error().c_str()), 2;
  rig.model = *model;
  auto program = rds::load_program(rds::test::source_dir() + "/models/programs/puma_corner.json", *rig.model);
  if (!program) return std::fprintf(stderr, "%s\n", program.error().c_str()), 2;
  rig.program = *program;
  std::printf(
      "rds-server %s on DDS domain %d (loopback); hosting window %g s, RTT min time %g s, ddsperf %g s; "
      "%u cores\n",
      RDS_SERVER, rig.domain, durations.hosting_s, durations.rtt_s, durations.ddsperf_s,
      std::thread::hardware_concurrency());
  register_benchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  ServerReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  rig.client.reset();  // its sessions are gone; the server sees the client leave
  if (rig.server > 0) std::printf("rds-server stopped, exit status %d\n", stop_child(rig.server));
  return 0;
}
