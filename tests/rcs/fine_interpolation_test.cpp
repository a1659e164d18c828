// Fine interpolation between IPO samples: matches both samples (q, q̇, q̈), is exact inside a profile piece
// (polynomials of degree ≤ 5), and stays close across the profile's corners.
#include "sim/rcs/fine_interpolation.hpp"

#include "tests/rcs/rcs_fixture.hpp"

namespace rds {
namespace {

TEST(FineInterpolation, ExactForAQuinticAndMatchingAtBothEnds) {
  auto f = [](double t) { return 0.3 - 0.5 * t + 2 * t * t * t - 7 * std::pow(t, 5); };
  auto df = [](double t) { return -0.5 + 6 * t * t - 35 * std::pow(t, 4); };
  auto ddf = [](double t) { return 12 * t - 140 * t * t * t; };
  IpoSample a{0.1, VecX::Constant(1, f(0.1)), VecX::Constant(1, df(0.1)), VecX::Constant(1, ddf(0.1))};
  IpoSample b{0.112, VecX::Constant(1, f(0.112)), VecX::Constant(1, df(0.112)),
              VecX::Constant(1, ddf(0.112))};
  JointCommand c{VecX(1), VecX(1), VecX(1)};
  for (int k = 0; k <= 12; ++k) {
    const double t = 0.1 + 0.001 * k;
    fine_interpolate(a, b, t, c);
    EXPECT_NEAR(c.q[0], f(t), 1e-14);
    EXPECT_NEAR(c.qd[0], df(t), 1e-11);
    EXPECT_NEAR(c.qdd[0], ddf(t), 1e-8);
  }
}

TEST(FineInterpolation, FollowsAPtpAtThePositionLoopCycle) {
  const RobotModelPtr m = test::load("puma560.json");
  ASSERT_TRUE(m);
  const VecX q0 = test::deg({10, 50, -135, 15, 40, -15}), q1 = test::deg({-30, 20, -100, 60, -30, 90});
  PtpMotion ptp(*m, q0, q1, ProfileKind::Smooth);
  const double ipo = 0.012, dt = 0.001;
  ptp.stretch_to(std::ceil(ptp.duration() / ipo) * ipo);
  JointCommand exact{VecX(6), VecX(6), VecX(6)}, fine{VecX(6), VecX(6), VecX(6)};
  auto ipo_sample = [&](double t) {
    ptp.sample(t, exact);
    return IpoSample{t, exact.q, exact.qd, exact.qdd};
  };
  double worst = 0, worst_smooth_interval = 0;
  int smooth_intervals = 0;
  for (double t0 = 0; t0 < ptp.duration() - 1e-9; t0 += ipo) {
    const IpoSample a = ipo_sample(t0), b = ipo_sample(t0 + ipo);
    double err = 0;
    for (int k = 0; k <= 12; ++k) {
      const double t = t0 + k * dt;
      fine_interpolate(a, b, t, fine);
      ptp.sample(t, exact);
      err = std::max(err, (fine.q - exact.q).cwiseAbs().maxCoeff());
    }
    worst = std::max(worst, err);
    // Intervals where the jerk does not change (sampled at both ends and the middle) are reproduced exactly.
    bool one_piece = true;
    for (int i = 0; i < 6; ++i) {
      const double j0 = (ipo_sample(t0 + 1e-7).qdd[i] - a.qdd[i]) / 1e-7;
      const double j1 = (b.qdd[i] - ipo_sample(t0 + ipo - 1e-7).qdd[i]) / 1e-7;
      one_piece &= std::fabs(j0 - j1) < 1e-3 * (1 + std::fabs(j0));
    }
    if (one_piece) {
      worst_smooth_interval = std::max(worst_smooth_interval, err);
      ++smooth_intervals;
    }
  }
  EXPECT_GT(smooth_intervals, 20);
  EXPECT_LT(worst_smooth_interval, 1e-12);
  EXPECT_LT(worst, 1e-6);  // [rad], across the jerk steps of the smooth profile
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", worst);
  RecordProperty("max_fine_interpolation_error_rad", text);
}

}  // namespace
}  // namespace rds
