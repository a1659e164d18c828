// Fly-by: the blended contour stays inside the zone, velocity is continuous (acceleration too for smooth),
// every joint limit holds at every sample, and the corner is really cut; LIN-LIN, LIN-CIRC, CIRC-LIN,
// PTP-PTP, PTP-LIN, LIN-PTP. Zones that do not fit give an exact stop with a warning, or an error when
// strict; a fly-by waits for the next motion ("need more data").
#include <gtest/gtest.h>

#include "sim/rcs/blend.hpp"
#include "sim/rcs/program_json.hpp"
#include "tests/fixtures/build_paths.hpp"
#include "tests/rcs/rcs_fixture.hpp"

namespace rds {
namespace {

using test::deg;
using test::expect_within_limits;

class FlybyTest : public test::RcsTest {
 protected:
  PlanResult run(std::vector<MotionSpec> motions, ProfileKind kind = ProfileKind::Smooth) {
    Program p;
    p.q_start = q0;
    p.settings = settings;
    for (MotionSpec& s : motions) s.speeds.planner = kind;
    p.motions = std::move(motions);
    return plan_program(m, p);
  }
  // Smallest distance of the command TCP from a point, over all samples.
  static double closest(const PlanResult& r, const Vec3& x) {
    double d = 1e9;
    for (const IpoSample& s : r.samples) d = std::min(d, (s.X_WT.translation() - x).norm());
    return d;
  }
  static double distance_from_segment(const Vec3& x, const Vec3& a, const Vec3& b) {
    const Vec3 d = b - a;
    const double s = std::clamp((x - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (x - a - s * d).norm();
  }
};

TEST_F(FlybyTest, LinLinStaysInTheZoneAndCutsTheCorner) {
  const double zone = 0.02;
  const Iso3 A = shifted(Vec3(0, 0.15, 0)), B = shifted(Vec3(-0.1, 0.15, 0.1));
  for (const ProfileKind kind : {ProfileKind::Smooth, ProfileKind::Ramp}) {
    const PlanResult exact = run({lin(A), lin(B)}, kind);
    const PlanResult r = run({lin(A, Approx::distance(zone)), lin(B)}, kind);
    ASSERT_TRUE(r.ok);
    EXPECT_TRUE(r.messages.empty()) << r.messages[0].text;
    ASSERT_EQ(r.timing.size(), 2u);
    EXPECT_TRUE(r.timing[0].flyby);
    EXPECT_LT(r.duration(), exact.duration() - 0.05);  // no stop at the corner
    const Vec3 c = A.translation();
    EXPECT_GT(closest(r, c), 0.002);  // the corner is cut …
    for (const IpoSample& s : r.samples) {
      const Vec3 x = tcp_in_world(*m, s.q).translation();
      // … every sample is on one of the two lines, or inside the zone around the corner.
      const double off_path = std::min(distance_from_segment(x, X0.translation(), c),
                                       distance_from_segment(x, c, B.translation()));
      if (off_path > 1e-9) {
        EXPECT_LE((x - c).norm(), zone + 1e-9) << "t = " << s.t;
      }
    }
    expect_within_limits(*m, r.samples, settings.ipo_cycle, kind == ProfileKind::Smooth);
    EXPECT_LT((r.samples.back().X_WT.translation() - B.translation()).norm(), 1e-9);
  }
}

TEST_F(FlybyTest, AZoneOfExactlyHalfTheMotionFits) {
  // C_DIS 10 mm on 20 mm LINs: half of the motion, allowed (it was refused by the round-off of the path
  // length), by superposition (depth 0) and by the look-ahead (depth 3).
  for (const Vec3& dir : {Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(0, 1, 1), Vec3(1, 2, 3), Vec3(-3, 1, 2)}) {
    const Vec3 a = 0.02 * dir.normalized();
    const Iso3 A = shifted(a), B = shifted(a + Vec3(0, 0, -0.03));
    for (const int depth : {0, 3}) {
      settings.lookahead_depth = depth;
      const PlanResult r = run({lin(A, Approx::distance(0.01)), lin(B)}, ProfileKind::Smooth);
      ASSERT_TRUE(r.ok);
      for (const RcsMessage& msg : r.messages)
        EXPECT_NE(msg.code, RcsCode::FlybyNotPossible) << "depth " << depth << ": " << msg.text;
      EXPECT_TRUE(r.timing[0].flyby) << "depth " << depth;
    }
  }
}

TEST_F(FlybyTest, LinCircAndCircLinStayInTheZone) {
  const double zone = 0.015;
  // A quarter circle (centre X0 + (0, 0.06, 0), r = 0.06 m) leaving A along −x and arriving at C along −y;
  // the lines meet it at right angles.
  const Iso3 A = shifted(Vec3(0, 0.12, 0)), C = shifted(Vec3(-0.06, 0.06, 0)),
             D = shifted(Vec3(-0.01, 0.06, 0));
  const Vec3 via = X0.translation() + Vec3(-0.06 * std::sqrt(0.5), 0.06 + 0.06 * std::sqrt(0.5), 0);
  const PlanResult r = run({lin(A, Approx::distance(zone)), circ(via, C, Approx::distance(zone)), lin(D)});
  ASSERT_TRUE(r.ok) << r.messages.back().text;
  EXPECT_TRUE(r.messages.empty()) << r.messages[0].text;
  EXPECT_TRUE(r.timing[0].flyby);
  EXPECT_TRUE(r.timing[1].flyby);
  for (int i = 0; i < 2; ++i) {  // blend i runs from the next motion's start to this motion's end
    const Vec3 corner = (i == 0 ? A : C).translation();
    EXPECT_GT(closest(r, corner), 0.001);
    int inside = 0;
    for (const IpoSample& s : r.samples) {
      if (s.t < r.timing[i + 1].start_s - 1e-9 || s.t > r.timing[i].end_s + 1e-9) continue;
      EXPECT_LE((s.X_WT.translation() - corner).norm(), zone + 1e-9) << "t = " << s.t;
      ++inside;
    }
    EXPECT_GT(inside, 3);
  }
  expect_within_limits(*m, r.samples, settings.ipo_cycle, true);
}

TEST_F(FlybyTest, PtpPtpBlendsInJointSpace) {
  // Every axis keeps its direction at the corner: the blend sums accelerations of opposite sign.
  const VecX a = deg({-20, 60, -120, 40, 20, 20}), b = deg({-50, 70, -100, 70, 5, 60});
  for (const ProfileKind kind : {ProfileKind::Smooth, ProfileKind::Ramp}) {
    const PlanResult exact = run({ptp(a), ptp(b)}, kind);
    const PlanResult r = run({ptp(a, Approx::ptp(1.0)), ptp(b)}, kind);
    ASSERT_TRUE(r.ok);
    for (const RcsMessage& msg : r.messages) EXPECT_EQ(msg.code, RcsCode::FlybyZoneReduced) << msg.text;
    EXPECT_TRUE(r.timing[0].flyby);
    EXPECT_LT(r.duration(), exact.duration() - 0.05);
    double nearest = 1e9;  // in joint space the corner is cut as well
    for (const IpoSample& s : r.samples) nearest = std::min(nearest, (s.q - a).norm());
    EXPECT_GT(nearest, 1e-3);
    expect_within_limits(*m, r.samples, settings.ipo_cycle, kind == ProfileKind::Smooth);
    EXPECT_LT((r.samples.back().q - b).norm(), 1e-12);
  }
}

TEST_F(FlybyTest, AnAxisThatReversesLimitsThePtpBlend) {
  // A6 turns back at the corner: superposed, its deceleration and acceleration add up. The blend is cut
  // back until every limit holds (smooth: shorter; ramp: the full acceleration at once, so no blend).
  const VecX a = deg({-20, 30, -120, 40, 30, 20}), b = deg({20, 60, -150, -20, 50, -40});
  for (const ProfileKind kind : {ProfileKind::Smooth, ProfileKind::Ramp}) {
    const PlanResult r = run({ptp(a, Approx::ptp(1.0)), ptp(b)}, kind);
    ASSERT_TRUE(r.ok);
    ASSERT_EQ(r.messages.size(), 1u);
    EXPECT_EQ(r.messages[0].code,
              kind == ProfileKind::Smooth ? RcsCode::FlybyZoneReduced : RcsCode::FlybyNotPossible);
    EXPECT_NE(r.messages[0].text.find("its acceleration limit"), std::string::npos) << r.messages[0].text;
    EXPECT_EQ(r.timing[0].flyby, kind == ProfileKind::Smooth);
    expect_within_limits(*m, r.samples, settings.ipo_cycle, kind == ProfileKind::Smooth);
  }
}

TEST_F(FlybyTest, PtpLinAndLinPtpFlyBy) {
  const VecX start_lin = deg({0, 45, -140, 10, 35, -10});
  const Iso3 P = tcp_in_world(*m, start_lin);
  Iso3 L = P;
  L.translation() += Vec3(0, 0.15, 0.05);
  const PlanResult r = run({ptp(start_lin, Approx::ptp(0.5)), lin(L, Approx::distance(0.03)), ptp(q0)});
  ASSERT_TRUE(r.ok) << r.messages.back().text;
  for (const RcsMessage& msg : r.messages) EXPECT_EQ(msg.severity, Severity::Warning) << msg.text;
  EXPECT_TRUE(r.timing[0].flyby);
  EXPECT_TRUE(r.timing[1].flyby);
  EXPECT_GT(closest(r, P.translation()), 1e-4);
  EXPECT_GT(closest(r, L.translation()), 1e-4);
  expect_within_limits(*m, r.samples, settings.ipo_cycle, true);
}

TEST_F(FlybyTest, TheShippedProgramsAreFasterWithFlyByThanWithExactStops) {
  // The examples through the whole planner: every fly-by of models/programs/ happens, within every limit,
  // and saves cycle time over the same program with exact stops (a PTP in a blend runs with half its
  // jerk limits, which costs time; the blends must more than pay for it).
  for (const auto& [model_file, program_file] :
       {std::pair{"puma560.json", "puma_corner.json"}, std::pair{"kr16.json", "kr16_pick_place.json"}}) {
    const RobotModelPtr model = test::load(model_file);
    auto program = load_program(rds::test::source_dir() + "/models/programs/" + program_file, *model);
    ASSERT_TRUE(program.ok()) << program.error();
    const PlanResult flyby = plan_program(model, *program);
    ASSERT_TRUE(flyby.ok);
    for (const RcsMessage& msg : flyby.messages) ADD_FAILURE() << program_file << ": " << msg.text;
    for (size_t i = 0; i < flyby.timing.size(); ++i)
      EXPECT_EQ(flyby.timing[i].flyby, program->motions[i].approx.any())
          << program_file << " motion " << i + 1;
    expect_within_limits(*model, flyby.samples, program->settings.ipo_cycle, true);
    for (MotionSpec& s : program.value().motions) s.approx = {};
    const PlanResult exact = plan_program(model, *program);
    EXPECT_LT(flyby.duration(), exact.duration() - 0.3) << program_file;
  }
}

TEST_F(FlybyTest, ZoneLargerThanHalfASegmentFallsBackToAnExactStop) {
  settings.lookahead_depth = 0;  // the superposition fly-by (the look-ahead shrinks the zone instead)
  const Iso3 A = shifted(Vec3(0, 0.03, 0)), B = shifted(Vec3(-0.1, 0.03, 0));
  const PlanResult r = run({lin(A, Approx::distance(0.02)), lin(B)});  // 20 mm zone on a 30 mm line
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(test::RcsTest::codes(r.messages), std::vector<RcsCode>{RcsCode::FlybyNotPossible});
  EXPECT_NE(
      r.messages[0].text.find("motion 1 (LIN): fly-by not possible, exact stop instead: the zone C_DIS = "
                              "20 mm is more than half of motion 1 (LIN) (15 mm)"),
      std::string::npos)
      << r.messages[0].text;
  EXPECT_FALSE(r.timing[0].flyby);
  EXPECT_LT(closest(r, A.translation()), 1e-9);  // stops on the corner
  settings.strict = true;                        // the paper's RCS module: an error
  const PlanResult strict = run({lin(A, Approx::distance(0.02)), lin(B)});
  EXPECT_FALSE(strict.ok);
  EXPECT_EQ(strict.messages.back().code, RcsCode::FlybyImpossibleStrict);
}

TEST_F(FlybyTest, VelocityFlybyOnAVeryShortLineIsNotPossible) {
  // Section 8.1 of the paper: a 5 mm line never reaches half the programmed 0.3 m/s.
  const Iso3 A = shifted(Vec3(0, 0.1, 0)), B = shifted(Vec3(0, 0.105, 0)), C = shifted(Vec3(-0.1, 0.105, 0));
  const PlanResult r = run({lin(A, Approx::velocity(0.5)), lin(B, Approx::velocity(0.5)), lin(C)});
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(r.timing[0].flyby);   // the long line flies into the short one …
  EXPECT_FALSE(r.timing[1].flyby);  // … which cannot fly by itself
  ASSERT_EQ(test::RcsTest::codes(r.messages), std::vector<RcsCode>{RcsCode::FlybyNotPossible});
  EXPECT_NE(r.messages[0].text.find("too short for velocity fly-by"), std::string::npos)
      << r.messages[0].text;
}

TEST_F(FlybyTest, VelocityFlybyAtOneHundredPercentIsMetByALineThatReachesItsSpeed) {
  // C_VEL 100 %: the blend starts where the line leaves its programmed speed. Rounding the profile up to
  // whole IPO cycles cruises it at T/T' of that speed, which once read as "too short for velocity fly-by"
  // (102) on every such motion; the criterion allows for the rounding (1 − ipo/T').
  settings.lookahead_depth = 0;
  MotionSpec a = lin(shifted(Vec3(0, 0.25, 0)), Approx::velocity(1.0));
  MotionSpec b = lin(shifted(Vec3(-0.06, 0.40, 0)));  // on at 22°
  a.speeds.vel_cp = b.speeds.vel_cp = 0.5;
  const PlanResult r = run({a, b});
  ASSERT_TRUE(r.ok);
  for (const RcsMessage& msg : r.messages) ADD_FAILURE() << msg.text;
  ASSERT_TRUE(r.timing[0].flyby);
  // The blend starts as the line begins to brake: the cycle before it still runs at the cruise speed.
  const long k = std::lround(r.timing[1].start_s / settings.ipo_cycle);
  auto speed = [&](long i) {
    return (r.samples[i].X_WT.translation() - r.samples[i - 1].X_WT.translation()).norm() /
           settings.ipo_cycle;
  };
  double cruise = 0;
  for (long i = 1; i < k; ++i) cruise = std::max(cruise, speed(i));
  EXPECT_GT(cruise, 0.5 * (1 - 1e-3) * (1 - settings.ipo_cycle / r.timing[0].end_s));
  EXPECT_GT(speed(k - 1), 0.98 * cruise);
}

TEST_F(FlybyTest, NeedsTheNextMotionBeforeTheBlend) {
  settings.lookahead_depth = 0;  // the superposition fly-by; lookahead_chain_test.cpp has the look-ahead's
  Interpolator ip(m, settings, q0);
  ASSERT_TRUE(ip.add(lin(shifted(Vec3(0, 0.15, 0)), Approx::distance(0.02))));
  IpoSample s;
  int emitted = 0;
  IpoStatus st;
  while ((st = ip.next(s)) == IpoStatus::Ok) ++emitted;
  EXPECT_EQ(st, IpoStatus::NeedMoreData);  // stops short of the zone, without a sample
  EXPECT_GT(emitted, 10);
  const double t_wait = s.t;
  EXPECT_LT((s.X_WT.translation() - X0.translation()).norm(), 0.15 - 0.02 + 1e-9);
  EXPECT_EQ(ip.next(s), IpoStatus::NeedMoreData);  // asking again changes nothing
  ASSERT_TRUE(ip.add(lin(shifted(Vec3(-0.1, 0.15, 0)))));
  ASSERT_EQ(ip.next(s), IpoStatus::Ok);
  EXPECT_NEAR(s.t, t_wait + settings.ipo_cycle, 1e-12);  // continues where it waited
  while ((st = ip.next(s)) == IpoStatus::Ok) {
  }
  EXPECT_EQ(st, IpoStatus::Final);
  EXPECT_EQ(ip.next(s), IpoStatus::Idle);
  // The last motion asks for fly-by but nothing follows: finish() turns it into an exact stop with a warning.
  ASSERT_TRUE(ip.add(lin(shifted(Vec3(-0.1, 0, 0)), Approx::distance(0.02))));
  while (ip.next(s) == IpoStatus::Ok) {
  }
  ip.finish();
  while ((st = ip.next(s)) == IpoStatus::Ok) {
  }
  EXPECT_EQ(st, IpoStatus::Final);
  EXPECT_LT((s.X_WT.translation() - shifted(Vec3(-0.1, 0, 0)).translation()).norm(), 1e-9);
  EXPECT_EQ(ip.messages().back().code, RcsCode::FlybyNoNextMotion);
}

TEST_F(FlybyTest, ARefusedMotionLeavesTheInterpolatorUsable) {
  Interpolator ip(m, settings, q0);
  EXPECT_FALSE(ip.add(ptp(deg({0, 30, 60, 0, 0, 0}))));  // beyond A3's limit
  MotionSpec nan = lin(shifted(Vec3(0, 0.1, 0)));
  nan.speeds.vel_cp = std::nan("");
  EXPECT_FALSE(ip.add(nan));
  EXPECT_EQ(ip.messages().back().code, RcsCode::InvalidRequest);
  EXPECT_NE(ip.messages().back().text.find("vel_cp: must be in [0.0001, 10] m/s (got nan)"),
            std::string::npos)
      << ip.messages().back().text;
  MotionSpec typo = lin(shifted(Vec3(0, 0.1, 0)));
  typo.speeds.vel_cp = 1e9;
  EXPECT_FALSE(ip.add(typo));
  EXPECT_EQ(ip.motions_added(), 0);
  EXPECT_TRUE(ip.add(lin(shifted(Vec3(0, 0.1, 0)))));
  IpoSample s;
  IpoStatus st;
  while ((st = ip.next(s)) == IpoStatus::Ok) {
  }
  EXPECT_EQ(st, IpoStatus::Final);
  EXPECT_LT((s.X_WT.translation() - shifted(Vec3(0, 0.1, 0)).translation()).norm(), 1e-9);
}

}  // namespace
}  // namespace rds
