// Look-ahead junction-speed planner (lookahead.hpp): straight chains move like one motion, corners and v_max
// changes drop the speed exactly as far as they must, the speed that the look-ahead depth allows on a chain
// of short segments, errors, and seeded random chains checked for every limit and the continuity of the path.
#include "sim/rcs/lookahead.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace rds {
namespace {

constexpr ProfileKind kRamp = ProfileKind::Ramp, kSmooth = ProfileKind::Smooth;
constexpr double kInf = std::numeric_limits<double>::infinity();
const ProfileLimits kPath{0.5, 2, 10};  // v for the reference profiles; plan_chain uses a and j

std::vector<ChainSegment> equal_segments(int n, double length, double v_max) {
  return std::vector<ChainSegment>(static_cast<size_t>(n), ChainSegment{length, v_max});
}

ChainPlan plan_or_fail(ProfileKind kind, const std::vector<ChainSegment>& seg, const std::vector<double>& jl,
                       double v_start, const ProfileLimits& lim) {
  Expected<ChainPlan> plan = plan_chain(kind, seg, jl, v_start, lim);
  EXPECT_TRUE(plan.ok()) << plan.error();
  return plan.ok() ? std::move(plan).value() : ChainPlan{};
}

// The time at which the chain passes s (bisection; its position is non-decreasing).
double time_at(const ChainPlan& plan, double s) {
  double lo = 0, hi = plan.duration();
  for (int k = 0; k < 200; ++k) {
    const double m = 0.5 * (lo + hi);
    if (m <= lo || m >= hi) break;
    (plan.sample(m).p < s ? lo : hi) = m;
  }
  return hi;
}

double peak_speed(const ChainPlan& plan, int n = 4000) {
  double peak = 0;
  for (int k = 0; k <= n; ++k) peak = std::max(peak, plan.sample(plan.duration() * k / n).v);
  return peak;
}

// Dense samples of the whole chain: v ≤ the v_max of the segment it is in, |a| ≤ A, |j| ≤ J (smooth), v (and
// a, smooth) continuous, also across the joins of the groups, the position non-decreasing and continuous,
// every junction passed within its limit, and the exact end at rest.
void check_chain(const ChainPlan& plan, ProfileKind kind, const std::vector<ChainSegment>& seg,
                 const std::vector<double>& jl, double v_start, const ProfileLimits& lim, int n = 2000) {
  std::vector<double> s{0.0};
  double v_top = 0;
  for (const ChainSegment& g : seg) s.push_back(s.back() + g.length), v_top = std::max(v_top, g.v_max);
  ASSERT_EQ(plan.length, s.back());
  ASSERT_FALSE(plan.groups.empty());
  const double T = plan.duration(), dt = T / n, rel = 1e-9, A = lim.a, J = lim.j;
  MotionSample prev = plan.sample(0);
  EXPECT_EQ(prev.p, 0);
  EXPECT_NEAR(prev.v, v_start, 1e-12);
  std::string bad;
  auto fail = [&](const std::string& what, double t) {
    if (bad.empty()) bad = what + " at t = " + std::to_string(t) + " of " + std::to_string(T);
  };
  for (int k = 1; k <= n; ++k) {
    const double t = std::min(T, (k + 0.41) * dt);
    const MotionSample x = plan.sample(t);
    const size_t i = std::min<size_t>(std::upper_bound(s.begin(), s.end(), x.p) - s.begin(), seg.size()) - 1;
    if (x.v > seg[i].v_max * (1 + rel) || x.v < -1e-12)
      fail("speed above v_max of segment " + std::to_string(i), t);
    if (std::fabs(x.a) > A * (1 + rel)) fail("acceleration above A", t);
    if (kind == kSmooth && std::fabs(x.j) > J * (1 + rel)) fail("jerk above J", t);
    const double step = t - (k == 1 ? 0 : std::min(T, (k - 1 + 0.41) * dt));
    if (std::fabs(x.v - prev.v) > A * step * (1 + 1e-6) + 1e-12) fail("velocity jumps", t);
    if (kind == kSmooth && std::fabs(x.a - prev.a) > J * step * (1 + 1e-6) + 1e-12)
      fail("acceleration jumps", t);
    if (x.p < prev.p - 1e-15 || x.p - prev.p > v_top * step * (1 + 1e-6) + 1e-12) fail("position jumps", t);
    prev = x;
  }
  EXPECT_TRUE(bad.empty()) << bad;
  for (size_t g = 1; g < plan.groups.size(); ++g) {  // the joins themselves, at a = 0
    const double t0 = plan.groups[g].t0, h = 1e-9;
    const MotionSample l = plan.sample(t0 - h), r = plan.sample(t0 + h);
    EXPECT_NEAR(l.v, r.v, 2 * A * h + 1e-12);
    if (kind == kSmooth) {
      EXPECT_NEAR(l.a, r.a, 2 * J * h + 1e-12);
    }
    EXPECT_EQ(plan.groups[g].first, plan.groups[g - 1].last + 1);
  }
  std::vector<double> join_t(seg.size(), -1);  // where a group starts at junction k: its start time
  for (const ChainGroup& g : plan.groups)
    if (g.first > 0) join_t[g.first - 1] = g.t0;
  for (size_t k = 0; k + 1 < seg.size(); ++k) {
    const double v = plan.sample(join_t[k] >= 0 ? join_t[k] : time_at(plan, s[k + 1])).v;
    EXPECT_LE(v, jl[k] * (1 + rel) + 1e-15) << "junction " << k;
    EXPECT_NEAR(plan.junction_v[k], v, 1e-9) << "junction " << k;
  }
  const MotionSample end = plan.sample(T);
  EXPECT_EQ(end.p, s.back());
  EXPECT_EQ(end.v, 0);
  EXPECT_EQ(end.a, 0);
  const MotionSample before = plan.sample(T * (1 - 1e-12));
  EXPECT_NEAR(before.p, s.back(), 1e-9);
  EXPECT_NEAR(before.v, 0, 1e-6);
}

void expect_same_motion(const ChainPlan& plan, const Profile& ref, int n = 1000) {
  EXPECT_NEAR(plan.duration(), ref.duration(), 1e-9);
  for (int k = 0; k <= n; ++k) {
    const double t = ref.duration() * (k + 0.29) / n;
    const MotionSample a = plan.sample(t), b = ref.sample(t);
    EXPECT_NEAR(a.p, b.p, 1e-9);
    EXPECT_NEAR(a.v, b.v, 1e-9);
    EXPECT_NEAR(a.a, b.a, 1e-9);
  }
}

TEST(Lookahead, TenCollinearSegmentsMoveLikeOneMotion) {
  const auto seg = equal_segments(10, 0.05, 0.5);
  const std::vector<double> jl(9, kInf);
  for (ProfileKind kind : {kSmooth, kRamp}) {
    SCOPED_TRACE(std::string(to_string(kind)));
    const ChainPlan plan = plan_or_fail(kind, seg, jl, 0, kPath);
    EXPECT_EQ(plan.groups.size(), 1u);
    expect_same_motion(plan, Profile::rest_to_rest(kind, 0.5, kPath));
    EXPECT_NEAR(peak_speed(plan), 0.5, 1e-12);
    check_chain(plan, kind, seg, jl, 0, kPath);
  }
}

TEST(Lookahead, TwoCollinearSegmentsOfDifferentLengthAreOneMotion) {
  const std::vector<ChainSegment> seg{{0.13, 0.5}, {0.37, 0.5}};
  for (ProfileKind kind : {kSmooth, kRamp}) {
    SCOPED_TRACE(std::string(to_string(kind)));
    const ChainPlan plan = plan_or_fail(kind, seg, {kInf}, 0, kPath);
    expect_same_motion(plan, Profile::rest_to_rest(kind, 0.5, kPath));
    check_chain(plan, kind, seg, {kInf}, 0, kPath);
  }
}

// The speed that the look-ahead depth allows on a chain of 5 mm segments at 0.5 m/s (A = 2 m/s², J = 10 m/s³,
// smooth; no profile here reaches A, since that needs v ≥ A²/J = 0.4 m/s): knowing d segments beyond the
// current one, the robot knows (d+1)·5 mm ahead.
//   d | chain of d+1 segments from rest: peak  | stop within (d+1)·5 mm: cap at a segment start
//     | J^(1/3)·((d+1)·2.5 mm)^(2/3)            | J^(1/3)·((d+1)·5 mm)^(2/3)
//   1 | 0.0630 m/s                              | 0.1000 m/s
//   2 | 0.0825 m/s                              | 0.1310 m/s
//   3 | 0.1000 m/s                              | 0.1587 m/s
//   4 | 0.1160 m/s                              | 0.1842 m/s
//   5 | 0.1310 m/s                              | 0.2080 m/s
// A robot moving along a long chain with a sliding window is held between the stop speed over d·5 mm and the
// one over (d+1)·5 mm (the right column, shifted down by one depth, and the right column).
TEST(Lookahead, ShortSegmentsAreSlowedByWhatTheRobotKnows) {
  const auto seg = equal_segments(20, 0.005, 0.5);
  const ChainPlan plan = plan_or_fail(kSmooth, seg, std::vector<double>(19, kInf), 0, kPath);
  const Profile whole = Profile::rest_to_rest(kSmooth, 0.1, kPath);
  const double peak = whole.sample(whole.duration() / 2).v;  // symmetric: the peak is half-way
  EXPECT_NEAR(plan.sample(plan.duration() / 2).v, peak, 1e-9);
  EXPECT_LE(peak_speed(plan), peak * (1 + 1e-12));
  const double table_peak[] = {0.0630, 0.0825, 0.1000, 0.1160, 0.1310};
  const double table_stop[] = {0.1000, 0.1310, 0.1587, 0.1842, 0.2080};
  for (int d = 1; d <= 5; ++d) {
    SCOPED_TRACE("depth " + std::to_string(d));
    const double D = (d + 1) * 0.005;
    const auto known = equal_segments(d + 1, 0.005, 0.5);
    const ChainPlan window = plan_or_fail(kSmooth, known, std::vector<double>(d, kInf), 0, kPath);
    const Profile ref = Profile::rest_to_rest(kSmooth, D, kPath);
    const double v = ref.sample(ref.duration() / 2).v;
    EXPECT_NEAR(window.sample(window.duration() / 2).v, v, 1e-9);
    EXPECT_LE(peak_speed(window), v * (1 + 1e-12));
    EXPECT_NEAR(v, std::cbrt(10.0) * std::pow(D / 2, 2.0 / 3), 1e-12);  // jerk phases only: closed form
    EXPECT_NEAR(v, table_peak[d - 1], 5e-5);
    const auto stop = max_start_speed(kSmooth, known, std::vector<double>(d, kInf), kPath);
    ASSERT_TRUE(stop.ok()) << stop.error();
    EXPECT_NEAR(*stop, table_stop[d - 1], 5e-5);
  }
}

TEST(Lookahead, CornerDropsExactlyToItsLimit) {
  const std::vector<ChainSegment> seg{{0.2, 0.5}, {0.2, 0.5}};
  for (ProfileKind kind : {kSmooth, kRamp}) {
    SCOPED_TRACE(std::string(to_string(kind)));
    const ChainPlan plan = plan_or_fail(kind, seg, {0.1}, 0, kPath);
    ASSERT_EQ(plan.groups.size(), 2u);
    EXPECT_EQ(plan.junction_v[0], 0.1);
    const auto in = Profile::between(kind, 0.2, {0, 0}, {0.1, 0}, kPath);
    const auto out = Profile::between(kind, 0.2, {0.1, 0}, {0, 0}, kPath);
    ASSERT_TRUE(in.ok() && out.ok());
    EXPECT_NEAR(plan.duration(), in->duration() + out->duration(), 1e-12);
    for (int k = 0; k <= 200; ++k) {
      const double t = in->duration() * k / 200, u = out->duration() * k / 200;
      EXPECT_NEAR(plan.sample(t).v, in->sample(t).v, 1e-12);
      EXPECT_NEAR(plan.sample(in->duration() + u).v, out->sample(u).v, 1e-12);
      EXPECT_NEAR(plan.sample(in->duration() + u).p, 0.2 + out->sample(u).p, 1e-12);
    }
    check_chain(plan, kind, seg, {0.1}, 0, kPath);
  }
}

TEST(Lookahead, JunctionLimitNeverReachedLeavesNoBreakpoint) {
  // From rest, 10 mm reach J^(1/3)·(10 mm)^(2/3) = 0.1 m/s at a = 0, and 20 mm as one motion peak at 0.1 m/s
  // as well: the limit 0.4 never binds.
  const std::vector<ChainSegment> seg{{0.01, 0.5}, {0.01, 0.5}};
  for (ProfileKind kind : {kSmooth, kRamp}) {
    SCOPED_TRACE(std::string(to_string(kind)));
    const ChainPlan plan = plan_or_fail(kind, seg, {0.4}, 0, kPath);
    EXPECT_EQ(plan.groups.size(), 1u);
    expect_same_motion(plan, Profile::rest_to_rest(kind, 0.02, kPath));
    EXPECT_LT(plan.junction_v[0], 0.4);
    check_chain(plan, kind, seg, {0.4}, 0, kPath);
  }
}

TEST(Lookahead, SlowMiddleSegmentKeepsItsSpeed) {
  const std::vector<ChainSegment> seg{{0.1, 0.5}, {0.1, 0.2}, {0.1, 0.5}};
  const std::vector<double> jl{kInf, kInf};
  for (ProfileKind kind : {kSmooth, kRamp}) {
    SCOPED_TRACE(std::string(to_string(kind)));
    const ChainPlan plan = plan_or_fail(kind, seg, jl, 0, kPath);
    EXPECT_EQ(plan.junction_v[0], 0.2);
    EXPECT_EQ(plan.junction_v[1], 0.2);
    const double t1 = time_at(plan, 0.1), t2 = time_at(plan, 0.2);
    for (int k = 0; k <= 400; ++k) EXPECT_LE(plan.sample(t1 + (t2 - t1) * k / 400).v, 0.2 * (1 + 1e-12));
    EXPECT_GT(peak_speed(plan), 0.25);  // faster than 0.2 m/s before and after the slow segment
    check_chain(plan, kind, seg, jl, 0, kPath);
  }
}

TEST(Lookahead, ASegmentKeepsItsOwnAccelerationLimit) {
  // The first 50 mm allow 0.5 m/s² (their axes), the rest the chain's 2: the plan keeps 0.5 m/s² there
  // only, so it is faster than a plan under 0.5 m/s² everywhere and slower than one under 2.
  std::vector<ChainSegment> seg{{0.05, 0.5, 0.5}, {0.2, 0.5}, {0.2, 0.5}};
  const std::vector<double> jl{kInf, kInf};
  for (ProfileKind kind : {kSmooth, kRamp}) {
    SCOPED_TRACE(std::string(to_string(kind)));
    const ChainPlan plan = plan_or_fail(kind, seg, jl, 0, kPath);
    const double t1 = time_at(plan, 0.05);
    for (int k = 0; k < 400; ++k) EXPECT_LE(std::fabs(plan.sample(t1 * k / 400).a), 0.5 * (1 + 1e-9)) << k;
    EXPECT_GT(peak_speed(plan), 0.49);  // and 2 m/s² after it
    check_chain(plan, kind, seg, jl, 0, kPath);
    const ChainPlan fast = plan_or_fail(kind, equal_segments(3, 0.15, 0.5), jl, 0, kPath);
    const ChainPlan slow = plan_or_fail(kind, equal_segments(3, 0.15, 0.5), jl, 0, {0.5, 0.5, 2.5});
    EXPECT_LT(plan.duration(), slow.duration() - 0.1);
    EXPECT_GT(plan.duration(), fast.duration() + 0.05);
  }
  seg[1].a_max = -1;
  EXPECT_FALSE(plan_chain(kSmooth, seg, jl, 0, kPath).ok());
}

TEST(Lookahead, MergeAcrossSpeedChangeUsesTheLimitThatHolds) {
  const ProfileLimits fast{1.0, 2, 10};
  {  // 10 mm at 1 m/s cannot get beyond 0.1 m/s: one motion under the following 0.5 m/s
    const std::vector<ChainSegment> seg{{0.01, 1.0}, {0.3, 0.5}};
    const ChainPlan plan = plan_or_fail(kSmooth, seg, {kInf}, 0, fast);
    ASSERT_EQ(plan.groups.size(), 1u);
    EXPECT_EQ(plan.groups[0].v_max, 0.5);
    expect_same_motion(plan, Profile::rest_to_rest(kSmooth, 0.31, kPath));
    check_chain(plan, kSmooth, seg, {kInf}, 0, fast);
  }
  {  // the last 10 mm at 0.5 m/s are the final braking of one motion at 1 m/s (0.17 m/s at their start)
    const std::vector<ChainSegment> seg{{0.3, 1.0}, {0.01, 0.5}};
    const ChainPlan plan = plan_or_fail(kSmooth, seg, {kInf}, 0, fast);
    ASSERT_EQ(plan.groups.size(), 1u);
    EXPECT_EQ(plan.groups[0].v_max, 1.0);
    expect_same_motion(plan, Profile::rest_to_rest(kSmooth, 0.31, fast));
    check_chain(plan, kSmooth, seg, {kInf}, 0, fast);
  }
}

TEST(Lookahead, StartTooFastToStopIsAnError) {
  const std::vector<ChainSegment> seg{{0.05, 0.5}};
  const auto stop = max_start_speed(kSmooth, seg, {}, kPath);
  ASSERT_TRUE(stop.ok()) << stop.error();
  EXPECT_NEAR(*stop, std::cbrt(10.0) * std::pow(0.05, 2.0 / 3), 1e-12);  // 0.292 m/s, below A²/J
  const auto too_fast = plan_chain(kSmooth, seg, {}, 0.4, kPath);
  ASSERT_FALSE(too_fast.ok());
  EXPECT_NE(too_fast.error().find("brake as hard as the limits allow"), std::string::npos)
      << too_fast.error();
  const ChainPlan plan = plan_or_fail(kSmooth, seg, {}, *stop, kPath);  // exactly at the bound: one braking
  check_chain(plan, kSmooth, seg, {}, *stop, kPath);
}

TEST(Lookahead, InvalidInputIsRefused) {
  const std::vector<ChainSegment> two{{0.1, 0.5}, {0.1, 0.5}};
  EXPECT_FALSE(plan_chain(kSmooth, {}, {}, 0, kPath).ok());
  EXPECT_FALSE(plan_chain(kSmooth, two, {}, 0, kPath).ok());                         // junction count
  EXPECT_FALSE(plan_chain(kSmooth, {{0, 0.5}}, {}, 0, kPath).ok());                  // zero length
  EXPECT_FALSE(plan_chain(kSmooth, {{0.1, 0}}, {}, 0, kPath).ok());                  // zero speed
  EXPECT_FALSE(plan_chain(kSmooth, two, {-1}, 0, kPath).ok());                       // negative limit
  EXPECT_FALSE(plan_chain(kSmooth, two, {kInf}, 0.6, kPath).ok());                   // above v_max
  EXPECT_FALSE(plan_chain(kSmooth, two, {kInf}, 0, ProfileLimits{0.5, 2, 0}).ok());  // no jerk limit
  EXPECT_TRUE(plan_chain(kRamp, two, {kInf}, 0, ProfileLimits{0.5, 2, 0}).ok());     // ramps need none
  EXPECT_TRUE(plan_chain(kSmooth, two, {0}, 0, kPath).ok());                         // a stop between
}

// Seeded random chains: lengths 1–300 mm (half of them log-uniform, for many short ones), v_max 0.05–1 m/s
// (often repeated, so that groups form), junction limits +inf, 0 or 0–1.2 m/s, v_start from 0 up to exactly
// the highest one from which the chain can stop.
void random_chains(ProfileKind kind, int cases) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0, 1);
  for (int c = 0; c < cases; ++c) {
    const int n = 1 + static_cast<int>(u(rng) * 8);
    const ProfileLimits lim{1, 0.5 + 4.5 * u(rng), 2 + 48 * u(rng)};
    std::vector<ChainSegment> seg;
    std::vector<double> jl;
    for (int k = 0; k < n; ++k) {
      const double len = u(rng) < 0.5 ? 0.001 + 0.299 * u(rng) : 0.001 * std::pow(300.0, u(rng));
      const double v = (k > 0 && u(rng) < 0.4) ? seg.back().v_max : 0.05 + 0.95 * u(rng);
      seg.push_back({len, v});
      const double r = u(rng);
      if (k > 0) jl.push_back(r < 0.35 ? kInf : r < 0.4 ? 0.0 : 1.2 * u(rng));
    }
    const auto stop = max_start_speed(kind, seg, jl, lim);
    ASSERT_TRUE(stop.ok()) << stop.error();
    const double r = u(rng), v_start = r < 0.2 ? 0 : r < 0.3 ? *stop : *stop * u(rng);
    SCOPED_TRACE("case " + std::to_string(c) + ", " + std::to_string(n) + " segments, v_start " +
                 std::to_string(v_start));
    const auto plan = plan_chain(kind, seg, jl, v_start, lim);
    ASSERT_TRUE(plan.ok()) << plan.error();
    check_chain(*plan, kind, seg, jl, v_start, lim, 600);
    if (v_start == 0) {  // never slower than stopping at every junction
      double stops = 0;
      for (const ChainSegment& g : seg)
        stops += Profile::rest_to_rest(kind, g.length, {g.v_max, lim.a, lim.j}).duration();
      EXPECT_LE(plan->duration(), stops * (1 + 1e-9));
    }
    if (::testing::Test::HasFailure()) return;
  }
}

TEST(Lookahead, RandomSmoothChainsKeepEveryLimit) {
  random_chains(kSmooth, 3000);
}

TEST(Lookahead, RandomRampChainsKeepEveryLimit) {
  random_chains(kRamp, 3000);
}

}  // namespace
}  // namespace rds
