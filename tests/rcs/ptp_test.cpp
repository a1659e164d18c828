// Synchronous PTP: the slowest axis leads with its closed-form duration, all axes finish together, each stays
// in its own limits.
#include "sim/rcs/ptp.hpp"

#include <gtest/gtest.h>

#include "tests/fixtures/sample_robots.hpp"

namespace rds {
namespace {

TEST(Ptp, AxesStartAndStopTogetherWithinTheirOwnLimits) {
  const RobotModelPtr m = test::load("puma560.json");
  ASSERT_TRUE(m);
  std::mt19937 rng(50);
  for (const ProfileKind kind : {ProfileKind::Ramp, ProfileKind::Smooth}) {
    for (int trial = 0; trial < 20; ++trial) {
      const VecX a = test::random_q(*m, rng), b = test::random_q(*m, rng);
      const PtpMotion ptp(*m, a, b, kind);
      // The duration is the largest single-axis time-optimal duration.
      double longest = 0;
      for (int k = 0; k < 6; ++k) {
        const JointLimits& l = m->limits[k];
        longest = std::max(
            longest, Profile::rest_to_rest(kind, b[k] - a[k], {l.qd_max, l.qdd_max, l.qddd_max}).duration());
      }
      EXPECT_DOUBLE_EQ(ptp.duration(), longest);
      JointCommand c{VecX(6), VecX(6), VecX(6)};
      const int steps = 2000;
      for (int s = 0; s <= steps; ++s) {
        ptp.sample(ptp.duration() * s / steps, c);
        for (int k = 0; k < 6; ++k) {
          EXPECT_LE(std::fabs(c.qd[k]), m->limits[k].qd_max * (1 + 1e-12));
          EXPECT_LE(std::fabs(c.qdd[k]), m->limits[k].qdd_max * (1 + 1e-12));
        }
        if (s > 0 && s < steps) {
          // Every axis that has to move is still moving: none finishes before the others.
          for (int k = 0; k < 6; ++k)
            if (std::fabs(b[k] - a[k]) > 1e-9) {
              EXPECT_NE(c.qd[k], 0.0) << "axis " << k << " at s = " << s;
            }
        }
      }
      ptp.sample(ptp.duration(), c);
      for (int k = 0; k < 6; ++k) EXPECT_NEAR(c.q[k], b[k], 1e-15);
      EXPECT_EQ(c.qd.cwiseAbs().maxCoeff(), 0.0);
    }
  }
}

TEST(Ptp, OverridesScaleTheLimits) {
  const RobotModelPtr m = test::load("puma560.json");
  ASSERT_TRUE(m);
  VecX a = m->home, b = m->home;
  b[0] += 2.0;  // long A1 move: the velocity limit dominates, T ≈ D/V
  const double full = PtpMotion(*m, a, b, ProfileKind::Ramp).duration();
  PtpOverrides half_speed;
  half_speed.velocity = 0.5;
  const double half = PtpMotion(*m, a, b, ProfileKind::Ramp, half_speed).duration();
  const double V = m->limits[0].qd_max, A = m->limits[0].qdd_max;
  EXPECT_NEAR(full, 2.0 / V + V / A, 1e-12);
  EXPECT_NEAR(half, 2.0 / (0.5 * V) + 0.5 * V / A, 1e-12);
}

}  // namespace
}  // namespace rds
