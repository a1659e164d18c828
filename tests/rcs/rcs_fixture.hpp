#pragma once
// The Puma 560 in front of itself with room to move, and helpers that build motions and check sampled
// trajectories against the machine data — shared by the planner, fly-by and interpolator tests.
#include <gtest/gtest.h>

#include "sim/core/pose.hpp"
#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/rcs/interpolator.hpp"
#include "tests/fixtures/sample_robots.hpp"

namespace rds::test {

inline VecX deg(std::initializer_list<double> d) {
  VecX q(static_cast<Eigen::Index>(d.size()));
  Eigen::Index i = 0;
  for (double x : d) q[i++] = x * kDegToRad;
  return q;
}

class RcsTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(m); }
  const RobotModelPtr m = load("puma560.json");
  const InverseKinematics ik{m};
  const VecX q0 = deg({10, 50, -135, 15, 40, -15});
  const Iso3 X0 = tcp_in_world(*m, q0);
  PlannerSettings settings;
  std::vector<RcsMessage> messages;

  // X0 moved by dp [m], same orientation.
  Iso3 shifted(const Vec3& dp) const {
    Iso3 X = X0;
    X.translation() += dp;
    return X;
  }
  static MotionSpec lin(const Iso3& X, Approx approx = {}) {
    MotionSpec s;
    s.type = MotionType::Lin;
    s.target.X_WT = X;
    s.approx = approx;
    return s;
  }
  static MotionSpec circ(const Vec3& via, const Iso3& X, Approx approx = {}) {
    MotionSpec s = lin(X, approx);
    s.type = MotionType::Circ;
    s.via.X_WT = Iso3::Identity();
    s.via.X_WT->translation() = via;
    return s;
  }
  static MotionSpec ptp(const VecX& q, Approx approx = {}) {
    MotionSpec s;
    s.type = MotionType::Ptp;
    s.target.q = q;
    s.approx = approx;
    return s;
  }
  // The codes of the messages, in order.
  static std::vector<RcsCode> codes(const std::vector<RcsMessage>& msgs) {
    std::vector<RcsCode> c;
    for (const RcsMessage& x : msgs) c.push_back(x.code);
    return c;
  }
};

// Every sample within every joint's velocity and acceleration limit, and (smooth) the jerk between samples;
// velocity changes by at most a_max·cycle between samples (no jump: C1 at the IPO level) and, for smooth,
// acceleration by at most j_max·cycle (C2).
inline void expect_within_limits(const RobotModel& m, const std::vector<IpoSample>& s, double ipo,
                                 bool smooth) {
  constexpr double tol = 1 + 1e-6;
  for (size_t k = 0; k < s.size(); ++k)
    for (int i = 0; i < m.nq; ++i) {
      const JointLimits& l = m.limits[i];
      ASSERT_LE(std::fabs(s[k].qd[i]), l.qd_max * tol) << "axis " << i + 1 << " t = " << s[k].t;
      ASSERT_LE(std::fabs(s[k].qdd[i]), l.qdd_max * tol) << "axis " << i + 1 << " t = " << s[k].t;
      if (k == 0) continue;
      ASSERT_LE(std::fabs(s[k].qd[i] - s[k - 1].qd[i]), l.qdd_max * ipo * tol)
          << "axis " << i + 1 << " t = " << s[k].t;
      ASSERT_LE(std::fabs(s[k].q[i] - s[k - 1].q[i]), l.qd_max * ipo * tol)
          << "axis " << i + 1 << " t = " << s[k].t;
      if (smooth) {
        ASSERT_LE(std::fabs(s[k].qdd[i] - s[k - 1].qdd[i]), l.qddd_max * ipo * tol)
            << "axis " << i + 1 << " t = " << s[k].t;
      }
    }
}

}  // namespace rds::test
