// One motion planned and checked before it moves: PTP to a pose picks the programmed Status/Turn, targets
// beyond the limits or the reach and LIN/CIRC through singularities or into another configuration are
// refused naming motion and axis; a LIN the joints cannot follow is slowed (warning) or refused (strict).
#include "sim/rcs/planned_motion.hpp"

#include "sim/rcs/ptp.hpp"
#include "tests/rcs/rcs_fixture.hpp"

namespace rds {
namespace {

using test::deg;
using test::expect_within_limits;

class PlannedMotionTest : public test::RcsTest {
 protected:
  std::optional<PlannedMotion> plan(const MotionSpec& spec, const VecX& from) {
    return PlannedMotion::plan(*m, ik, spec, 1, from, settings, messages);
  }
};

TEST_F(PlannedMotionTest, PtpToAPoseTakesTheProgrammedStatusAndTurn) {
  const Iso3 X = tcp_in_world(*m, deg({-20, 40, -150, 30, 50, 60}));
  IkRequest all;
  all.X_WT = X;
  const IkResult r = ik.solve(all);
  ASSERT_GE(r.solutions.size(), 2u);
  for (const IkSolution& want : r.solutions) {  // each configuration on request
    MotionSpec spec;
    spec.target.X_WT = X;
    spec.target.status = want.status;
    spec.target.turn = want.turn;
    const auto p = plan(spec, q0);
    ASSERT_TRUE(p) << messages.back().text;
    EXPECT_LT((p->q_end() - want.q).norm(), 1e-9);
    EXPECT_EQ(ik.status_bits(p->q_end()), want.status);
    EXPECT_LT((p->X_end().translation() - X.translation()).norm(), 1e-9);
  }
}

TEST_F(PlannedMotionTest, TargetsBeyondLimitsOrReachAreRefusedNamingMotionAndAxis) {
  EXPECT_FALSE(plan(ptp(deg({0, 30, 60, 0, 0, 0})), q0));  // A3 limit is 45°
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_EQ(messages[0].code, RcsCode::TargetBeyondLimits);
  EXPECT_EQ(messages[0].severity, Severity::Error);
  EXPECT_NE(messages[0].text.find("motion 1 (PTP): target A3 = 60°"), std::string::npos) << messages[0].text;
  MotionSpec far;
  far.target.X_WT = shifted(Vec3(2, 0, 0));
  EXPECT_FALSE(plan(far, q0));
  EXPECT_EQ(messages.back().code, RcsCode::TargetOutOfReach);
  // An unreachable LIN end is refused before its path is walked (a 1e4 m line would be 2.8e6 samples).
  EXPECT_FALSE(plan(lin(shifted(Vec3(1.5, 0, 0))), q0));
  EXPECT_EQ(messages.back().code, RcsCode::TargetOutOfReach);
  EXPECT_NE(messages.back().text.find("motion 1 (LIN): target pose"), std::string::npos)
      << messages.back().text;
  // Both ends reachable, the arc between them not: refused at its first sample out of reach.
  EXPECT_FALSE(plan(circ(shifted(Vec3(0.9, 0.1, 0)).translation(), shifted(Vec3(0, 0.2, 0))), q0));
  EXPECT_EQ(messages.back().code, RcsCode::PathOutOfReach) << messages.back().text;
  EXPECT_NE(messages.back().text.find("motion 1 (CIRC): "), std::string::npos);
  EXPECT_NE(messages.back().text.find(" at t = "), std::string::npos) << messages.back().text;
}

TEST_F(PlannedMotionTest, CircGeometryErrorsAreMessages) {
  MotionSpec colinear = circ(X0.translation() + Vec3(0, 0.05, 0), shifted(Vec3(0, 0.1, 0)));
  EXPECT_FALSE(plan(colinear, q0));
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_EQ(messages[0].code, RcsCode::InvalidGeometry);
  EXPECT_EQ(messages[0].text, "motion 1 (CIRC): start, auxiliary point and target are colinear (no circle)");
  MotionSpec via_beyond = circ(Vec3::Zero(), shifted(Vec3(0, 0.1, 0)));
  via_beyond.via = Target{deg({0, 30, 60, 0, 0, 0}), std::nullopt, std::nullopt, std::nullopt};
  EXPECT_FALSE(plan(via_beyond, q0));
  EXPECT_EQ(messages.back().code, RcsCode::TargetBeyondLimits);
  EXPECT_EQ(messages.back().text.rfind("motion 1 (CIRC): via A3 = 60°", 0), 0u) << messages.back().text;
}

TEST_F(PlannedMotionTest, LinIntoAnotherConfigurationIsRefused) {
  // The same TCP pose in the elbow-down configuration: a LIN cannot get there (it keeps its Status).
  IkRequest req;
  req.X_WT = shifted(Vec3(0, 0.05, 0));
  const IkResult r = ik.solve(req);
  const int start_status = *ik.status_bits(q0);
  const auto other = std::find_if(r.solutions.begin(), r.solutions.end(),
                                  [&](const IkSolution& s) { return *s.status != start_status; });
  ASSERT_NE(other, r.solutions.end());
  MotionSpec spec = lin(Iso3::Identity());
  spec.target = Target{other->q, std::nullopt, std::nullopt, std::nullopt};
  EXPECT_FALSE(plan(spec, q0));
  EXPECT_EQ(messages.back().code, RcsCode::ConfigurationChange) << messages.back().text;
}

TEST_F(PlannedMotionTest, LinThroughTheWristSingularityIsRefused) {
  // A5 from +8° to −8° with the arm still: the slerp between the two orientations passes axes 4 ∥ 6.
  const VecX a = deg({10, 50, -135, 15, 8, -15}), b = deg({10, 50, -135, 15, -8, -15});
  EXPECT_FALSE(plan(lin(tcp_in_world(*m, b)), a));
  ASSERT_FALSE(messages.empty());
  EXPECT_EQ(messages.back().code, RcsCode::SingularityOnPath) << messages.back().text;
  // The same two poses by PTP are fine.
  EXPECT_TRUE(plan(ptp(b), a));
}

TEST_F(PlannedMotionTest, LinTheJointsCannotFollowIsSlowedDownOrRefusedWhenStrict) {
  MotionSpec fast = lin(shifted(Vec3(-0.25, 0.25, 0.1)));
  fast.speeds.vel_cp = 4.0;  // m/s: far beyond what the Puma's joints do here
  fast.speeds.acc_cp = 40;
  fast.speeds.jerk_cp = 400;
  const auto p = plan(fast, q0);
  ASSERT_TRUE(p);
  ASSERT_EQ(test::RcsTest::codes(messages), std::vector<RcsCode>{RcsCode::PathSpeedLowered});
  EXPECT_NE(messages[0].text.find("the whole motion is slowed to"), std::string::npos) << messages[0].text;
  expect_within_limits(*m, p->samples(), settings.ipo_cycle, true);
  // At the limit somewhere (slowed just enough, not more).
  const LimitUse use = limit_use(*m, p->samples(), settings.ipo_cycle, true);
  EXPECT_GT(use.stretch(), 0.98);
  // Still on the line.
  for (const IpoSample& s : p->samples()) {
    const Vec3 d = (fast.target.X_WT->translation() - X0.translation()).normalized();
    const Vec3 r = tcp_in_world(*m, s.q).translation() - X0.translation();
    EXPECT_LT((r - d * d.dot(r)).norm(), 1e-9);
  }
  messages.clear();
  settings.strict = true;
  EXPECT_FALSE(plan(fast, q0));
  EXPECT_EQ(test::RcsTest::codes(messages), std::vector<RcsCode>{RcsCode::JointSpeedExceeded});
}

TEST_F(PlannedMotionTest, ALinWhoseJointSpeedDoesNotFallWithThePathSpeedIsRefusedAfterOneStretch) {
  // Found by the wire fuzzer: a LIN out of the wrist singularity (A5 = 0) that turns the tool. A4 jumps in
  // the first cycle to the side the orientation leaves by, however slowly the path goes: the first walk
  // asks for 154× slower, the walk at that speed for 2.5× more, and so on — eight walks up to the budget
  // (208 000 samples, 2 s of a server's worker) before the refusal. Now refused after the second walk.
  const VecX a = deg({17.188733853924695, -11.459155902616464, 22.918311805232928, 5.7295779513082321, 1e-9,
                      -17.188733845545375});
  Iso3 X = Iso3::Identity();
  X.translation() = Vec3(0.5, 0.1, 0.2);
  EXPECT_FALSE(plan(lin(X), a));
  ASSERT_EQ(test::RcsTest::codes(messages), std::vector<RcsCode>{RcsCode::JointSpeedExceeded})
      << messages[0].text;
  const std::string& text = messages[0].text;
  EXPECT_NE(text.find("motion 1 (LIN): A6 cannot follow the path even slowed down to "), std::string::npos)
      << text;
  EXPECT_NE(text.find("the path passes through or too near a singularity"), std::string::npos) << text;
  // The speed it was refused at is the first walk's answer (1/154), not that of a later one (≤ 1/400).
  const double slowed = std::stod(text.substr(text.find("slowed down to ") + 15));
  EXPECT_GT(slowed, 1.0 / 200) << text;
  EXPECT_LT(slowed, 1.0 / 100) << text;
}

TEST_F(PlannedMotionTest, MotionsLastWholeIpoCyclesAndTheOverrideStretchesTime) {
  const VecX target = deg({-30, 20, -100, 60, -30, 90});
  const double exact = PtpMotion(*m, q0, target, ProfileKind::Smooth).duration();
  for (const double ov : {1.0, 0.5, 0.1}) {
    settings.override_speed = ov;
    const auto p = plan(ptp(target), q0);
    ASSERT_TRUE(p);
    EXPECT_EQ(p->cycles(), static_cast<int>(std::ceil(exact / ov / settings.ipo_cycle)));
    EXPECT_LT((p->q_end() - target).norm(), 1e-12);
    expect_within_limits(*m, p->samples(), settings.ipo_cycle, true);
  }
  settings = {};
  settings.ipo_cycle = 0.004;  // KUKA's IPO_FAST
  const auto fine = plan(ptp(target), q0);
  EXPECT_EQ(fine->cycles(), static_cast<int>(std::ceil(exact / 0.004)));
}

TEST_F(PlannedMotionTest, ConstantOrientationKeepsTheStartOrientation) {
  Iso3 X = shifted(Vec3(0.05, 0.1, 0));
  X.linear() = Eigen::AngleAxisd(0.4, Vec3::UnitZ()).toRotationMatrix() * X.linear();
  MotionSpec spec = lin(X);
  spec.speeds.ori = OriMode::Constant;
  const auto p = plan(spec, q0);
  ASSERT_TRUE(p);
  EXPECT_EQ(test::RcsTest::codes(messages), std::vector<RcsCode>{RcsCode::OrientationIgnored});
  for (const IpoSample& s : p->samples())
    EXPECT_LT(rotation_error(X0.linear(), tcp_in_world(*m, s.q).linear()).norm(), 1e-9);
  EXPECT_LT((p->X_end().translation() - X.translation()).norm(), 1e-9);
}

TEST_F(PlannedMotionTest, JointOrientationInterpolatesTheWristAndPassesItsSingularity) {
  // The LIN through the wrist singularity that a slerped orientation cannot do (test above), with #JOINT.
  const VecX a = deg({10, 50, -135, 15, 8, -15}), b = deg({10, 50, -135, 15, -8, -15});
  MotionSpec spec = lin(tcp_in_world(*m, b));
  spec.speeds.ori = OriMode::Joint;
  const auto p = plan(spec, a);
  ASSERT_TRUE(p) << messages.back().text;
  const Vec3 x0 = tcp_in_world(*m, a).translation(), x1 = tcp_in_world(*m, b).translation();
  for (const IpoSample& s : p->samples()) {
    const Vec3 x = tcp_in_world(*m, s.q).translation(), d = (x1 - x0).normalized();
    EXPECT_LT(((x - x0) - d * d.dot(x - x0)).norm(), 1e-9);  // the TCP on the line
    // A4 and A6 stay put, A5 moves linearly with the orientation fraction.
    EXPECT_NEAR(s.q[3], a[3], 1e-12);
    EXPECT_NEAR(s.q[5], a[5], 1e-12);
  }
  EXPECT_LT((p->q_end() - b).norm(), 1e-9);
  expect_within_limits(*m, p->samples(), settings.ipo_cycle, true);
}

TEST_F(PlannedMotionTest, CartesianJointVelocitiesMatchTheJacobian) {
  // The differenced IK velocities are the Jacobian's: J(q)·q̇ = [v; ω] of the path (to the h² error).
  const auto p = plan(lin(shifted(Vec3(-0.1, 0.15, 0.05))), q0);
  ASSERT_TRUE(p);
  const auto& s = p->samples();
  for (size_t k = 1; k + 1 < s.size(); k += 7) {
    const double dt = 1e-6;
    const auto cm = *p->cartesian();
    const Vec3 v = (cm.pose(s[k].t + dt).translation() - cm.pose(s[k].t - dt).translation()) / (2 * dt);
    const Vec3 v_joints = (tcp_in_world(*m, s[k].q + dt * s[k].qd).translation() -
                           tcp_in_world(*m, s[k].q - dt * s[k].qd).translation()) /
                          (2 * dt);
    EXPECT_LT((v - v_joints).norm(), 1e-5 * std::max(1.0, v.norm())) << "t = " << s[k].t;
  }
}

}  // namespace
}  // namespace rds
