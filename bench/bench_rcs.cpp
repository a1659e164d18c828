// The RCS interpolator (issue #5): planning one 6-axis PTP (the profiles alone — Ruckig's published figure
// for 6 DoF state-to-state is 7.7 µs mean — and with its IPO samples), one LIN (geometry alone, and with the
// IK walk that checks every sample before motion), one fly-by transition (LIN-LIN in Cartesian space, PTP-PTP
// in joint space), and the per-cycle costs: one IPO step out of the queue and one fine-interpolation
// setpoint. Targets: ≤ 10 µs per motion planned, ≤ 2 µs per step. Reproduce with scripts/bench.sh.
// The look-ahead (issue #13): the 1-D chain plan per segment, a 6-axis PTP between moving boundary states,
// LookaheadChain::add per motion (geometry, blend contour, IK probes), one IPO sample drawn from a chain,
// and whole programs planned with lookahead_depth 0 (superposition) and 3, with their cycle times.
#include <array>
#include <limits>
#include <optional>

#include "bench/robot_fixture.hpp"
#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/rcs/blend.hpp"
#include "sim/rcs/fine_interpolation.hpp"
#include "sim/rcs/interpolator.hpp"
#include "sim/rcs/lookahead.hpp"
#include "sim/rcs/lookahead_chain.hpp"
#include "sim/rcs/profile.hpp"
#include "sim/rcs/program_json.hpp"
#include "tests/fixtures/build_paths.hpp"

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
  // The look-ahead's 20-segment chain: LINs of 22–40 mm at 0.3 m/s with C_DIS 10 mm, in the horizontal
  // plane from X0, turning left by 10–30° at 15 of the 19 junctions (straight on at every 4th); the last
  // stops exactly. A fixed pattern, so that a program file for `rds plan` can repeat it.
  std::vector<MotionSpec> chain20() const {
    std::vector<MotionSpec> out;
    Vec3 p = X0.translation();
    double heading = kPi / 2;
    for (int k = 0; k < 20; ++k) {
      if (k > 0 && k % 4 != 0) heading += (10 + (13 * k) % 21) * kDegToRad;
      p += (22 + (7 * k) % 19) * 1e-3 * Vec3(std::cos(heading), std::sin(heading), 0);
      Iso3 X = X0;
      X.translation() = p;
      out.push_back(lin(X, k < 19 ? Approx::distance(0.01) : Approx{}));
    }
    return out;
  }
  // 10 smooth PTPs with C_PTP 80 % along a gently bending joint path (steps of 6–8° on A1–A6, A1 and A5
  // turning by ±0.3° from one step to the next): a joint-space look-ahead chain.
  std::vector<MotionSpec> ptp10() const {
    std::vector<MotionSpec> out;
    VecX q = q0;
    for (int k = 0; k < 10; ++k) {
      const double bend = (k % 2 ? 0.3 : -0.3) * kDegToRad;
      VecX step(6);
      step << 6 * kDegToRad + bend, -2 * kDegToRad, 4 * kDegToRad, 8 * kDegToRad, -4 * kDegToRad - bend,
          6 * kDegToRad;
      q += step;
      MotionSpec s;
      s.type = MotionType::Ptp;
      s.target.q = q;
      if (k < 9) s.approx = Approx::ptp(0.8);
      out.push_back(s);
    }
    return out;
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

struct ChainProblem {
  std::vector<ChainSegment> segments;
  std::vector<double> junction;
  double v_start = 0;
};
const ProfileLimits kPathLimits{0, 2.0, 20.0};  // acc_cp, jerk_cp: the program defaults

RDS_BENCH_NOINLINE double call_plan_chain(const ChainProblem& c) {
  return plan_chain(ProfileKind::Smooth, c.segments, c.junction, c.v_start, kPathLimits)->duration();
}

// Six axes, each between its own moving boundary states (the look-ahead's PTP unit, not synchronised).
struct AxisProblem {
  double distance;
  BoundaryState start, end;
  ProfileLimits limits;
};
RDS_BENCH_NOINLINE double call_between_6(const std::array<AxisProblem, 6>& axes) {
  double t = 0;
  for (const AxisProblem& x : axes)
    t = std::max(t, Profile::between(ProfileKind::Smooth, x.distance, x.start, x.end, x.limits)->duration());
  return t;
}

// A look-ahead chain as the interpolator keeps one, with the lists it reports into.
struct ChainRun {
  std::vector<RcsMessage> messages;
  std::vector<MotionTiming> timing;
  std::optional<LookaheadChain> chain;
  void reset(const Scene& s) {
    messages.clear();
    timing.clear();
    chain.emplace(*s.model, s.ik, s.settings, s.q0, 0);
  }
};

RDS_BENCH_NOINLINE LookaheadChain::Added call_chain_add(ChainRun& r, const MotionSpec& spec, int index) {
  return r.chain->add(spec, index, r.messages, r.timing);
}

RDS_BENCH_NOINLINE IpoStatus call_chain_next(ChainRun& r, IpoSample& out) {
  return r.chain->next(out, r.messages, r.timing);
}

RDS_BENCH_NOINLINE double call_plan_program(const RobotModelPtr& model, const Program& p) {
  return plan_program(model, p).duration();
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

// plan_chain (ProfileKind::Smooth) for 64 seeded random 20-segment chains, the look-ahead's 1-D plan: lengths
// 2–100 mm, v_max 0.2 / 0.3 / 0.5 m/s, junction limits none (1/2), 5–100 % of the slower side (9/20) or a
// stop (1/20), a start speed up to the highest the chain allows; every chain solvable (redrawn at setup).
// One iteration is one chain; us_per_segment is the figure per LIN between non-zero boundary speeds.
BENCHMARK_DEFINE_F(RobotFixture, rcs_lookahead_plan_chain)(benchmark::State& state) {
  constexpr int kSegments = 20;
  std::mt19937 rng(kSeed);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  std::vector<ChainProblem> chains;
  int drawn = 0;
  while (chains.size() < 64) {
    ++drawn;
    ChainProblem c;
    for (int k = 0; k < kSegments; ++k) {
      const double u = uniform(0, 1);
      c.segments.push_back({uniform(0.002, 0.1), u < 0.3 ? 0.2 : u < 0.7 ? 0.3 : 0.5});
    }
    for (int k = 0; k + 1 < kSegments; ++k) {
      const double u = uniform(0, 1), slower = std::min(c.segments[k].v_max, c.segments[k + 1].v_max);
      c.junction.push_back(u < 0.5    ? std::numeric_limits<double>::infinity()
                           : u < 0.95 ? uniform(0.05, 1.0) * slower
                                      : 0.0);
    }
    const auto v = max_start_speed(ProfileKind::Smooth, c.segments, c.junction, kPathLimits);
    if (!v) continue;
    c.v_start = uniform(0.2, 1.0) * *v;
    if (plan_chain(ProfileKind::Smooth, c.segments, c.junction, c.v_start, kPathLimits)) chains.push_back(c);
  }
  size_t k = 0;
  auto one = [&] { benchmark::DoNotOptimize(call_plan_chain(chains[k++ % chains.size()])); };
  for (auto _ : state) one();
  state.counters["drawn"] = drawn;
  state.counters["us_per_segment"] =
      benchmark::Counter(static_cast<double>(kSegments) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  record_tail(state, one);
}

// A 6-axis PTP between moving boundary states: six Profile::between, one per axis under the model's joint
// limits (V, A, J), 256 seeded random problems: distance 0.05–1.5 rad, start and end speed 5–100 % of V,
// start and end acceleration within ±50 % of A. Problems between() refuses are drawn again at setup
// (counter drawn: axis problems drawn for the 6 × 256 kept). No synchronisation of the axes.
BENCHMARK_DEFINE_F(RobotFixture, rcs_ptp_between_6_axes)(benchmark::State& state) {
  std::mt19937 rng(kSeed);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  std::vector<std::array<AxisProblem, 6>> cases(256);
  int drawn = 0;
  for (auto& axes : cases)
    for (int i = 0; i < 6; ++i) {
      const JointLimits& l = model->limits[i];
      const ProfileLimits lim{l.qd_max, l.qdd_max, l.qddd_max};
      AxisProblem a;
      do {
        ++drawn;
        a = {uniform(0.05, 1.5),
             {uniform(0.05, 1) * lim.v, uniform(-0.5, 0.5) * lim.a},
             {uniform(0.05, 1) * lim.v, uniform(-0.5, 0.5) * lim.a},
             lim};
      } while (!Profile::between(ProfileKind::Smooth, a.distance, a.start, a.end, a.limits));
      axes[i] = a;
    }
  size_t k = 0;
  auto one = [&] { benchmark::DoNotOptimize(call_between_6(cases[k++ % cases.size()])); };
  for (auto _ : state) one();
  state.counters["drawn"] = drawn;
  record_tail(state, one);
}

// LookaheadChain::add per motion for Scene::chain20 (geometry, the blend contour with its curvature limits,
// the IK probes of blend and body): the real per-motion cost of the look-ahead, not profiles alone. Every
// 20 motions the chain starts again (untimed).
BENCHMARK_DEFINE_F(RobotFixture, rcs_lookahead_chain_add)(benchmark::State& state) {
  Scene& s = scene();
  const std::vector<MotionSpec> specs = s.chain20();
  ChainRun r;
  int k = 0, refused = 0;
  auto one = [&] {
    if (call_chain_add(r, specs[k], k + 1) != LookaheadChain::Added::Yes) ++refused;
    k = (k + 1) % 20;
  };
  auto reset = [&](int) {
    if (k == 0) r.reset(s);
  };
  for (auto _ : state) {
    if (k == 0) {
      state.PauseTiming();
      r.reset(s);
      state.ResumeTiming();
    }
    one();
  }
  state.counters["not_added"] = refused;
  record_tail(state, one, reset);
}

// One IPO sample out of a closed chain20 chain (LookaheadChain::next: the re-plans of the receding horizon
// and the IK of the sample with its differences), lookahead_depth 3. A spent chain is rebuilt untimed.
BENCHMARK_DEFINE_F(RobotFixture, rcs_lookahead_chain_sample)(benchmark::State& state) {
  Scene& s = scene();
  const std::vector<MotionSpec> specs = s.chain20();
  ChainRun r;
  auto rebuild = [&] {
    r.reset(s);
    for (int k = 0; k < 20; ++k) call_chain_add(r, specs[k], k + 1);
  };
  rebuild();
  IpoSample out;
  for (auto _ : state) {
    if (r.chain->done()) {
      state.PauseTiming();
      rebuild();
      state.ResumeTiming();
    }
    call_chain_next(r, out);
    benchmark::DoNotOptimize(out.q.data());
  }
  // The tail, call by call over 5 fresh chains: p50 (IK of the sample), p99 / max and the share of the
  // time in calls over 100 µs (those that re-plan).
  using Clock = std::chrono::steady_clock;
  std::vector<double> ns;
  for (int c = 0; c < 5; ++c) {
    rebuild();
    while (!r.chain->done()) {
      const auto a = Clock::now();
      call_chain_next(r, out);
      ns.push_back(std::chrono::duration<double, std::nano>(Clock::now() - a).count());
    }
  }
  double total = 0, slow = 0;
  for (double t : ns) total += t, slow += t > 1e5 ? t : 0;
  std::sort(ns.begin(), ns.end());
  state.counters["samples_per_chain"] = static_cast<double>(ns.size()) / 5;
  state.counters["p50_ns"] = ns[ns.size() / 2];
  state.counters["p99_ns"] = ns[static_cast<size_t>(0.99 * static_cast<double>(ns.size() - 1))];
  state.counters["max_ns"] = ns.back();
  state.counters["share_over_100us"] = slow / total;
}

// A whole program through plan_program (every motion added, every sample drawn, as `rds plan` does):
// models/programs/puma_corner.json and Scene::chain20, with lookahead_depth 0 (fly-by by superposition, as
// before #13) and 3. cycle_time_s is the planned duration (simulated time, not run time).
void plan_program_bench(benchmark::State& state, const Program& program) {
  const RobotModelPtr& model = scene().model;
  const PlanResult r = plan_program(model, program);
  if (!r.ok) {
    state.SkipWithError("the program was refused");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(call_plan_program(model, program));
  state.counters["cycle_time_s"] = r.duration();
  state.counters["ipo_samples"] = static_cast<double>(r.samples.size());
  state.counters["warnings"] = static_cast<double>(r.messages.size());
}

Program puma_corner(int depth) {
  auto p = load_program(rds::test::source_dir() + "/models/programs/puma_corner.json", *scene().model);
  if (!p) {
    std::fprintf(stderr, "%s\n", p.error().c_str());
    std::exit(2);
  }
  Program out = *p;
  out.settings.lookahead_depth = depth;
  return out;
}

Program chain20(int depth) {
  Program p;
  p.q_start = scene().q0;
  p.settings.lookahead_depth = depth;
  p.motions = scene().chain20();
  return p;
}

Program ptp10(int depth) {
  Program p = chain20(depth);
  p.motions = scene().ptp10();
  return p;
}

BENCHMARK_DEFINE_F(RobotFixture, rcs_program_puma_corner_depth0)(benchmark::State& state) {
  plan_program_bench(state, puma_corner(0));
}
BENCHMARK_DEFINE_F(RobotFixture, rcs_program_puma_corner_depth3)(benchmark::State& state) {
  plan_program_bench(state, puma_corner(3));
}
BENCHMARK_DEFINE_F(RobotFixture, rcs_program_chain20_depth0)(benchmark::State& state) {
  plan_program_bench(state, chain20(0));
}
BENCHMARK_DEFINE_F(RobotFixture, rcs_program_chain20_depth3)(benchmark::State& state) {
  plan_program_bench(state, chain20(3));
}
BENCHMARK_DEFINE_F(RobotFixture, rcs_program_ptp10_depth0)(benchmark::State& state) {
  plan_program_bench(state, ptp10(0));
}
BENCHMARK_DEFINE_F(RobotFixture, rcs_program_ptp10_depth3)(benchmark::State& state) {
  plan_program_bench(state, ptp10(3));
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
BENCHMARK_REGISTER_F(RobotFixture, rcs_lookahead_plan_chain)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, rcs_ptp_between_6_axes)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, rcs_lookahead_chain_add)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, rcs_lookahead_chain_sample)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, rcs_program_puma_corner_depth0)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, rcs_program_puma_corner_depth3)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, rcs_program_chain20_depth0)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, rcs_program_chain20_depth3)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, rcs_program_ptp10_depth0)->Apply(configure);
BENCHMARK_REGISTER_F(RobotFixture, rcs_program_ptp10_depth3)->Apply(configure);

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
          Comparison{"look-ahead: plan_chain, 20 segments (≤ 10 µs per segment)", "rcs_lookahead_plan_chain",
                     "", NAN, 200},
          Comparison{"PTP, 6 axes between moving boundary states (6 × Profile::between)",
                     "rcs_ptp_between_6_axes", "", NAN, 10},
          Comparison{"look-ahead: LookaheadChain::add, one LIN (geometry, blend, IK probes)",
                     "rcs_lookahead_chain_add", "", NAN, NAN},
          Comparison{"look-ahead: one IPO sample from a chain (LookaheadChain::next)",
                     "rcs_lookahead_chain_sample", "", NAN, 2},
          Comparison{"program puma_corner.json, lookahead_depth 0", "rcs_program_puma_corner_depth0", "", NAN,
                     NAN},
          Comparison{"program puma_corner.json, lookahead_depth 3", "rcs_program_puma_corner_depth3", "", NAN,
                     NAN},
          Comparison{"program chain20 (20 LINs, C_DIS), lookahead_depth 0", "rcs_program_chain20_depth0", "",
                     NAN, NAN},
          Comparison{"program chain20 (20 LINs, C_DIS), lookahead_depth 3", "rcs_program_chain20_depth3", "",
                     NAN, NAN},
          Comparison{"program ptp10 (10 PTPs, C_PTP), lookahead_depth 0", "rcs_program_ptp10_depth0", "", NAN,
                     NAN},
          Comparison{"program ptp10 (10 PTPs, C_PTP), lookahead_depth 3", "rcs_program_ptp10_depth3", "", NAN,
                     NAN},
      });
}
