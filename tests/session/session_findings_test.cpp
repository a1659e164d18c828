// The paper's section 8 findings as assertions, on the Puma 560 and on the KUKA-style KR 16 (velocity
// feed-forward on, the session's default, as a KRC runs its axes): the ramp planner runs the TCP further past
// the end of a line than the controller's jerk-limited profile, and a heavier load runs it further past the
// end of a circle. Without feed-forward the P position loop's dominant real pole (s_p) makes the arm creep up
// on its target from behind with either planner, which is why the paper's observations need it.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/session/session.hpp"
#include "tests/fixtures/sample_robots.hpp"
#include "tests/rcs/rcs_fixture.hpp"

namespace rds {
namespace {

using test::deg;

struct Arm {
  const char* file;
  std::vector<double> q0_deg;
  double line_m, vel_cp, acc_cp, jerk_cp;  // the LIN: length along +y, speeds
  double radius_m;                         // the CIRC: a quarter circle in the horizontal plane
  std::vector<double> payloads_kg;         // within the rated load
};

std::ostream& operator<<(std::ostream& os, const Arm& a) {
  return os << a.file;
}

class Findings : public ::testing::TestWithParam<Arm> {
 protected:
  void SetUp() override {
    ASSERT_TRUE(m);
    q0 = deg({a.q0_deg[0], a.q0_deg[1], a.q0_deg[2], a.q0_deg[3], a.q0_deg[4], a.q0_deg[5]});
    X0 = tcp_in_world(*m, q0);
  }
  std::unique_ptr<Session> open(double payload_kg) {
    auto s = Session::initialize(m, SessionOptions{});
    EXPECT_TRUE(s.ok()) << s.error();
    if (!s.ok()) return nullptr;
    Payload p;
    p.mass = payload_kg;
    p.com = m->tool.translation();
    if (payload_kg > 0) {
      EXPECT_EQ(s.value()->set_payload(p), RrsStatus::Ok);
    }
    EXPECT_EQ(s.value()->set_initial_position(q0), RrsStatus::Ok);
    return std::move(s).value();
  }
  MotionSpec cartesian(MotionType type, const Vec3& dp, ProfileKind planner) const {
    MotionSpec s;
    s.type = type;
    s.target.X_WT = X0;
    s.target.X_WT->translation() += dp;
    s.speeds.planner = planner;
    s.speeds.vel_cp = a.vel_cp;
    s.speeds.acc_cp = a.acc_cp;
    s.speeds.jerk_cp = a.jerk_cp;
    return s;
  }
  // How far the simulated TCP runs past `end` along `direction` [m], during the motion and 0.72 s after.
  static double overshoot(Session& s, const Vec3& end, const Vec3& direction) {
    StepOutput out;
    double worst = -1e9;
    for (int k = 0, after = 0; k < 5000 && after < 60; ++k) {
      const RrsStatus st = s.get_next_step(out);
      EXPECT_GE(static_cast<int>(st), 0) << to_string(st);
      if (static_cast<int>(st) < 0) break;
      worst = std::max(worst, (out.X_act.translation() - end).dot(direction));
      after += st == RrsStatus::FinalStep;
    }
    return worst;
  }
  const Arm a = GetParam();
  const RobotModelPtr m = test::load(a.file);
  VecX q0;
  Iso3 X0;
};

TEST_P(Findings, TheRampPlannerOvershootsTheEndOfALinMoreThanTheSmoothOne) {
  const Vec3 dp(0, a.line_m, 0);
  double past[2];
  for (const ProfileKind kind : {ProfileKind::Smooth, ProfileKind::Ramp}) {
    auto s = open(0);
    ASSERT_TRUE(s);
    ASSERT_EQ(s->set_next_target(cartesian(MotionType::Lin, dp, kind)), RrsStatus::Ok);
    past[kind == ProfileKind::Ramp] = overshoot(*s, X0.translation() + dp, Vec3::UnitY());
  }
  std::printf("%s: LIN end overshoot smooth %.3f mm, ramp %.3f mm\n", a.file, past[0] * 1e3, past[1] * 1e3);
  EXPECT_GT(past[1], 0.0);
  EXPECT_GT(past[1], 1.5 * std::max(past[0], 0.0));
}

TEST_P(Findings, APayloadIncreasesTheOvershootAtTheEndOfACirc) {
  const double r = a.radius_m, h = std::sqrt(0.5);
  const Vec3 end(-r, r, 0);  // a quarter circle about X0 + (−r, 0, 0), arriving at `end` along −x
  std::vector<double> past;
  for (const double kg : a.payloads_kg) {
    auto s = open(kg);
    ASSERT_TRUE(s);
    MotionSpec arc = cartesian(MotionType::Circ, end, ProfileKind::Ramp);
    arc.via.X_WT = X0;
    arc.via.X_WT->translation() += Vec3(-r + r * h, r * h, 0);
    ASSERT_EQ(s->set_next_target(arc), RrsStatus::Ok);
    past.push_back(overshoot(*s, X0.translation() + end, -Vec3::UnitX()));
    std::printf("%s: CIRC end overshoot with %.1f kg: %.3f mm\n", a.file, kg, past.back() * 1e3);
  }
  EXPECT_GT(past[0], 0.2e-3);  // a real overshoot already without load …
  for (size_t k = 1; k < past.size(); ++k) EXPECT_GT(past[k], past[k - 1]) << a.payloads_kg[k] << " kg";
}

TEST_P(Findings, CycleTimesOfSmoothAndRampAreTheProfiles) {
  // A1 alone by 90° on the simulated arm: the final step comes when the command ends, after the profile's
  // closed-form duration in whole IPO cycles — smooth D/V + V/A + A/J, ramp D/V + V/A (V and A reached).
  const JointLimits& l = m->limits[0];
  const double D = 90 * kDegToRad, V = l.qd_max, A = l.qdd_max, J = l.qddd_max;
  ASSERT_GE(D, V * V / A + V * A / J);    // the regime of the closed forms
  ASSERT_GE(V * (1 + 1e-12), A * A / J);  // (the KR 16 sits on the boundary: A reached just in time)
  const double ipo = PlannerSettings{}.ipo_cycle;
  for (const ProfileKind kind : {ProfileKind::Smooth, ProfileKind::Ramp}) {
    auto s = open(0);
    ASSERT_TRUE(s);
    MotionSpec ptp;
    ptp.target.q = q0 + deg({q0[0] > 0 ? -90.0 : 90.0, 0, 0, 0, 0, 0});
    ptp.speeds.planner = kind;
    ASSERT_EQ(s->set_next_target(ptp), RrsStatus::Ok);
    StepOutput out;
    RrsStatus st = RrsStatus::Ok;
    for (int k = 0; k < 1000 && st == RrsStatus::Ok; ++k) st = s->get_next_step(out);
    ASSERT_EQ(st, RrsStatus::FinalStep);
    const double T = D / V + V / A + (kind == ProfileKind::Smooth ? A / J : 0.0);
    EXPECT_NEAR(out.elapsed_s, std::ceil(T / ipo - 1e-9) * ipo, 1e-12) << (kind == ProfileKind::Smooth);
    EXPECT_GT(out.following_error.cwiseAbs().maxCoeff(), 0.0);  // the arm is really simulated
  }
}

// The Puma's rated load is 2.5 kg (at twice that its drives saturate and it lags instead), the KR 16's 16 kg.
INSTANTIATE_TEST_SUITE_P(
    Arms, Findings,
    ::testing::Values(Arm{"puma560.json", {10, 50, -135, 15, 40, -15}, 0.2, 0.5, 5, 50, 0.12, {0, 1, 2.5}},
                      Arm{"kr16.json", {0, -90, 90, 0, 90, 0}, 0.4, 1.0, 5, 50, 0.2, {0, 8, 16}}),
    [](const auto& arm) { return std::string(arm.param.file).substr(0, 4); });

}  // namespace
}  // namespace rds
