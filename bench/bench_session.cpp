// The virtual controller session (issue #6): one GET_NEXT_STEP of the Puma 560 (one 12 ms IPO cycle = 48
// control + dynamics substeps of 0.25 ms, the session's default, or 12 of 1 ms, the fast setting; with the
// fine interpolation) on the ODE world and on the reference, beside the bare dynamics step of the same model
// at the same substep in the same run; and a whole 11.6 s program (models/programs/puma_corner.json three
// times: PTP, LIN corners, CIRC, fly-by, WAIT) through the services, with the distribution of the
// GET_NEXT_STEP wall times. Targets: session step ≤ 1.5× the bare steps; ≥ 100× real time with ODE. Reproduce
// with scripts/bench.sh.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "bench/robot_fixture.hpp"
#include "sim/dynamics/backend.hpp"
#include "sim/rcs/program_json.hpp"
#include "sim/session/session.hpp"
#include "tests/fixtures/build_paths.hpp"

namespace rds::bench {
namespace {

constexpr double kIpo = 0.012;
const double kDefault = SessionOptions{}.substep_max, kFast = 1e-3;  // [s] largest substeps

SessionOptions options(const char* dynamics, double substep_max) {
  SessionOptions o;
  o.dynamics = *parse_dynamics_backend(dynamics);
  o.substep_max = substep_max;
  return o;
}

RDS_BENCH_NOINLINE RrsStatus call_next_step(Session& s, StepOutput& out) {
  return s.get_next_step(out);
}

RDS_BENCH_NOINLINE Status call_bare_step(Dynamics& d, RobotState& s, const VecX& tau, double dt) {
  return d.step(s, tau, dt);
}

// The Puma swinging between two poses by PTP with fly-by: targets are sent (untimed) when the session asks.
void session_benchmark(benchmark::State& state, const char* dynamics, double substep_max) {
  const RobotModelPtr& model = environment().model;
  auto opened = Session::initialize(model, options(dynamics, substep_max));
  if (!opened) {
    state.SkipWithError(opened.error().c_str());
    return;
  }
  Session& s = *opened.value();
  const VecX a = (VecX(6) << 10, 50, -135, 15, 40, -15).finished() * kDegToRad;
  const VecX b = (VecX(6) << -20, 40, -120, 30, 20, 10).finished() * kDegToRad;
  s.set_initial_position(a);
  int n = 0;
  auto send = [&] {
    MotionSpec m;
    m.target.q = n++ % 2 ? a : b;
    m.speeds.vel_axis = 0.5;
    m.approx = Approx::ptp(0.5);
    s.set_next_target(m);
  };
  send();
  StepOutput out;
  int failed = 0;
  for (auto _ : state) {
    const RrsStatus st = call_next_step(s, out);
    if (st == RrsStatus::NeedMoreData || st == RrsStatus::FinalStep) {
      state.PauseTiming();
      send();
      state.ResumeTiming();
    }
    failed += static_cast<int>(st) < 0;
  }
  if (failed) state.SkipWithError("a session step failed");
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * kIpo, benchmark::Counter::kIsRate);
}

void bare_benchmark(benchmark::State& state, RobotFixture& f, const char* backend, double substep_max) {
  const double dt = cycle_timing(kIpo, substep_max).substep;
  OdeOptions ode;
  ode.max_step = dt;  // one dWorldStep per substep, as in the session
  auto made = make_dynamics(*parse_dynamics_backend(backend), f.model, ode);
  if (!made) {
    state.SkipWithError(made.error().c_str());
    return;
  }
  Dynamics& d = *made.value();
  const VecX hold = gravity_torques(*f.model, *f.data, f.x.q);
  const RobotState start{0, f.x.q, 0.1 * f.x.qd, VecX::Zero(f.model->nq)};
  RobotState s = start;
  int k = 0, failed = 0;
  for (auto _ : state) {
    if (++k > kStepBatch) {
      s = start;
      k = 1;
    }
    failed += call_bare_step(d, s, hold, dt) != Status::Ok;
  }
  if (failed) state.SkipWithError(d.error_message().c_str());
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * dt, benchmark::Counter::kIsRate);
}

