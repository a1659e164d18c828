// bench_server's hosting benchmarks: N sessions streaming a program in real time on one rds-server, and what
// one or N sessions run in process predict for it (docs/PERFORMANCE.md, "rds-server over DDS").
#include <algorithm>
#include <cmath>
#include <map>
#include <thread>

#include "bench/server_rig.hpp"
#include "sim/session/program_runner.hpp"

namespace rds::bench {
namespace {

constexpr double kSettleS = 2;  // after the last START_STREAM, before the window opens: the ramp's misses
                                // are counted apart

struct HostingCase {
  const char* name;
  DynamicsBackend dynamics;
  double substep_max;
  // false: the streams start one right after the other, so they run the same program in near lockstep and
  // plan the same motion at the same moment (a batch started at once: the worst case). true: their starts
  // are spread evenly over one copy of the program (independent cells).
  bool staggered = false;
};

// One local session running the program (3 copies, as bench_session) unpaced: simulated s per wall s (the
// median of 5 runs: the VM stalls for milliseconds now and then), and the simulated length of one copy [s].
struct LocalRate {
  double real_time_factor = 0, copy_s = 0;
};
LocalRate local_rate(const HostingCase& c) {
  static std::map<std::pair<DynamicsBackend, double>, LocalRate> cache;  // one per backend and substep,
  const auto key = std::pair{c.dynamics, c.substep_max};                 // with the server idle
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  Program p = rig.program;
  for (int k = 1; k < 3; ++k)
    p.motions.insert(p.motions.end(), rig.program.motions.begin(), rig.program.motions.end());
  SessionOptions o = session_options(c.dynamics, c.substep_max);
  o.planner = rig.program.settings;
  std::vector<double> rates;
  double simulated = 0;
  for (int run = 0; run < 5; ++run) {
    auto opened = Session::initialize(rig.model, o);
    if (!opened) return {};
    const auto t0 = Clock::now();
    auto started = ProgramRunner::start(*opened.value(), p, RunSetup{});
    if (!started) return {};
    ProgramRunner runner = std::move(started).value();
    StepOutput out;
    while (runner.next(out)) {
    }
    if (!runner.result().ok) return {};
    simulated = runner.result().simulated_s;
    rates.push_back(simulated / seconds_since(t0));
  }
  std::sort(rates.begin(), rates.end());
  return cache[key] = {rates[rates.size() / 2], simulated / 3};
}

// N sessions in this one thread, each stepping once in turn through one copy of the program, unpaced: their
// simulated seconds per wall second together. The same steps as N streams on the server, without the wire
// and the threads, but with N sessions sharing one core's caches — what one hot session (local_rate) hides.
double interleaved_rate(const HostingCase& c, int n) {
  SessionOptions o = session_options(c.dynamics, c.substep_max);
  o.planner = rig.program.settings;
  std::vector<std::unique_ptr<Session>> sessions;
  std::vector<ProgramRunner> runners;
  for (int k = 0; k < n; ++k) {
    auto opened = Session::initialize(rig.model, o);
    if (!opened) return 0;
    sessions.push_back(std::move(opened).value());
    auto started = ProgramRunner::start(*sessions.back(), rig.program, RunSetup{});
    if (!started) return 0;
    runners.push_back(std::move(started).value());
  }
  StepOutput out;
  const auto t0 = Clock::now();
  for (bool any = true; any;) {
    any = false;
    for (ProgramRunner& r : runners) any |= r.next(out);
  }
  const double wall = seconds_since(t0);
  double simulated = 0;
  for (const ProgramRunner& r : runners) {
    if (!r.result().ok) return 0;
    simulated += r.result().simulated_s;
  }
  return simulated / wall;
}

// A thread of this process that sleeps 1 ms at a time through the window, as wakeup/1ms does alone: how late
// its wake-ups come while the server works. A wake-up many ms late means the machine could not run a thread
// for that long — the VM paused, or both cores were busy (a burst of the server's own work): the server's
// per-second "paced steps late" warnings (stderr) tell when.
struct FreezeProbe {
  double worst_ms = 0;
  int over_5ms = 0;
  void run(double seconds) {
    const auto end =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    for (auto next = Clock::now(); next < end;) {
      next += std::chrono::milliseconds(1);
      std::this_thread::sleep_until(next);
      const double late = std::chrono::duration<double, std::milli>(Clock::now() - next).count();
      worst_ms = std::max(worst_ms, late);
      over_5ms += late > 5;
      next = std::max(next, Clock::now());
    }
  }
};

struct Tally {
  uint64_t steps = 0, late = 0;
  int sessions = 0, streaming = 0;
  std::map<uint64_t, uint64_t> late_of;  // by session
};
bool tally(Tally& t, std::string& why) {
  const client::Reply r = rig.client->list_sessions(kServerId, 60);
  if (r.status != RrsStatus::Ok) return why = "LIST_SESSIONS: " + r.text, false;
  t = {};
  for (const auto& s : r.sessions) {
    t.steps += s.steps, t.late += s.missed, ++t.sessions;
    t.streaming += s.mode == 1;
    t.late_of[s.session] = s.missed;
  }
  return true;
}

void hosting_benchmark(benchmark::State& state, HostingCase c) {
  if (!server_up(state)) return;
  const int n = static_cast<int>(state.range(0));
  const LocalRate rate = local_rate(c);
  if (rate.real_time_factor <= 0) return state.SkipWithError("the local program run failed");
  const double interleaved = interleaved_rate(c, n);  // (with the server idle: before the streams start)
  if (interleaved <= 0) return state.SkipWithError("the interleaved local program runs failed");
  // Each stream is the program repeated to outlast the ramp (START_STREAM one by one), the settling and the
  // window; the window checks that every stream is still running at its end.
  Program program = rig.program;
  const double needed_s = durations.hosting_s + kSettleS + 10 + 0.005 * n + (c.staggered ? rate.copy_s : 0);
  for (int k = 1; k < static_cast<int>(std::ceil(needed_s / rate.copy_s)); ++k)
    program.motions.insert(program.motions.end(), rig.program.motions.begin(), rig.program.motions.end());
  client::Client::Open open;
  open.model_name = "puma560";
  open.options = session_options(c.dynamics, c.substep_max);
  open.options.planner = rig.program.settings;
  std::vector<std::unique_ptr<client::RemoteSession>> sessions;
  for (int k = 0; k < n; ++k) {
    auto [r, s] = rig.client->open(kServerId, open);
    if (!s) return state.SkipWithError(("INITIALIZE: " + r.text).c_str());
    sessions.push_back(std::move(s));
  }
  Tally before, after;
  std::string why;
  double window = 0, cpu = 0, ramp = 0;
  FreezeProbe probe;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    for (size_t k = 0; k < sessions.size(); ++k) {
      if (c.staggered)
        std::this_thread::sleep_until(t0 + std::chrono::duration_cast<Clock::duration>(
                                               std::chrono::duration<double>(rate.copy_s * k / n)));
      if (const client::Reply r = sessions[k]->start_stream(program, RunSetup{}, 1.0);
          r.status != RrsStatus::Ok)
        return state.SkipWithError(("START_STREAM: " + r.text).c_str());
    }
    ramp = seconds_since(t0);
    std::this_thread::sleep_for(std::chrono::duration<double>(kSettleS));
    if (!tally(before, why)) return state.SkipWithError(why.c_str());
    const double cpu0 = cpu_seconds(rig.server);
    const auto w0 = Clock::now();
    probe.run(durations.hosting_s);
    if (!tally(after, why)) return state.SkipWithError(why.c_str());
    window = seconds_since(w0);
    cpu = cpu_seconds(rig.server) - cpu0;
    state.SetIterationTime(window);
  }
  const double cores = std::thread::hardware_concurrency();
  state.counters["sessions"] = n;
  state.counters["late"] = static_cast<double>(after.late - before.late);
  state.counters["late_ramp"] = static_cast<double>(before.late);  // during START_STREAM and the settling
  // Late steps spread over every session mean the whole server stalled; a few sessions, their own steps.
  int sessions_late = 0;
  for (const auto& [id, late] : after.late_of) sessions_late += late > before.late_of[id];
  state.counters["sessions_late"] = sessions_late;
  state.counters["probe_worst_ms"] = probe.worst_ms;
  state.counters["probe_over_5ms"] = probe.over_5ms;
  state.counters["steps"] = static_cast<double>(after.steps - before.steps);
  state.counters["expected_steps"] = n * window / rig.program.settings.ipo_cycle;
  state.counters["cpu_pct"] = 100 * cpu / window;  // of one core (2 cores: 200 %)
  state.counters["cpu_pct_per_session"] = 100 * cpu / window / n;
  state.counters["ramp_s"] = ramp;
  state.counters["real_time_factor"] = rate.real_time_factor;
  state.counters["predicted_sessions"] = cores * rate.real_time_factor;
  state.counters["interleaved_real_time_factor"] = interleaved;
  state.counters["predicted_interleaved"] = cores * interleaved;
  if (const auto info = rig.client->pick_server(kServerId))
    state.counters["server_late_total"] = info->missed;
  if (after.streaming < n)
    state.SkipWithError("a stream ended or failed inside the window (program too short?)");
  for (auto& s : sessions) s->terminate();
}

}  // namespace

