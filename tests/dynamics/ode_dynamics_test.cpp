// The ODE backend against the Newton–Euler reference and first principles, on real ODE worlds.
#include "sim/dynamics/ode_dynamics.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "sim/dynamics/aba.hpp"
#include "sim/dynamics/crba.hpp"
#include "sim/dynamics/energy.hpp"
#include "sim/dynamics/newton_euler.hpp"
#include "sim/dynamics/rnea.hpp"
#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/kinematics/jacobian.hpp"
#include "tests/fixtures/ode_fixture.hpp"
#include "tests/fixtures/sample_robots.hpp"

namespace rds {
namespace {

using test::make_ode;
using test::with;

double max_rel(const VecX& a, const VecX& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

TEST(OdeDynamics, AccelerationsEqualReferenceForwardDynamics) {
  for (const char* file : {"puma560.json", "kr16.json", "planar2.json"}) {
    const RobotModelPtr m = test::load(file);
    ASSERT_TRUE(m);
    auto ode = make_ode(m);
    ASSERT_TRUE(ode);
    NewtonEulerDynamics ref(m);
    std::mt19937 rng(40);
    for (int k = 0; k < 20; ++k) {
      // Away from the stops, moving (so Coulomb acts with its sign), armature + viscous + Coulomb on.
      // |q̇| ≥ 0.5 rad/s: a joint slower than that may come to rest inside ODE's 80 µs measuring run and stick
      // there (Coulomb friction, physically right), which the reference model (no stiction) cannot show.
      const VecX q = test::random_q(*m, rng, 0.3);
      VecX qd = test::random_vec(m->nq, rng, 1.0);
      for (int i = 0; i < m->nq; ++i) qd[i] += qd[i] > 0 ? 0.5 : -0.5;
      const VecX tau = test::random_vec(m->nq, rng, 30.0);
      VecX a_ode, a_ref;
      ASSERT_EQ(ode->forward(q, qd, tau, a_ode), Status::Ok) << ode->error_message();
      ASSERT_EQ(ref.forward(q, qd, tau, a_ref), Status::Ok);
      EXPECT_LT(max_rel(a_ode, a_ref), 1e-4) << file << " k = " << k;
    }
  }
}

// rds-server steps many sessions' worlds on several threads at once, and a session's world on whichever
// worker runs it: two worlds stepped side by side on two threads give bit for bit what each gives alone.
TEST(OdeDynamics, WorldsStepOnSeveralThreadsAtOnceAsEachAlone) {
  const RobotModelPtr m = test::load("puma560.json");
  ASSERT_TRUE(m);
  auto swing = [&](int steps) {
    auto ode = make_ode(m);
    RobotState s{0, m->home, VecX::Zero(m->nq), VecX::Zero(m->nq)};
    for (int k = 0; k < steps; ++k)
      if (ode->step(s, VecX::Constant(m->nq, 0.5), 2.5e-4) != Status::Ok) break;
    return s.q;
  };
  const VecX alone = swing(2000);
  std::vector<VecX> got(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) threads.emplace_back([&, t] { got[t] = swing(2000); });
  for (std::thread& t : threads) t.join();
  for (const VecX& q : got) EXPECT_EQ(q, alone);
}

TEST(OdeDynamics, ToolWrenchAndPayloadInAccelerations) {
  const RobotModelPtr m = test::load("puma560.json");
  ASSERT_TRUE(m);
  auto ode = make_ode(m);
  NewtonEulerDynamics ref(m);
  Payload p;
  p.mass = 5.0;
  p.com = Vec3(0.01, -0.02, 0.08);
  p.inertia = Vec3(0.02, 0.03, 0.015).asDiagonal();
  ASSERT_EQ(ode->set_payload(p), Status::Ok);
  ASSERT_EQ(ref.set_payload(p), Status::Ok);
  ode->options().tool_wrench = ref.options().tool_wrench = (Vec6() << 10, -20, 30, 1, -2, 0.5).finished();
  std::mt19937 rng(41);
  for (int k = 0; k < 10; ++k) {
    const VecX q = test::random_q(*m, rng, 0.3), qd = test::random_vec(6, rng, 1.0);
    const VecX tau = test::random_vec(6, rng, 30.0);
    VecX a_ode, a_ref;
    ASSERT_EQ(ode->forward(q, qd, tau, a_ode), Status::Ok) << ode->error_message();
    ASSERT_EQ(ref.forward(q, qd, tau, a_ref), Status::Ok);
    EXPECT_LT(max_rel(a_ode, a_ref), 1e-4) << k;
  }
}

// The static torque that holds the ODE world still at q (its gravity + tool-wrench torques), found as the τ
// that makes ODE's own acceleration vanish: Newton steps τ ← τ − H·a(τ). H (reference) only preconditions;
// the fixed point a = 0 is ODE's.
VecX ode_holding_torques(OdeDynamics& ode, const RobotModel& m, const VecX& q, const Payload& payload = {}) {
  DynamicsData d(m);
  set_payload(m, d, payload);
  const MatX H = crba(m, d, q);
  const VecX zero = VecX::Zero(m.nq);
  VecX tau = zero, a;
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(ode.forward(q, zero, tau, a), Status::Ok) << ode.error_message();
    tau -= H * a;
  }
  EXPECT_LT(a.cwiseAbs().maxCoeff(), 1e-5);
  return tau;
}

TEST(OdeDynamics, PayloadChangeMidRunChangesGravityByMassTimesLever) {
  // Puma at qz: the flange is 0.4521 m in front of axis 2 (horizontally) and 0.0203 m in front of axis 3.
  // A point payload m at the flange adds exactly m·g·lever to those gravity torques (sign: axis 2, 3 point
  // −y).
  const RobotModelPtr m = test::load("puma560.json");
  ASSERT_TRUE(m);
  auto ode = make_ode(m);
  ode->options().friction = false;
  RobotState s;
  s.q = m->home;
  s.qd = VecX::Zero(6);
  DynamicsData d(*m);
  for (int k = 0; k < 100; ++k) ASSERT_EQ(ode->step(s, gravity_torques(*m, d, s.q), 1e-3), Status::Ok);
  const VecX qz = VecX::Zero(6);
  const VecX g0 = ode_holding_torques(*ode, *m, qz);
  Payload p;
  p.mass = 10.0;
  ASSERT_EQ(ode->set_payload(p), Status::Ok);
  const VecX dg = ode_holding_torques(*ode, *m, qz, p) - g0;
  EXPECT_NEAR(dg[1], 10.0 * 9.81 * 0.4521, 1e-3);
  EXPECT_NEAR(dg[2], 10.0 * 9.81 * 0.0203, 1e-3);
  EXPECT_NEAR(dg[0], 0.0, 1e-3);
  // The reference backend agrees to rounding.
  NewtonEulerDynamics ref(m);
  ASSERT_EQ(ref.set_payload(p), Status::Ok);
  const VecX g_ref = gravity_torques(*m, ref.data(), qz) - gravity_torques(*m, d, qz);
  EXPECT_NEAR(g_ref[1], 10.0 * 9.81 * 0.4521, 1e-12);
  EXPECT_NEAR(g_ref[2], 10.0 * 9.81 * 0.0203, 1e-12);
}

TEST(OdeDynamics, ToolWrenchCostsJacobianTransposeTimesWrench) {
  const RobotModelPtr m0 = test::load("puma560.json");
  ASSERT_TRUE(m0);
  const RobotModelPtr m = with(*m0, [](RobotModel& r) { r.gravity.setZero(); });
  auto ode = make_ode(m);
  ode->options().friction = false;
  std::mt19937 rng(42);
  const VecX q = test::random_q(*m, rng, 0.3);
  const VecX base = ode_holding_torques(*ode, *m, q);  // ≈ 0 without gravity
  ode->options().tool_wrench = (Vec6() << 10, -20, 30, 1, -2, 0.5).finished();
  const VecX needed = ode_holding_torques(*ode, *m, q) - base;  // the static torque the wrench now costs
  const Mat3 R_WF = (m->base * flange_in_base(*m, q)).linear();
  Vec6 w;
  w.head<3>() = R_WF * ode->options().tool_wrench.head<3>();
  w.tail<3>() = R_WF * ode->options().tool_wrench.tail<3>();
  const VecX expected = geometric_jacobian(*m, q, JacobianPoint::Flange).transpose() * w;
  EXPECT_LT((needed - expected).cwiseAbs().maxCoeff(), 1e-4 * expected.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace rds
