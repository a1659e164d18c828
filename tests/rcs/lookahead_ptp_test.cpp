// The joint-space look-ahead (issue #13): PTP chains with C_PTP (lookahead_chain.hpp, Space::Joints) and
// their blend contour (JointBlend, blend_curve.hpp). The random PTP chains are in lookahead_random_test.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/rcs/blend_curve.hpp"
#include "tests/rcs/rcs_fixture.hpp"

namespace rds {
namespace {

using test::deg;

class LookaheadPtpTest : public test::RcsTest {
 protected:
  PlanResult run(const std::vector<MotionSpec>& motions, int depth = 3) const {
    Program p;
    p.q_start = q0;
    p.settings = settings;
    p.settings.lookahead_depth = depth;
    p.motions = motions;
    return plan_program(m, p);
  }
  // The joint travel [rad] along the program's straight joint line Δ, from sample speeds: the path speed.
  static double joint_speed(const IpoSample& s) { return s.qd.norm(); }
};

TEST(JointBlend, MatchesBothLinesAtItsEndsWithItsClosedFormDerivatives) {
  const VecX P = (VecX(3) << 0.2, -0.1, 0.4).finished();
  const VecX uA = (VecX(3) << 1, 2, -1).finished().normalized(),
             uB = (VecX(3) << -1, 1, 2).finished().normalized();
  const double d = 0.15;
  const JointBlend b(P, uA, uB, d);
  ASSERT_DOUBLE_EQ(b.length(), 2 * d);
  VecX q, qs, qss;
  b.at(0, q, qs, qss);  // the entry: on A, d before the corner, A's direction, no curvature
  EXPECT_LT((q - (P - d * uA)).norm(), 1e-15);
  EXPECT_LT((qs - uA).norm(), 1e-15);
  EXPECT_LT(qss.norm(), 1e-15);
  b.at(2 * d, q, qs, qss);  // the exit: on B, d after it
  EXPECT_LT((q - (P + d * uB)).norm(), 1e-15);
  EXPECT_LT((qs - uB).norm(), 1e-15);
  EXPECT_LT(qss.norm(), 1e-15);
  // Central differences of q and q' agree with q' and q'' inside; the bounds hold every sample and are
  // reached (q'' at the middle: |W'| = 1/d there, so |q''| = |u_B − u_A|/d); each axis stays within
  // d·max(|u_A|, |u_B|) of the corner.
  const double h = 1e-6;
  VecX bs, bss, bsss;
  b.bounds(0, 2 * d, bs, bss, bsss);
  VecX seen_s = uA.cwiseAbs().cwiseMax(uB.cwiseAbs()), seen_ss = VecX::Zero(3);  // the ends
  for (int k = 1; k < 200; ++k) {
    const double sigma = 2 * d * k / 200.0;
    VecX q1, s1, ss1, q2, s2, ss2;
    b.at(sigma, q, qs, qss);
    b.at(sigma - h, q1, s1, ss1);
    b.at(sigma + h, q2, s2, ss2);
    EXPECT_LT(((q2 - q1) / (2 * h) - qs).norm(), 1e-8) << sigma;
    if (std::fabs(sigma - d) > 2 * h) EXPECT_LT(((s2 - s1) / (2 * h) - qss).norm(), 1e-6) << sigma;
    seen_s = seen_s.cwiseMax(qs.cwiseAbs()), seen_ss = seen_ss.cwiseMax(qss.cwiseAbs());
    for (int i = 0; i < 3; ++i)
      EXPECT_LE(std::fabs(q[i] - P[i]), d * std::max(std::fabs(uA[i]), std::fabs(uB[i])) + 1e-15);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(seen_s[i], bs[i], 1e-15);  // at an end
    EXPECT_LE(seen_ss[i], bss[i] + 1e-12);
    EXPECT_NEAR(bss[i], std::fabs(uB[i] - uA[i]) / d, 1e-12);
    EXPECT_NEAR(bsss[i], std::fabs(uB[i] - uA[i]) / (d * d), 1e-12);
  }
  // A part of the blend: its own, lower bounds (the first eighth: |W'| ≤ ½ of its peak at ŝ = 1/8 … 4·⅛).
  b.bounds(0, d / 4, bs, bss, bsss);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(bss[i], 0.5 * std::fabs(uB[i] - uA[i]) / (2 * d), 1e-12);
}

TEST_F(LookaheadPtpTest, CollinearPtpsWithCptpMoveLikeOnePtpOfTheSummedLength) {
  // Three PTPs along one joint line, C_PTP 50 %: the chain keeps the speed through both junctions (no dip:
  // the joint speed rises once and falls once) and lasts as long as the one PTP to the end, within an IPO
  // cycle (a PTP of the Puma's proportional axis limits is itself a straight joint line). Superposition
  // (depth 0) dips and takes longer.
  const VecX delta = deg({30, -12, 24, 45, -20, 36});
  const std::vector<MotionSpec> chain = {ptp(q0 + delta / 3, Approx::ptp(0.5)),
                                         ptp(q0 + 2 * delta / 3, Approx::ptp(0.5)), ptp(q0 + delta)};
  const PlanResult r = run(chain), one = run({ptp(q0 + delta)}), superposed = run(chain, 0);
  ASSERT_TRUE(r.ok && one.ok && superposed.ok);
  EXPECT_TRUE(r.messages.empty()) << r.messages.front().text;
  EXPECT_NEAR(r.duration(), one.duration(), settings.ipo_cycle + 1e-9);
  EXPECT_GT(superposed.duration(), r.duration() + 0.05);
  EXPECT_TRUE(r.timing[0].flyby && r.timing[1].flyby && !r.timing[2].flyby);
  int turns = 0;  // sign changes of the speed's slope
  double slope = 1;
  for (size_t k = 1; k < r.samples.size(); ++k) {
    const double dv = joint_speed(r.samples[k]) - joint_speed(r.samples[k - 1]);
    if (std::fabs(dv) > 1e-9 && dv * slope < 0) ++turns, slope = dv;
  }
  EXPECT_EQ(turns, 1);
  // On the line throughout, and at rest exactly at the end.
  for (const IpoSample& s : r.samples) {
    const VecX e = s.q - q0;
    EXPECT_LT((e - e.dot(delta.normalized()) * delta.normalized()).norm(), 1e-12) << s.t;
  }
  EXPECT_LT((r.samples.back().q - (q0 + delta)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(r.samples.back().qd.norm(), 0.0);
  test::expect_within_limits(*m, r.samples, settings.ipo_cycle, true);
}

TEST_F(LookaheadPtpTest, AGentleJointCornerKeepsItsZoneAndEveryLimit) {
  // Two PTPs at a few degrees in joint space (A1–A3 turned by 4°), C_PTP 60 %: blended on the joint contour,
  // every sample within d·max(|u_A|, |u_B|) of the corner (d = 30 % of the shorter motion), every axis limit
  // held, faster than an exact stop.
  const VecX a = deg({40, -10, 20, 30, -15, 25});
  const VecX turn = Eigen::AngleAxisd(4 * kDegToRad, Vec3::UnitZ()).toRotationMatrix() * a.head<3>();
  VecX b = a;
  b.head<3>() = turn;
  const std::vector<MotionSpec> motions = {ptp(q0 + a, Approx::ptp(0.6)), ptp(q0 + a + b)};
  const PlanResult r = run(motions), stop = run({ptp(q0 + a), ptp(q0 + a + b)});
  ASSERT_TRUE(r.ok && stop.ok);
  EXPECT_TRUE(r.messages.empty()) << r.messages.front().text;
  ASSERT_TRUE(r.timing[0].flyby);
  EXPECT_NEAR(r.timing[0].end_s, r.timing[1].start_s, 1e-12);  // a look-ahead junction, no overlap
  EXPECT_LT(r.duration(), stop.duration() - 0.2);
  EXPECT_LT(r.duration(), run(motions, 0).duration() - 0.05);  // and than the superposition
  const double d = 0.3 * std::min(a.norm(), b.norm());
  const VecX uA = a.normalized(), uB = b.normalized(), P = q0 + a;
  int in_blend = 0;
  for (const IpoSample& s : r.samples) {
    const VecX e = s.q - P;
    const double along = e.dot(uB);
    if (s.motion != 2 || ((e - along * uB).norm() < 1e-9 && along >= -1e-12)) continue;  // on a line
    ++in_blend;
    for (int i = 0; i < m->nq; ++i)
      EXPECT_LE(std::fabs(e[i]), d * std::max(std::fabs(uA[i]), std::fabs(uB[i])) + 1e-9)
          << "axis " << i + 1 << " t = " << s.t;
  }
  EXPECT_GT(in_blend, 5);
  test::expect_within_limits(*m, r.samples, settings.ipo_cycle, true);
}

TEST_F(LookaheadPtpTest, AJointReversalIsFlownBySuperposition) {
  // Straight back in joint space: the joint blend would pass through rest; the superposition lets each
  // axis take its own profile, so the interpolator plans it that way (the motions overlap in time).
  const VecX a = deg({30, -10, 20, 30, -15, 25});
  const PlanResult r = run({ptp(q0 + a, Approx::ptp(0.8)), ptp(q0 + 0.5 * a)});
  ASSERT_TRUE(r.ok);
  ASSERT_TRUE(r.timing[0].flyby);
  EXPECT_GT(r.timing[0].end_s, r.timing[1].start_s + settings.ipo_cycle - 1e-9);
  for (const RcsMessage& msg : r.messages) EXPECT_NE(msg.code, RcsCode::LookaheadSlowed) << msg.text;
  test::expect_within_limits(*m, r.samples, settings.ipo_cycle, true);
}

TEST_F(LookaheadPtpTest, AJointChainFliesByIntoALinBySuperposition) {
  // Two collinear PTPs, then a LIN: the chain's last PTP is handed over to the superposition fly-by; its
  // C_PTP holds where the blend starts (each axis at most 40 % of the motion's distance left). The
  // chain's open end runs with half its jerk for this (as a PTP planned whole for a fly-by does): at full
  // jerk the superposition found A4 at 1.0× its jerk limit and refused the fly-by.
  const VecX delta = deg({10, -4, 8, 15, -7, 12});
  const VecX q2 = q0 + 2 * delta;
  Iso3 X = tcp_in_world(*m, q2);
  X.translation() += Vec3(0, 0, 0.05);
  const PlanResult r = run({ptp(q0 + delta, Approx::ptp(0.5)), ptp(q2, Approx::ptp(0.8)), lin(X)});
  ASSERT_TRUE(r.ok);
  for (const RcsMessage& msg : r.messages)  // the LIN may be slowed (101: A6's jerk near the wrist)
    if (msg.motion != 3) ADD_FAILURE() << msg.text;
  ASSERT_TRUE(r.timing[0].flyby && r.timing[1].flyby);
  EXPECT_NEAR(r.timing[0].end_s, r.timing[1].start_s, 1e-12);                     // the chain's junction
  EXPECT_GT(r.timing[1].end_s, r.timing[2].start_s + settings.ipo_cycle - 1e-9);  // the superposition
  const long k = std::lround(r.timing[2].start_s / settings.ipo_cycle);
  const VecX& q = r.samples[k].q;
  for (int i = 0; i < m->nq; ++i) EXPECT_LE(std::fabs(q2[i] - q[i]), 0.4 * std::fabs(delta[i]) + 1e-9) << i;
  test::expect_within_limits(*m, r.samples, settings.ipo_cycle, true);
}

}  // namespace
}  // namespace rds
