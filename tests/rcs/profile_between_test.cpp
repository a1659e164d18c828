// Profile::between (profiles between moving boundary states, for the look-ahead): agreement with
// rest_to_rest, closed forms with moving ends, time reversal, seeded random properties (limits, continuity,
// exact end, optimality over the cruise speed, real infeasibility) and reachable_speed / max_entry_speed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "sim/rcs/profile.hpp"

namespace rds {
namespace {

constexpr ProfileKind kRamp = ProfileKind::Ramp, kSmooth = ProfileKind::Smooth;
constexpr double kInf = std::numeric_limits<double>::infinity();

BoundaryState flip(const BoundaryState& s) {
  return {s.v, -s.a};
}

std::string num(double x) {  // as the error messages print numbers
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", x);
  return text;
}

// Dense samples: |v| ≤ V and v ≥ 0, |a| ≤ A, |j| ≤ J (1e-9 relative), C1 (and C2 for smooth), the start
// state, the pieces summing to the end state, and the exact end.
void check_between(const Profile& p, ProfileKind kind, const ProfileLimits& lim, double D,
                   const BoundaryState& s0, const BoundaryState& s1, int n = 4000) {
  const double T = p.duration(), dt = T / n, rel = 1e-9;
  MotionSample prev = p.sample(0);
  EXPECT_EQ(prev.p, 0);
  EXPECT_NEAR(prev.v, s0.v, 1e-12 * lim.v);
  if (kind == kSmooth) {
    EXPECT_NEAR(prev.a, s0.a, 1e-12 * lim.a);  // ramps jump to ±A at once
  }
  std::string bad;
  auto fail = [&](const char* what, double t) {
    if (bad.empty()) bad = std::string(what) + " at t = " + num(t) + " of " + num(T);
  };
  for (int k = 1; k <= n && T > 0; ++k) {
    const double t = k * dt;
    const MotionSample s = p.sample(t);
    if (s.v > lim.v * (1 + rel) || s.v < -rel * lim.v) fail("speed outside [0, V]", t);
    if (std::fabs(s.a) > lim.a * (1 + rel)) fail("acceleration above A", t);
    if (kind == kSmooth && std::fabs(s.j) > lim.j * (1 + rel)) fail("jerk above J", t);
    if (kind == kSmooth && std::fabs(s.a - prev.a) > lim.j * dt * (1 + 1e-6) + 1e-12 * lim.a)
      fail("acceleration jumps", t);
    if (std::fabs(s.v - prev.v) > lim.a * dt * (1 + 1e-6) + 1e-12 * lim.v) fail("velocity jumps", t);
    if (s.p - prev.p > lim.v * dt * (1 + 1e-6) + 1e-12 * D || s.p < prev.p - 1e-12 * D) fail("position", t);
    prev = s;
  }
  EXPECT_TRUE(bad.empty()) << bad;
  if (T > 0) {  // just before the end (by h) the pieces themselves must arrive at the end state
    const double h = T * 1e-12;
    const MotionSample e = p.sample(T - h);
    EXPECT_NEAR(e.p, D, 1e-9 * std::max(D, lim.v * lim.v / lim.a) + lim.v * h);
    EXPECT_NEAR(e.v, s1.v, 1e-9 * lim.v + lim.a * h);
    EXPECT_NEAR(e.a, s1.a, 1e-9 * lim.a + (kind == kRamp ? lim.a : lim.j * h));  // ramps: a jumps at the end
  }
  const MotionSample end = p.sample(T);
  EXPECT_EQ(end.p, D);
  EXPECT_EQ(end.v, s1.v);
  EXPECT_EQ(end.a, s1.a);
}

// The fastest profile of between()'s structure over a grid of cruise speeds in [0, V] (kInf: none fits).
double brute_force(ProfileKind kind, double D, const BoundaryState& s0, const BoundaryState& s1,
                   const ProfileLimits& lim, int n) {
  double best = kInf;
  for (int i = 0; i <= n; ++i) {
    const auto p = Profile::with_cruise_speed(kind, D, s0, s1, lim.v * i / n, lim);
    if (p.ok()) best = std::min(best, p->duration());
  }
  return best;
}

TEST(ProfileBetween, TimeAtPositionAndMaxSpeedAgreeWithDenseSampling) {
  // The look-ahead's two queries on a profile (lookahead.cpp's limit checks of a merged group): the time a
  // position is reached, and the largest speed over a time window — against sampling every 10 µs, on
  // random between() and stretched rest-to-rest profiles.
  std::mt19937 rng(9283);
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const ProfileLimits lim{1.0, 2.0, 20.0};
  int checked = 0;
  for (int n = 0; n < 100; ++n) {
    auto made = n % 3 == 0 ? Expected<Profile>(Profile::rest_to_rest(ProfileKind::Smooth, u(0.01, 2), lim))
                           : Profile::between(ProfileKind::Smooth, u(0.01, 2), {u(0, 1), u(-1, 1)},
                                              {u(0, 1), u(-1, 1)}, lim);
    if (!made) continue;
    Profile p = std::move(made).value();
    if (n % 3 == 0) p.stretch_to(p.duration() * u(1, 2));
    const double T = p.duration();
    for (int k = 0; k < 5; ++k) {
      const double t = u(0, T), s = p.sample(t).p;
      const double back = p.time_at_position(s);
      EXPECT_NEAR(p.sample(back).p, s, 1e-12) << n;
      EXPECT_LE(back, t + 1e-9) << n;  // the earliest time (a rest in between may hold the position)
      const double ta = u(0, T), tb = std::min(T, ta + u(0, T));
      double dense = 0;
      for (double x = ta; x <= tb; x += 1e-5) dense = std::max(dense, std::fabs(p.sample(x).v));
      dense = std::max(dense, std::fabs(p.sample(tb).v));
      EXPECT_GE(p.max_speed(ta, tb), dense - 1e-12) << n;
      EXPECT_LE(p.max_speed(ta, tb), dense + 1e-6) << n;  // 10 µs sampling misses at most a·10 µs²-ish
      ++checked;
    }
  }
  EXPECT_GT(checked, 150);
}

TEST(ProfileBetween, AtRestEqualsRestToRestInEveryRegime) {
  struct Regime {
    ProfileKind kind;
    ProfileLimits lim;
    double D;
  };
  const Regime regimes[] = {
      {kRamp, {1, 2, 0}, 3},      {kRamp, {1, 2, 0}, 0.2},       // V reached / triangle
      {kSmooth, {1, 2, 10}, 1},   {kSmooth, {1, 2, 10}, 0.5},    // V and A / A, not V
      {kSmooth, {1, 2, 10}, 0.1}, {kSmooth, {1, 2, 10}, 0.01},   // neither
      {kSmooth, {0.5, 4, 5}, 2},  {kSmooth, {0.5, 4, 5}, 0.05},  // V, not A / neither
  };
  for (const Regime& r : regimes) {
    SCOPED_TRACE(std::string(to_string(r.kind)) + " D = " + num(r.D));
    const Profile ref = Profile::rest_to_rest(r.kind, r.D, r.lim);
    const auto p = Profile::between(r.kind, r.D, {}, {}, r.lim);
    ASSERT_TRUE(p.ok()) << p.error();
    EXPECT_NEAR(p->duration(), ref.duration(), 1e-12);
    for (int k = 0; k <= 200; ++k) {
      const double t = ref.duration() * (k + 0.37) / 200;
      const MotionSample a = p->sample(t), b = ref.sample(t);
      EXPECT_NEAR(a.p, b.p, 1e-12);
      EXPECT_NEAR(a.v, b.v, 1e-12);
      EXPECT_NEAR(a.a, b.a, 1e-12);
      EXPECT_EQ(a.j, b.j);
    }
    check_between(*p, r.kind, r.lim, r.D, {}, {});
  }
}

TEST(ProfileBetween, PureCruiseAtV) {
  for (ProfileKind kind : {kRamp, kSmooth}) {
    const ProfileLimits lim{1.5, 2, 10};
    const auto p = Profile::between(kind, 0.7, {1.5, 0}, {1.5, 0}, lim);
    ASSERT_TRUE(p.ok()) << p.error();
    EXPECT_EQ(p->duration(), 0.7 / 1.5);
    EXPECT_EQ(p->sample(0.2).a, 0);
    EXPECT_NEAR(p->sample(0.2).p, 0.3, 1e-15);
    check_between(*p, kind, lim, 0.7, {1.5, 0}, {1.5, 0});
  }
}

TEST(ProfileBetween, RampClosedForms) {
  const ProfileLimits lim{1, 2, 0};
  const double A = 2, V = 1;
  {  // V reached with a cruise
    const double v0 = 0.3, v1 = 0.6, D = 2;
    const double T =
        (V - v0) / A + (V - v1) / A + (D - (V * V - v0 * v0) / (2 * A) - (V * V - v1 * v1) / (2 * A)) / V;
    const auto p = Profile::between(kRamp, D, {v0, 0}, {v1, 0}, lim);
    ASSERT_TRUE(p.ok()) << p.error();
    EXPECT_NEAR(p->duration(), T, 1e-14);
    check_between(*p, kRamp, lim, D, {v0, 0}, {v1, 0});
  }
  {  // a peak below V: (2·vp² − v0² − v1²)/(2A) = D
    const double v0 = 0.3, v1 = 0.6, D = 0.2, vp = std::sqrt(A * D + (v0 * v0 + v1 * v1) / 2);
    ASSERT_LT(vp, V);
    const auto p = Profile::between(kRamp, D, {v0, 0}, {v1, 0}, lim);
    ASSERT_TRUE(p.ok()) << p.error();
    EXPECT_NEAR(p->duration(), (vp - v0) / A + (vp - v1) / A, 1e-14);
    check_between(*p, kRamp, lim, D, {v0, 0}, {v1, 0});
  }
  {  // from V braking only: the cruise at V fills D beyond the braking distance
    const double v0 = V, v1 = 0.1, D = 0.5, brake = (v0 * v0 - v1 * v1) / (2 * A);
    const auto p = Profile::between(kRamp, D, {v0, 0}, {v1, 0}, lim);
    ASSERT_TRUE(p.ok()) << p.error();
    EXPECT_NEAR(p->duration(), (D - brake) / v0 + (v0 - v1) / A, 1e-14);
    check_between(*p, kRamp, lim, D, {v0, 0}, {v1, 0});
  }
}

// Smooth velocity change with A reached, a = 0 at both ends: Δv/A + A/J, covering the mean speed times that.
double change_time(double dv, double A, double J) {
  return dv >= A * A / J ? dv / A + A / J : 2 * std::sqrt(dv / J);
}

TEST(ProfileBetween, SmoothClosedForms) {
  const ProfileLimits lim{1, 2, 10};  // A²/J = 0.4
  const double V = 1, A = 2, J = 10;
  for (double v1 : {0.5, 0.9}) {  // end change with A reached / not (Δv = 0.1 < A²/J: 2·√(Δv/J))
    const double v0 = 0.2, D = 3;
    const double t0 = change_time(V - v0, A, J), t1 = change_time(V - v1, A, J);
    const double d0 = (V + v0) / 2 * t0, d1 = (V + v1) / 2 * t1;  // symmetric speed ramps
    const auto p = Profile::between(kSmooth, D, {v0, 0}, {v1, 0}, lim);
    ASSERT_TRUE(p.ok()) << p.error();
    EXPECT_NEAR(p->duration(), t0 + t1 + (D - d0 - d1) / V, 1e-14);
    check_between(*p, kSmooth, lim, D, {v0, 0}, {v1, 0});
  }
  {  // starting at a0 = A: hold A for (Δv − A²/(2J))/A, then jerk down for A/J; stop at the end
    const double v0 = 0.3, a0 = A, D = 2;
    const double hold = (V - v0 - A * A / (2 * J)) / A, tj = A / J;
    const double v_h = v0 + A * hold;
    const double d0 = v0 * hold + A * hold * hold / 2 + v_h * tj + A * tj * tj / 2 - J * tj * tj * tj / 6;
    const double t1 = change_time(V, A, J), d1 = V / 2 * t1;
    const auto p = Profile::between(kSmooth, D, {v0, a0}, {0, 0}, lim);
    ASSERT_TRUE(p.ok()) << p.error();
    EXPECT_NEAR(p->duration(), hold + tj + t1 + (D - d0 - d1) / V, 1e-14);
    check_between(*p, kSmooth, lim, D, {v0, a0}, {0, 0});
  }
}

TEST(ProfileBetween, TimeReversalGivesTheSameDuration) {
  const ProfileLimits lim{1, 2, 10};
  struct Ends {
    BoundaryState s0, s1;
    double D;
  };
  const Ends cases[] = {{{0.2, 1.0}, {0.7, -0.5}, 0.6},
                        {{0.9, -1.5}, {0.1, 0.3}, 0.4},
                        {{0.5, 2.0}, {0.5, -2.0}, 0.3},
                        {{0.0, 0.0}, {0.8, 1.2}, 1.5}};
  for (const Ends& e : cases) {
    const auto fwd = Profile::between(kSmooth, e.D, e.s0, e.s1, lim);
    const auto bwd = Profile::between(kSmooth, e.D, flip(e.s1), flip(e.s0), lim);
    ASSERT_TRUE(fwd.ok()) << fwd.error();
    ASSERT_TRUE(bwd.ok()) << bwd.error();
    EXPECT_NEAR(fwd->duration(), bwd->duration(), 1e-12);
    check_between(*fwd, kSmooth, lim, e.D, e.s0, e.s1);
  }
}

TEST(ProfileBetween, DipBelowTheNaturalSpeeds) {
  // Braking at −A into a short segment and leaving it at +A: a reaches 0 at v = 0.3 − A²/(2J) = 0.1 on both
  // sides, and a → 0 → +A straight through covers ∫(0.3 − 2t + 5t²) dt over 0.4 s = 1/15. Shorter
  // distances need a dip below 0.1: the jerk time is then spent at a lower speed (down to 0.0517 at vp = 0).
  const ProfileLimits lim{1, 2, 10};
  const BoundaryState s0{0.3, -2}, s1{0.3, 2};
  EXPECT_TRUE(Profile::with_cruise_speed(kSmooth, 1.0 / 15 + 1e-9, s0, s1, 0.1, lim).ok());
  for (double D : {0.055, 0.06, 0.065}) {
    SCOPED_TRACE("D = " + num(D));
    EXPECT_FALSE(Profile::with_cruise_speed(kSmooth, D, s0, s1, 0.1, lim).ok());
    const auto p = Profile::between(kSmooth, D, s0, s1, lim);
    ASSERT_TRUE(p.ok()) << p.error();
    check_between(*p, kSmooth, lim, D, s0, s1);
    double v_min = 1;
    for (int k = 0; k <= 1000; ++k) v_min = std::min(v_min, p->sample(p->duration() * k / 1000).v);
    EXPECT_LT(v_min, 0.1 - 1e-3);
    EXPECT_LE(p->duration(), brute_force(kSmooth, D, s0, s1, lim, 4000) * (1 + 1e-9));
  }
  EXPECT_FALSE(Profile::between(kSmooth, 0.05, s0, s1, lim).ok());
}

TEST(ProfileBetween, UnreachableEndStatesSayWhyAndTheBestSpeed) {
  const ProfileLimits lim{1, 2, 10};
  {  // from V, stopping over less than the braking distance V²/(2A) = 0.25
    const auto p = Profile::between(kRamp, 0.16, {1, 0}, {0, 0}, lim);
    ASSERT_FALSE(p.ok());
    EXPECT_NE(p.error().find("too short to brake"), std::string::npos) << p.error();
    EXPECT_NE(p.error().find("end speed is " + num(std::sqrt(1 - 2 * 2 * 0.16))), std::string::npos)
        << p.error();
  }
  {  // from rest to V over less than V²/(2A)
    const auto p = Profile::between(kRamp, 0.09, {0, 0}, {1, 0}, lim);
    ASSERT_FALSE(p.ok());
    EXPECT_NE(p.error().find("too short to accelerate"), std::string::npos) << p.error();
    EXPECT_NE(p.error().find("end speed is " + num(std::sqrt(2 * 2 * 0.09))), std::string::npos) << p.error();
  }
  {  // smooth: braking from V to 0 takes (V/2)·(V/A + A/J) = 0.35
    const auto p = Profile::between(kSmooth, 0.3, {1, 0}, {0, 0}, lim);
    ASSERT_FALSE(p.ok());
    EXPECT_NE(p.error().find("too short to brake"), std::string::npos) << p.error();
    const auto q = Profile::between(kSmooth, 0.3, {0, 0}, {1, 0}, lim);
    ASSERT_FALSE(q.ok());
    const double best = Profile::reachable_speed(kSmooth, 0.3, {0, 0}, lim);
    EXPECT_NE(q.error().find("too short to accelerate; the best reachable end speed is " + num(best)),
              std::string::npos)
        << q.error();
    EXPECT_TRUE(Profile::between(kSmooth, 0.35 * (1 + 1e-9), {1, 0}, {0, 0}, lim).ok());
  }
}

TEST(ProfileBetween, RefusesInvalidInput) {
  const ProfileLimits lim{1, 2, 10};
  EXPECT_FALSE(Profile::between(kRamp, 1, {0.5, 0.1}, {0, 0}, lim).ok());      // ramps: a = 0 at the ends
  EXPECT_FALSE(Profile::between(kSmooth, -1, {0, 0}, {0, 0}, lim).ok());       // backwards
  EXPECT_FALSE(Profile::between(kSmooth, 1, {1.1, 0}, {0, 0}, lim).ok());      // above V
  EXPECT_FALSE(Profile::between(kSmooth, 1, {0.5, 2.1}, {0, 0}, lim).ok());    // above A
  EXPECT_FALSE(Profile::between(kSmooth, 1, {1, 0.5}, {0, 0}, lim).ok());      // would exceed V at once
  EXPECT_FALSE(Profile::between(kSmooth, 1, {0, 0}, {0, 0.5}, lim).ok());      // came from v < 0
  EXPECT_FALSE(Profile::between(kSmooth, 1, {0, 0}, {0, 0}, {1, 2, 0}).ok());  // no jerk limit
  const auto p = Profile::between(kRamp, 1, {0, 0}, {0.5, 1}, lim);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().find("ramp profiles need a = 0"), std::string::npos) << p.error();
}

TEST(ProfileBetween, StretchIsANoOpWithMovingEnds) {
  const ProfileLimits lim{1, 2, 10};
  auto p = Profile::between(kSmooth, 1, {0.5, 0}, {0.2, 0}, lim);
  ASSERT_TRUE(p.ok());
  EXPECT_FALSE(p->rests_at_ends());
  const double T = p->duration();
  p.value().stretch_to(2 * T);
  EXPECT_EQ(p->duration(), T);
  auto rest = Profile::between(kSmooth, 1, {}, {}, lim);
  ASSERT_TRUE(rest.ok());
  EXPECT_TRUE(rest->rests_at_ends());
  rest.value().stretch_to(2 * rest->duration());
  EXPECT_DOUBLE_EQ(rest->duration(), 2 * Profile::rest_to_rest(kSmooth, 1, lim).duration());
}

TEST(ProfileBetween, ZeroDistance) {
  const ProfileLimits lim{1, 2, 10};
  const auto p = Profile::between(kSmooth, 0, {0.4, 0}, {0.4, 0}, lim);
  ASSERT_TRUE(p.ok()) << p.error();
  EXPECT_EQ(p->duration(), 0);
  EXPECT_EQ(p->sample(0).v, 0.4);
  EXPECT_FALSE(Profile::between(kSmooth, 0, {0.4, 0}, {0.3, 0}, lim).ok());
}

// reachable_speed: the profile between() builds to it has exactly the distance (the pieces arrive at D with
// no cruise); 1 % faster is infeasible. max_entry_speed the same backwards.
void check_reachable(ProfileKind kind, double D, const BoundaryState& from, const ProfileLimits& lim) {
  SCOPED_TRACE(std::string(to_string(kind)) + " D = " + num(D) + " v0 = " + num(from.v) +
               " a0 = " + num(from.a));
  const double v = Profile::reachable_speed(kind, D, from, lim);
  ASSERT_LE(v, lim.v);
  const auto p = Profile::between(kind, D, from, {v, 0}, lim);
  if (!p.ok() && kind == kSmooth) {  // documented: bringing a to 0 alone takes longer than D
    EXPECT_EQ(v, from.v + from.a * std::fabs(from.a) / (2 * lim.j)) << p.error();
    EXPECT_NE(from.a, 0);
    return;
  }
  ASSERT_TRUE(p.ok()) << p.error();
  check_between(*p, kind, lim, D, from, {v, 0}, 2000);
  if (v < lim.v / 1.01) {  // no cruise: the last piece ends at D at full acceleration
    EXPECT_NEAR(p->sample(p->duration() * (1 - 1e-12)).p, D, 1e-9 * D);
    EXPECT_FALSE(Profile::between(kind, D, from, {1.01 * v, 0}, lim).ok());
  }
  const double u = Profile::max_entry_speed(kind, D, from.v, lim);
  const auto q = Profile::between(kind, D, {u, 0}, {from.v, 0}, lim);
  ASSERT_TRUE(q.ok()) << q.error();
  if (u < lim.v / 1.01) {
    EXPECT_FALSE(Profile::between(kind, D, {1.01 * u, 0}, {from.v, 0}, lim).ok());
  }
}

TEST(ProfileBetween, ReachableSpeedAndMaxEntrySpeed) {
  const ProfileLimits lim{1, 2, 10};
  // Ramp closed form √(v0² + 2·A·D), capped at V.
  EXPECT_DOUBLE_EQ(Profile::reachable_speed(kRamp, 0.1, {0.3, 0}, lim), std::sqrt(0.09 + 0.4));
  EXPECT_EQ(Profile::reachable_speed(kRamp, 5, {0.3, 0}, lim), 1);
  EXPECT_DOUBLE_EQ(Profile::max_entry_speed(kRamp, 0.1, 0.3, lim), std::sqrt(0.09 + 0.4));
  // Smooth, from rest with A reached: v² + (A²/J)·v = 2·A·D (rest_to_rest's half), v = 0.8 at D = 0.24.
  EXPECT_NEAR(Profile::reachable_speed(kSmooth, 0.24, {0, 0}, lim), 0.8, 1e-14);
  // Without A reached: D = J·s³, v = J·s² (s = 0.1: D = 0.01, v = 0.1).
  EXPECT_NEAR(Profile::reachable_speed(kSmooth, 0.01, {0, 0}, lim), 0.1, 1e-14);
  const BoundaryState starts[] = {{0, 0}, {0.3, 0}, {0.9, 0}, {0.3, 1.5}, {0.5, -1.0}, {0.1, 0.2}};
  for (double D : {1e-4, 0.01, 0.05, 0.2, 0.5, 2.0})
    for (const BoundaryState& from : starts) {
      check_reachable(kSmooth, D, from, lim);
      if (from.a == 0) {
        check_reachable(kRamp, D, from, lim);
        // The closed form agrees with the bisection the same call takes for a ≠ 0 (a = 1e-300: same state).
        EXPECT_NEAR(Profile::reachable_speed(kSmooth, D, from, lim),
                    Profile::reachable_speed(kSmooth, D, {from.v, 1e-300}, lim), 1e-12);
      }
    }
}

struct Case {
  ProfileKind kind;
  ProfileLimits lim;
  double D;
  BoundaryState s0, s1;
};

std::string describe(const Case& c) {
  return std::string(to_string(c.kind)) + " V = " + num(c.lim.v) + " A = " + num(c.lim.a) +
         " J = " + num(c.lim.j) + " D = " + num(c.D) + " start (" + num(c.s0.v) + ", " + num(c.s0.a) +
         ") end (" + num(c.s1.v) + ", " + num(c.s1.a) + ")";
}

Case random_case(std::mt19937& rng, ProfileKind kind) {
  auto U = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  Case c{kind, {U(0.2, 3), U(0.2, 5), U(0.5, 50)}, 0, {}, {}};
  const double V = c.lim.v, A = c.lim.a;
  c.D = V * V / A * std::pow(10.0, U(-3, 1));
  auto speed = [&] {
    const double r = U(0, 1);
    return r < 0.15 ? 0.0 : r < 0.3 ? V : U(0, V);
  };
  auto acc = [&] { return kind == kRamp || U(0, 1) < 0.4 ? 0.0 : U(-A, A); };
  c.s0 = {speed(), acc()};
  c.s1 = {speed(), acc()};
  return c;
}

bool valid_ends(const Case& c) {  // the acceleration can be brought to 0 within 0 ≤ v ≤ V
  auto natural = [&](const BoundaryState& s) { return s.v + s.a * std::fabs(s.a) / (2 * c.lim.j); };
  const double n0 = natural(c.s0), n1 = natural(flip(c.s1));
  return c.kind == kRamp || (n0 >= 0 && n0 <= c.lim.v && n1 >= 0 && n1 <= c.lim.v);
}

TEST(ProfileBetween, RandomCasesAreFeasibleLimitedAndFastest) {
  std::mt19937 rng(42);
  int feasible = 0, infeasible = 0, invalid = 0, dips = 0;
  for (int n = 0; n < 6000; ++n) {
    const Case c = random_case(rng, n % 3 == 0 ? kRamp : kSmooth);
    SCOPED_TRACE(describe(c));
    const auto p = Profile::between(c.kind, c.D, c.s0, c.s1, c.lim);
    if (!valid_ends(c)) {
      EXPECT_FALSE(p.ok());
      ++invalid;
      continue;
    }
    const bool rest_acc = c.s0.a == 0 && c.s1.a == 0;
    const double reach = Profile::reachable_speed(c.kind, c.D, c.s0, c.lim);
    const double entry = Profile::max_entry_speed(c.kind, c.D, c.s1.v, c.lim);
    const double best_grid = brute_force(c.kind, c.D, c.s0, c.s1, c.lim, 400);
    const auto rev = Profile::between(c.kind, c.D, flip(c.s1), flip(c.s0), c.lim);
    ASSERT_EQ(p.ok(), rev.ok());
    if (!p.ok()) {
      ++infeasible;
      EXPECT_EQ(best_grid, kInf) << p.error();  // no cruise speed on the grid fits either
      if (rest_acc) {
        if (c.s1.v >= c.s0.v) {
          EXPECT_GT(c.s1.v, reach * (1 - 1e-9)) << p.error();
        } else {
          EXPECT_GT(c.s0.v, entry * (1 - 1e-9)) << p.error();
        }
      }
      continue;
    }
    ++feasible;
    const double T = p->duration();
    if (rest_acc) {
      if (c.s1.v >= c.s0.v) {
        EXPECT_LE(c.s1.v, reach * (1 + 1e-9));
      } else {
        EXPECT_LE(c.s0.v, entry * (1 + 1e-9));
      }
    }
    EXPECT_LE(T, best_grid * (1 + 1e-9) + 1e-12);
    EXPECT_NEAR(rev->duration(), T, 1e-9 * T + 1e-12);
    const double v_lo = std::max(c.s0.v + c.s0.a * std::fabs(c.s0.a) / (2 * c.lim.j),
                                 c.s1.v - c.s1.a * std::fabs(c.s1.a) / (2 * c.lim.j));
    if (c.kind == kSmooth &&
        !Profile::with_cruise_speed(c.kind, c.D, c.s0, c.s1, std::min(v_lo, c.lim.v), c.lim).ok())
      ++dips;
    check_between(*p, c.kind, c.lim, c.D, c.s0, c.s1, 2000);
    if (HasFailure()) return;
  }
  std::printf("random cases: %d feasible (%d dips below the natural speeds), %d unreachable, %d refused\n",
              feasible, dips, infeasible, invalid);
  EXPECT_GT(feasible, 2000);
  EXPECT_GT(infeasible, 300);
}

}  // namespace
}  // namespace rds
