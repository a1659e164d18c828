// The cascade driving the real dynamics backends (ODE world and the reference): holding a pose under gravity,
// and unstable gains caught by the following-error watch.
#include "sim/control/closed_loop.hpp"

#include <gtest/gtest.h>

#include <complex>

#include "sim/dynamics/backend.hpp"
#include "sim/dynamics/rnea.hpp"
#include "tests/fixtures/sample_robots.hpp"

namespace rds {
namespace {

std::vector<CascadeGains> designed_gains(const RobotModel& m, double n_T, double s_p) {
  std::vector<CascadeGains> g;
  for (int k = 0; k < m.nq; ++k) {
    const auto d = design_axis(axis_plant(m, k, true, m.home), {0.5, n_T, s_p});
    EXPECT_TRUE(d.ok()) << d.error();
    g.push_back(d->gains);
  }
  return g;
}

RobotState at_rest(const VecX& q) {
  RobotState s;
  s.q = q;
  s.qd = VecX::Zero(q.size());
  return s;
}

class HoldPose : public ::testing::TestWithParam<const char*> {};

TEST_P(HoldPose, PumaSettlesUnderGravityWithZeroSteadyStateError) {
  // Gravity pulls every loaded axis off the pose at first; the PI integrators take the error back to zero.
  // Viscous friction on, Coulomb off (with stiction the integrator stalls the axis inside the stick band).
  const RobotModelPtr m = test::load("puma560.json");
  ASSERT_TRUE(m);
  auto dyn = make_dynamics(*parse_dynamics_backend(GetParam()), m);
  ASSERT_TRUE(dyn.ok()) << dyn.error();
  Dynamics& d = *dyn.value();
  d.options().coulomb = false;
  VecX q0 = m->poses.at("qn");
  q0[2] = -2.5;
  ClosedLoop loop(m, d, cascade_params(*m, designed_gains(*m, 10, 10)), at_rest(q0), VecX::Constant(6, 0.2));
  const VecX zero = VecX::Zero(6);
  double worst = 0;
  for (int k = 0; k < 12000; ++k) {  // 3 s at 0.25 ms
    ASSERT_EQ(loop.step(q0, zero, 2.5e-4), Status::Ok) << loop.error_message();
    worst = std::max(worst, (q0 - loop.state().q).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(worst, 1e-4) << "gravity must disturb the pose first";
  EXPECT_LT((q0 - loop.state().q).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(loop.state().qd.cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_EQ(loop.output().saturated, 0u);
}

INSTANTIATE_TEST_SUITE_P(Backends, HoldPose, ::testing::Values("ode", "reference"));

TEST(ClosedLoop, MachineDataCyclesAndGravityFeedforward) {
  // The model's loop cycles (position 1 ms, speed 0.25 ms) still hold the pose; with the gravity torque of
  // the command fed forward the initial sag is a small fraction of the sag without it.
  const RobotModelPtr m0 = test::load("puma560.json");
  ASSERT_TRUE(m0);
  RobotModel copy = *m0;
  copy.position_cycle = 1e-3;
  copy.speed_cycle = 2.5e-4;
  const auto m = std::make_shared<const RobotModel>(copy);
  VecX q0 = m->poses.at("qn");
  q0[2] = -2.5;
  DynamicsData data(*m);
  const VecX g = gravity_torques(*m, data, q0);
  double sag[2] = {0, 0};
  for (int ff = 0; ff < 2; ++ff) {
    auto dyn = make_dynamics(DynamicsBackend::Ode, m);
    ASSERT_TRUE(dyn.ok());
    dyn.value()->options().coulomb = false;
    CascadeParams params = cascade_params(*m, designed_gains(*m, 10, 10));
    EXPECT_DOUBLE_EQ(params.position_cycle_s, 1e-3);
    params.torque_feedforward = ff == 1;
    ClosedLoop loop(m, *dyn.value(), params, at_rest(q0), VecX::Constant(6, 0.2));
    for (int k = 0; k < 12000; ++k) {
      ASSERT_EQ(loop.step(q0, VecX::Zero(6), 2.5e-4, &g), Status::Ok) << loop.error_message();
      sag[ff] = std::max(sag[ff], (q0 - loop.state().q).cwiseAbs().maxCoeff());
    }
    EXPECT_LT((q0 - loop.state().q).cwiseAbs().maxCoeff(), 1e-6);
  }
  EXPECT_LT(sag[1], 0.1 * sag[0]) << "sag without " << sag[0] << ", with feed-forward " << sag[1];
}

TEST(ClosedLoop, UnstableGainsAreReportedByAxis) {
  // A2's position loop sampled at 12 ms (an IPO-like cycle) with 50× the designed K_PP: K_PP·T_cycle ≈ 6.5 >
  // 2, so the sampled loop is unstable; the torque limit keeps the oscillation finite, but the following
  // error grows from the 0.01 rad step to several times that. The watch (0.02 rad here) stops the run with
  // the axis and the time; the designed gains on the same cycle stay inside it.
  const RobotModelPtr m = test::load("puma560.json");
  ASSERT_TRUE(m);
  VecX target = m->home;
  target[1] += 0.01;
  for (const double factor : {1.0, 50.0}) {
    auto dyn = make_dynamics(DynamicsBackend::Ode, m);
    ASSERT_TRUE(dyn.ok());
    std::vector<CascadeGains> gains = designed_gains(*m, 10, 10);
    gains[1].K_PP *= factor;
    CascadeParams params = cascade_params(*m, gains);
    params.position_cycle_s = 0.012;
    ClosedLoop loop(m, *dyn.value(), params, at_rest(m->home), VecX::Constant(6, 0.02));
    Status s = Status::Ok;
    for (int k = 0; k < 40000 && s == Status::Ok; ++k) s = loop.step(target, VecX::Zero(6), 2.5e-4);
    if (factor == 1.0) {
      EXPECT_EQ(s, Status::Ok) << loop.error_message();
      continue;
    }
    EXPECT_EQ(s, Status::FollowingError);
    EXPECT_NE(loop.error_message().find("axis A2 at t = "), std::string::npos) << loop.error_message();
    EXPECT_NE(loop.error_message().find("following error"), std::string::npos);
    EXPECT_TRUE(loop.state().q.allFinite());
  }
}

TEST(ClosedLoop, TorqueLimitedLargeStepRecoversWithoutWindupOvershoot) {
  // Puma on ODE, A1 commanded 1 rad at once: the set-point runs into the 0.9 N·m motor limit for a long
  // stretch. With the anti-windup the axis arrives with no more overshoot than the linear design predicts for
  // a small step (ζ_p = 0.35 here: T_P's own overshoot) and settles; the torque saturation is reported on the
  // way.
  const RobotModelPtr m = test::load("puma560.json");
  ASSERT_TRUE(m);
  auto dyn = make_dynamics(DynamicsBackend::Ode, m);
  ASSERT_TRUE(dyn.ok());
  dyn.value()->options().coulomb = false;
  ClosedLoop loop(m, *dyn.value(), cascade_params(*m, designed_gains(*m, 10, 10)), at_rest(m->home),
                  VecX::Constant(6, 2.0));
  VecX target = m->home;
  target[0] += 1.0;
  bool saturated = false;
  double peak = 0;
  for (int k = 0; k < 20000; ++k) {  // 5 s
    ASSERT_EQ(loop.step(target, VecX::Zero(6), 2.5e-4), Status::Ok) << loop.error_message();
    saturated |= (loop.output().saturated & 1) != 0;
    peak = std::max(peak, loop.state().q[0] - m->home[0]);
  }
  EXPECT_TRUE(saturated);
  const auto d = design_axis(axis_plant(*m, 0, true, m->home), {0.5, 10, 10});
  ASSERT_TRUE(d.ok());
  // T_P's step overshoot, sampled from its analytic response.
  double linear_peak = 0;
  for (double t = 0; t < 2; t += 1e-4) {
    std::complex<double> y = 1.0;
    const auto& p = d->poles_position;
    for (int k = 0; k < 3; ++k) {
      std::complex<double> den = p[k];
      for (int j = 0; j < 3; ++j)
        if (j != k) den *= p[k] - p[j];
      y += d->gains.K_PP * d->omega_n * d->omega_n * (1.0 + p[k] / d->gains.K_I) / den * std::exp(p[k] * t);
    }
    linear_peak = std::max(linear_peak, y.real());
  }
  EXPECT_LT(peak, linear_peak + 0.01) << "peak " << peak << " vs linear " << linear_peak;
  EXPECT_NEAR(loop.state().q[0], target[0], 1e-4);
}

}  // namespace
}  // namespace rds