void register_hosting_benchmarks() {
  const double default_substep = SessionOptions{}.substep_max;
  // The sweeps reach towards cores × the real-time factor (bench_session: ODE 0.25 ms ≈ 30, 1 ms ≈ 105;
  // kinematic-only ≈ 1000), from well below it: the first late steps come far earlier on this VM (see
  // docs/PERFORMANCE.md). --benchmark_filter='hosting/ode_1ms/sessions:128/' runs one point.
  const std::vector<std::pair<HostingCase, std::vector<int>>> sweeps = {
      {{"ode_0.25ms", DynamicsBackend::Ode, default_substep}, {1, 4, 8, 16, 24, 32, 48}},
      {{"ode_1ms", DynamicsBackend::Ode, 1e-3}, {1, 16, 32, 64, 96, 128, 192}},
      {{"kinematic", DynamicsBackend::None, default_substep}, {1, 100, 250, 500, 1000, 1500}},
      {{"ode_0.25ms_staggered", DynamicsBackend::Ode, default_substep, true}, {32, 48}},
      {{"ode_1ms_staggered", DynamicsBackend::Ode, 1e-3, true}, {64, 96, 128, 192}},
      {{"kinematic_staggered", DynamicsBackend::None, default_substep, true}, {250, 500, 1000, 1500}},
  };
  for (const auto& [c, counts] : sweeps) {
    auto* b = benchmark::RegisterBenchmark((std::string("hosting/") + c.name).c_str(), hosting_benchmark, c);
    for (const int n : counts) b->Arg(n);
    b->ArgName("sessions")->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);
  }
}

}  // namespace rds::bench
