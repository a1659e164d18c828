// The RCS interpolator (issue #5): planning one 6-axis PTP (the profiles alone — Ruckig's published figure
// for 6 DoF state-to-state is 7.7 µs mean — and with its IPO samples), one LIN (geometry alone, and with the
// IK walk that checks every sample before motion), one fly-by transition (LIN-LIN in Cartesian space, PTP-PTP
// in joint space), and the per-cycle costs: one IPO step out of the queue and one fine-interpolation
// setpoint. Targets: ≤ 10 µs per motion planned, ≤ 2 µs per step. Reproduce with scripts/bench.sh.
#include "bench/robot_fixture.hpp"
#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/rcs/blend.hpp"
#include "sim/rcs/fine_interpolation.hpp"
#include "sim/rcs/interpolator.hpp"
#include "sim/rcs/profile.hpp"

namespace rds::bench {
namespace {

// The Puma 560 in front of itself, as in tests/rcs/rcs_fixture.hpp: start joints and LIN targets around it.
struct Scene {
  RobotModelPtr model = environment().model;
  InverseKinematics ik{model};
  VecX q0 = (VecX(6) << 10, 50, -135, 15, 40, -15).finished() * kDegToRad;
  Iso3 X0 = tcp_in_world(*model, q0);
  PlannerSettings settings;
  std::vector<RcsMessage> messages;
  std::vector<VecX> ptp_targets;  // random, within the limits less 10 %
  Scene() {
    std::mt19937 rng(kSeed);
    for (int k = 0; k < 64; ++k) {
      VecX q(model->nq);
      for (int i = 0; i < model->nq; ++i) {
        const JointLimits& l = model->limits[i];
        const double margin = 0.1 * (l.q_max - l.q_min);
        q[i] = std::uniform_real_distribution<double>(l.q_min + margin, l.q_max - margin)(rng);
      }
      ptp_targets.push_back(q);
    }
  }
  Iso3 shifted(const Vec3& dp) const {
    Iso3 X = X0;
    X.translation() += dp;
    return X;
  }
  MotionSpec lin(const Iso3& X, Approx approx = {}) const {
    MotionSpec s;
    s.type = MotionType::Lin;
    s.target.X_WT = X;
    s.approx = approx;
    return s;
  }
  MotionSpec ptp(const VecX& q, Approx approx = {}) const {
    MotionSpec s;
    s.target.q = q;
    s.approx = approx;
    return s;
  }
  std::optional<PlannedMotion> plan(const MotionSpec& s, const VecX& from, int index = 1) {
    messages.clear();
    return PlannedMotion::plan(*model, ik, s, index, from, settings, messages);
  }
};

Scene& scene() {
  static Scene s;
  return s;
}

RDS_BENCH_NOINLINE double call_ptp_profiles(const RobotModel& m, const VecX& a, const VecX& b) {
  return PtpMotion(m, a, b, ProfileKind::Smooth).duration();
}

RDS_BENCH_NOINLINE size_t call_plan(Scene& s, const MotionSpec& spec, const VecX& from) {
  return s.plan(spec, from)->samples().size();
}

RDS_BENCH_NOINLINE double call_lin_geometry(const Iso3& a, const Iso3& b) {
  return CartesianMotion::lin(a, b, ProfileKind::Smooth, {{0.3, 2, 20}, {3.5, 7, 70}})->duration();
}

RDS_BENCH_NOINLINE int call_blend(const Scene& s, const PlannedMotion& a, const PlannedMotion& b) {
  const BlendWindow w = blend_window(a, b, s.settings);
  return static_cast<int>(blend_samples(*s.model, s.ik, a, b, w.cycles, s.settings).samples.size());
}

RDS_BENCH_NOINLINE IpoStatus call_next(Interpolator& ip, IpoSample& out) {
  return ip.next(out);
}

RDS_BENCH_NOINLINE void call_fine(const IpoSample& a, const IpoSample& b, double t, JointCommand& out) {
  fine_interpolate(a, b, t, out);
}

}  // namespace

BENCHMARK_DEFINE_F(RobotFixture, rcs_ptp_profiles_6_axes)(benchmark::State& state) {
  Scene& s = scene();
  size_t k = 0;
  for (auto _ : state) {
    const size_t i = k++ % s.ptp_targets.size();
    benchmark::DoNotOptimize(call_ptp_profiles(*s.model, s.ptp_targets[i], s.ptp_targets[(i + 1) % 64]));
  }
  record_tail(state, [&] { call_ptp_profiles(*s.model, s.q0, s.ptp_targets[k++ % 64]); });
}

// One path-parameter profile between moving boundary states (the look-ahead's unit of planning, #13): 256
// seeded random problems under the Puma's Cartesian limits (V 0.3–2 m/s, A 2 m/s², J 10 m/s³), each solvable,
// in every regime between() has (cruise at V, peak below V by bisection, dip by scan).
BENCHMARK_DEFINE_F(RobotFixture, rcs_profile_between_smooth)(benchmark::State& state) {
  struct Case {
    double distance;
    BoundaryState start, end;
    ProfileLimits limits;
  };
  std::vector<Case> cases;
  std::mt19937 rng(kSeed);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  while (cases.size() < 256) {
    const ProfileLimits lim{uniform(0.3, 2.0), 2.0, 10.0};
    Case c{uniform(0.001, 0.5), {uniform(0, lim.v), uniform(-0.5, 0.5)}, {uniform(0, lim.v), 0}, lim};
    if (Profile::between(ProfileKind::Smooth, c.distance, c.start, c.end, c.limits).ok()) cases.push_back(c);
  }
  size_t k = 0;
  auto one = [&] {
    const Case& c = cases[k++ % cases.size()];
    benchmark::DoNotOptimize(Profile::between(ProfileKind::Smooth, c.distance, c.start, c.end, c.limits));
  };
  for (auto _ : state) one();
  record_tail(state, one);
}

BENCHMARK_DEFINE_F(RobotFixture, rcs_plan_ptp_with_samples)(benchmark::State& state) {
  Scene& s = scene();
  size_t k = 0, samples = 0;
  for (auto _ : state) {
    const size_t i = k++ % 64;
    samples += call_plan(s, s.ptp(s.ptp_targets[(i + 1) % 64]), s.ptp_targets[i]);
  }
  state.counters["ipo_samples"] = static_cast<double>(samples) / static_cast<double>(state.iterations());
}

BENCHMARK_DEFINE_F(RobotFixture, rcs_lin_geometry)(benchmark::State& state) {
  Scene& s = scene();
  const Iso3 b = s.shifted(Vec3(-0.1, 0.15, 0.05));
  for (auto _ : state) benchmark::DoNotOptimize(call_lin_geometry(s.X0, b));
  record_tail(state, [&] { call_lin_geometry(s.X0, b); });
}

BENCHMARK_DEFINE_F(RobotFixture, rcs_plan_lin_with_samples)(benchmark::State& state) {
  Scene& s = scene();
  const MotionSpec spec = s.lin(s.shifted(Vec3(-0.1, 0.15, 0.05)));  // 0.19 m at 0.3 m/s
  size_t samples = 0;
  for (auto _ : state) samples = call_plan(s, spec, s.q0);
  state.counters["ipo_samples"] = static_cast<double>(samples);
  state.counters["us_per_sample"] =
      benchmark::Counter(static_cast<double>(samples) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK_DEFINE_F(RobotFixture, rcs_flyby_lin_lin)(benchmark::State& state) {
  Scene& s = scene();
  const Iso3 corner = s.shifted(Vec3(0, 0.15, 0));
  const auto a = s.plan(s.lin(corner, Approx::distance(0.02)), s.q0);
  const auto b = s.plan(s.lin(s.shifted(Vec3(-0.1, 0.15, 0.1))), a->q_end(), 2);
  int samples = 0;
  for (auto _ : state) samples = call_blend(s, *a, *b);
  state.counters["blend_samples"] = samples;
}

BENCHMARK_DEFINE_F(RobotFixture, rcs_flyby_ptp_ptp)(benchmark::State& state) {
  Scene& s = scene();
  const VecX qa = (VecX(6) << -20, 60, -120, 40, 20, 20).finished() * kDegToRad;
  const VecX qb = (VecX(6) << -50, 70, -100, 70, 5, 60).finished() * kDegToRad;
  const auto a = s.plan(s.ptp(qa, Approx::ptp(1.0)), s.q0);
  const auto b = s.plan(s.ptp(qb), qa, 2);
  int samples = 0;
  for (auto _ : state) samples = call_blend(s, *a, *b);
  state.counters["blend_samples"] = samples;
}

// One iteration is one step out of a queue of fly-by LINs planned ahead; when the queue runs dry (every
// ~3000 steps) the next 40 motions are planned with the timer paused. A fixed iteration count keeps the
// planning (untimed, but real) to about a second per repetition.
BENCHMARK_DEFINE_F(RobotFixture, rcs_ipo_step)(benchmark::State& state) {
  Scene& s = scene();
  Interpolator ip(s.model, s.settings, s.q0);
  auto refill = [&] {
    for (int k = 0; k < 10; ++k)
      for (const Vec3& dp : {Vec3(0, 0.1, 0), Vec3(-0.1, 0.1, 0), Vec3(-0.1, 0, 0), Vec3(0, 0, 0)})
        ip.add(s.lin(s.shifted(dp), Approx::distance(0.02)));
  };
  refill();
  IpoSample out;
  for (auto _ : state) {
    if (call_next(ip, out) == IpoStatus::NeedMoreData) {
      state.PauseTiming();
      refill();
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(out.q.data());
  }
}

BENCHMARK_DEFINE_F(RobotFixture, rcs_fine_interpolation_6_axes)(benchmark::State& state) {
  Scene& s = scene();
  const auto p = s.plan(s.ptp(s.ptp_targets[3]), s.q0);
  const IpoSample &a = p->samples()[5], &b = p->samples()[6];
  JointCommand c{VecX(6), VecX(6), VecX(6)};
  double t = a.t;
  for (auto _ : state) {
    t = t + 0.001 > b.t ? a.t : t + 0.001;
    call_fine(a, b, t, c);
    benchmark::DoNotOptimize(c.q.data());
  }
  record_tail(state, [&] { call_fine(a, b, a.t + 0.005, c); });
}

BENCHMARK_REGISTER_F(RobotFixture, rcs_ptp_profiles_6_axes)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, rcs_profile_between_smooth)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, rcs_plan_ptp_with_samples)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, rcs_lin_geometry)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, rcs_plan_lin_with_samples)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, rcs_flyby_lin_lin)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, rcs_flyby_ptp_ptp)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, rcs_ipo_step)
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(100000)
    ->ComputeStatistics("max", max_of);
