// The cascade controller: one update of all 6 axes (target ≤ 0.2 µs), and one control + dynamics substep of
// the Puma 560 with the ODE backend and with the reference, both at the 0.25 ms substep. Reproduce with
// scripts/bench.sh.
#include "bench/robot_fixture.hpp"
#include "sim/control/closed_loop.hpp"
#include "sim/dynamics/backend.hpp"

namespace rds::bench {
namespace {

constexpr double kDt = 2.5e-4;

CascadeParams designed(const RobotModel& m) {
  std::vector<CascadeGains> gains;
  for (int k = 0; k < m.nq; ++k)
    gains.push_back(design_axis(axis_plant(m, k, true, m.home), {0.5, 10, 10})->gains);
  return cascade_params(m, gains);
}

RDS_BENCH_NOINLINE void call_update(const CascadeParams& p, CascadeState& s, const JointSample& x,
                                    CascadeOutput& o) {
  cascade_update(p, s, x.q, x.qd, x.q, x.qd, kDt, o);
}

RDS_BENCH_NOINLINE Status call_loop(ClosedLoop& loop, const VecX& q_cmd, const VecX& qd_cmd) {
  return loop.step(q_cmd, qd_cmd, kDt);
}

void substep_benchmark(benchmark::State& state, RobotFixture& f, const char* backend) {
  auto dyn = make_dynamics(*parse_dynamics_backend(backend), f.model);
  if (!dyn) {
    state.SkipWithError(dyn.error().c_str());
    return;
  }
  RobotState start{0, f.model->home, VecX::Zero(f.model->nq), VecX::Zero(f.model->nq)};
  ClosedLoop loop(f.model, *dyn.value(), designed(*f.model), start, VecX::Constant(f.model->nq, 1.0));
  // A moving command: a slow sine on every axis around home (the loop follows it; restarts are not needed).
  VecX q_cmd = f.model->home, qd_cmd = VecX::Zero(f.model->nq);
  double t = 0;
  int failed = 0;
  for (auto _ : state) {
    t += kDt;
    for (int k = 0; k < f.model->nq; ++k) {
      q_cmd[k] = f.model->home[k] + 0.2 * std::sin(t);
      qd_cmd[k] = 0.2 * std::cos(t);
    }
    failed += call_loop(loop, q_cmd, qd_cmd) != Status::Ok;
  }
  if (failed) state.SkipWithError(loop.error_message().c_str());
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * kDt, benchmark::Counter::kIsRate);
  record_tail(state, [&] { benchmark::DoNotOptimize(call_loop(loop, q_cmd, qd_cmd)); });
}

}  // namespace

BENCHMARK_DEFINE_F(RobotFixture, cascade_update_6_axes)(benchmark::State& state) {
  const CascadeParams p = designed(*model);
  CascadeState s(model->nq);
  CascadeOutput o(model->nq);
  for (auto _ : state) {
    call_update(p, s, x, o);
    benchmark::DoNotOptimize(o.link_torque.data());
  }
  record_tail(state, [&] { call_update(p, s, x, o); });
}

BENCHMARK_DEFINE_F(RobotFixture, control_substep_ode)(benchmark::State& state) {
  substep_benchmark(state, *this, "ode");
}

BENCHMARK_DEFINE_F(RobotFixture, control_substep_reference)(benchmark::State& state) {
  substep_benchmark(state, *this, "reference");
}

BENCHMARK_REGISTER_F(RobotFixture, cascade_update_6_axes)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, control_substep_ode)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, control_substep_reference)->Apply(configure);

}  // namespace rds::bench

int main(int argc, char** argv) {
  using rds::bench::Comparison;
  return rds::bench::run_benchmarks(
      argc, argv,
      {
          Comparison{"cascade update, 6 axes", "cascade_update_6_axes", "", NAN, 0.2},
          Comparison{"control + ODE substep (0.25 ms)", "control_substep_ode", ""},
          Comparison{"control + reference substep (0.25 ms)", "control_substep_reference", ""},
      });
}