// The program three times over (it ends where it starts), as an OLP front-end runs it: targets on "need more
// data" / "final step", GET_NEXT_STEP per IPO cycle. Everything is timed, planning included; the
// distribution of single GET_NEXT_STEP calls goes into counters (µs).
void program_benchmark(benchmark::State& state, const char* dynamics, double substep_max) {
  const RobotModelPtr& model = environment().model;
  auto program = load_program(rds::test::source_dir() + "/models/programs/puma_corner.json", *model);
  if (!program || model->name.find("560") == std::string::npos) {
    state.SkipWithError("the program is for the Puma 560 (run without --model)");
    return;
  }
  std::vector<MotionSpec> motions;
  for (int k = 0; k < 3; ++k) motions.insert(motions.end(), program->motions.begin(), program->motions.end());
  SessionOptions o = options(dynamics, substep_max);
  o.planner = program->settings;
  std::vector<double> step_us;  // every GET_NEXT_STEP but each session's first
  double simulated = 0, first_us = 0;
  int failed = 0;
  for (auto _ : state) {
    auto opened = Session::initialize(model, o);
    Session& s = *opened.value();
    s.set_initial_position(program->q_start);
    size_t next = 0;
    auto send = [&] {
      if (next < motions.size()) return s.set_next_target(motions[next++]) == RrsStatus::Ok;
      s.finish_program();
      return false;
    };
    send();
    StepOutput out;
    for (bool more = true, first = true; more; first = false) {
      const auto t0 = std::chrono::steady_clock::now();
      const RrsStatus st = call_next_step(s, out);
      const double us =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      if (first)
        first_us = std::max(first_us, us);  // a new world's first step (ODE sizes its work memory)
      else
        step_us.push_back(us);
      if (static_cast<int>(st) < 0) {
        ++failed;
        break;
      }
      if (st == RrsStatus::NeedMoreData) send();
      if (st == RrsStatus::FinalStep) more = send();
    }
    simulated += out.elapsed_s;
  }
  if (failed) state.SkipWithError("the program stopped");
  std::sort(step_us.begin(), step_us.end());
  auto at = [&](double f) { return step_us[static_cast<size_t>(f * (step_us.size() - 1))]; };
  state.counters["simulated_s"] = simulated / static_cast<double>(state.iterations());
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["step_p50_us"] = at(0.5);
  state.counters["step_p99_us"] = at(0.99);
  state.counters["first_step_max_us"] = first_us;
  state.counters["step_max_us"] = step_us.back();
}

}  // namespace

#define RDS_SESSION_BENCH(name, fn, dynamics, substep)               \
  BENCHMARK_DEFINE_F(RobotFixture, name)(benchmark::State & state) { \
    fn(state, dynamics, substep);                                    \
  }
#define RDS_BARE_BENCH(name, dynamics, substep)                      \
  BENCHMARK_DEFINE_F(RobotFixture, name)(benchmark::State & state) { \
    bare_benchmark(state, *this, dynamics, substep);                 \
  }
RDS_SESSION_BENCH(session_program_ode, program_benchmark, "ode", kDefault)
RDS_SESSION_BENCH(session_program_ode_1ms, program_benchmark, "ode", kFast)
RDS_SESSION_BENCH(session_program_reference, program_benchmark, "reference", kDefault)
RDS_SESSION_BENCH(session_step_ode, session_benchmark, "ode", kDefault)
RDS_SESSION_BENCH(session_step_ode_1ms, session_benchmark, "ode", kFast)
RDS_SESSION_BENCH(session_step_reference, session_benchmark, "reference", kDefault)
RDS_BARE_BENCH(bare_ode_substep, "ode", kDefault)
RDS_BARE_BENCH(bare_ode_1ms, "ode", kFast)
RDS_BARE_BENCH(bare_reference_substep, "reference", kDefault)

BENCHMARK_REGISTER_F(RobotFixture, session_program_ode)->Unit(benchmark::kMillisecond)->MinTime(5);
BENCHMARK_REGISTER_F(RobotFixture, session_program_ode_1ms)->Unit(benchmark::kMillisecond)->MinTime(5);
BENCHMARK_REGISTER_F(RobotFixture, session_program_reference)->Unit(benchmark::kMillisecond)->MinTime(5);
BENCHMARK_REGISTER_F(RobotFixture, session_step_ode)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, session_step_ode_1ms)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, session_step_reference)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, bare_ode_substep)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, bare_ode_1ms)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, bare_reference_substep)->Apply(configure);

}  // namespace rds::bench

int main(int argc, char** argv) {
  using rds::bench::Comparison;
  return rds::bench::run_benchmarks(
      argc, argv,
      {
          Comparison{"11.6 s program, ODE, 0.25 ms", "session_program_ode", ""},
          Comparison{"11.6 s program, ODE, 1 ms", "session_program_ode_1ms", ""},
          Comparison{"11.6 s program, reference, 0.25 ms", "session_program_reference", ""},
          Comparison{"GET_NEXT_STEP, ODE (12 ms = 48 × 0.25 ms)", "session_step_ode", ""},
          Comparison{"GET_NEXT_STEP, ODE (12 ms = 12 × 1 ms)", "session_step_ode_1ms", ""},
          Comparison{"GET_NEXT_STEP, reference (48 × 0.25 ms)", "session_step_reference", ""},
          Comparison{"bare ODE step (0.25 ms)", "bare_ode_substep", ""},
          Comparison{"bare ODE step (1 ms)", "bare_ode_1ms", ""},
          Comparison{"bare reference step (0.25 ms)", "bare_reference_substep", ""},
      });
}