BENCHMARK_REGISTER_F(RobotFixture, rcs_fine_interpolation_6_axes)->Apply(configure);

}  // namespace rds::bench

int main(int argc, char** argv) {
  using rds::bench::Comparison;
  return rds::bench::run_benchmarks(
      argc, argv,
      {
          Comparison{"PTP, 6 axes: profiles (Ruckig: 7.7 µs published)", "rcs_ptp_profiles_6_axes", "", NAN,
                     10},
          Comparison{"profile between moving boundary states (look-ahead, 1 path parameter)",
                     "rcs_profile_between_smooth", "", NAN, 10},
          Comparison{"PTP, 6 axes: planned with its IPO samples", "rcs_plan_ptp_with_samples", "", NAN, 10},
          Comparison{"LIN: geometry and profiles", "rcs_lin_geometry", "", NAN, 10},
          Comparison{"LIN 0.19 m: planned, every IPO sample by IK and checked", "rcs_plan_lin_with_samples",
                     "", NAN, 10},
          Comparison{"fly-by LIN-LIN (Cartesian blend, IK)", "rcs_flyby_lin_lin", "", NAN, 10},
          Comparison{"fly-by PTP-PTP (joint blend)", "rcs_flyby_ptp_ptp", "", NAN, 10},
          Comparison{"IPO step (next sample out of the queue)", "rcs_ipo_step", "", NAN, 2},
          Comparison{"fine interpolation, 6 axes (position-loop setpoint)", "rcs_fine_interpolation_6_axes",
                     "", NAN, 2},
      });
}
