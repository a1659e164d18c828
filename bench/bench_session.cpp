// The virtual controller session (issue #6): one GET_NEXT_STEP of the Puma 560 (one 12 ms IPO cycle = 48
// control + dynamics substeps of 0.25 ms, with the fine interpolation) on the ODE world and on the reference,
// beside the bare dynamics step of the same model at the same substep in the same run. Targets: session step
// ≤ 1.5× 48 bare steps; ≥ 100× real time with ODE. Reproduce with scripts/bench.sh.
#include "bench/robot_fixture.hpp"
#include "sim/dynamics/backend.hpp"
#include "sim/session/session.hpp"

namespace rds::bench {
namespace {

constexpr double kIpo = 0.012, kSubstep = 2.5e-4;

RDS_BENCH_NOINLINE RrsStatus call_next_step(Session& s, StepOutput& out) {
  return s.get_next_step(out);
}

RDS_BENCH_NOINLINE Status call_bare_step(Dynamics& d, RobotState& s, const VecX& tau) {
  return d.step(s, tau, kSubstep);
}

// The Puma swinging between two poses by PTP with fly-by: targets are sent (untimed) when the session asks.
void session_benchmark(benchmark::State& state, const char* dynamics) {
  const RobotModelPtr& model = environment().model;
  SessionOptions o;
  o.dynamics = dynamics;
  auto opened = Session::initialize(model, o);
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

void bare_benchmark(benchmark::State& state, RobotFixture& f, const char* backend) {
  auto made = make_dynamics(backend, f.model);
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
    failed += call_bare_step(d, s, hold) != Status::Ok;
  }
  if (failed) state.SkipWithError(d.error_message().c_str());
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * kSubstep, benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_DEFINE_F(RobotFixture, session_step_ode)(benchmark::State& state) {
  session_benchmark(state, "ode");
}
BENCHMARK_DEFINE_F(RobotFixture, session_step_reference)(benchmark::State& state) {
  session_benchmark(state, "reference");
}
BENCHMARK_DEFINE_F(RobotFixture, bare_ode_substep)(benchmark::State& state) {
  bare_benchmark(state, *this, "ode");
}
BENCHMARK_DEFINE_F(RobotFixture, bare_reference_substep)(benchmark::State& state) {
  bare_benchmark(state, *this, "reference");
}

BENCHMARK_REGISTER_F(RobotFixture, session_step_ode)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, session_step_reference)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, bare_ode_substep)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, bare_reference_substep)->Apply(configure);

}  // namespace rds::bench

int main(int argc, char** argv) {
  using rds::bench::Comparison;
  return rds::bench::run_benchmarks(
      argc, argv,
      {
          Comparison{"GET_NEXT_STEP, ODE (12 ms = 48 substeps)", "session_step_ode", ""},
          Comparison{"GET_NEXT_STEP, reference (12 ms = 48 substeps)", "session_step_reference", ""},
          Comparison{"bare ODE step (0.25 ms)", "bare_ode_substep", ""},
          Comparison{"bare reference step (0.25 ms)", "bare_reference_substep", ""},
      });
}
