// The virtual controller session through its service calls: kinematic-only mode gives actual = command, the
// ODE-simulated Puma follows a program with the designed cascade, wrong-state calls and bad arguments are
// errors that leave the session usable, and fly-by reaches the caller as "need more data".
#include "sim/session/session.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "sim/control/design.hpp"
#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/kinematics/jacobian.hpp"
#include "tests/session/session_fixture.hpp"

namespace rds {
namespace {

using test::deg;
using test::SessionTest;

TEST_F(SessionTest, KinematicOnlyGivesActualEqualToCommand) {
  auto s = open("none");
  ASSERT_TRUE(s);
  ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
  const VecX target = deg({-20, 40, -120, 30, 20, 10});
  ASSERT_EQ(s->set_next_target(ptp(target)), RrsStatus::Ok);
  const std::vector<StepOutput> outs = run(*s);
  ASSERT_GT(outs.size(), 10u);
  for (size_t k = 0; k < outs.size(); ++k) {
    EXPECT_NEAR(outs[k].elapsed_s, 0.012 * (k + 1), 1e-12);
    EXPECT_EQ(outs[k].q_act, outs[k].q_cmd);
    EXPECT_EQ(outs[k].following_error.norm(), 0.0);
  }
  EXPECT_EQ(outs.back().status, RrsStatus::FinalStep);
  EXPECT_LT((outs.back().q_cmd - target).norm(), 1e-12);
  EXPECT_EQ(outs.back().target_id, 1);
  // The same program planned alone lasts as many cycles as the session stepped.
  Program p;
  p.q_start = q0;
  p.motions = {ptp(target)};
  EXPECT_EQ(plan_program(m, p).samples.size(), outs.size() + 1);  // + the start sample
}

TEST_F(SessionTest, WrongStateAndBadArgumentsAreErrorsThatLeaveTheSessionUsable) {
  auto s = open("none");
  ASSERT_TRUE(s);
  StepOutput out;
  EXPECT_EQ(s->get_next_step(out), RrsStatus::WrongState);
  EXPECT_EQ(s->set_next_target(ptp(q0)), RrsStatus::WrongState);
  VecX nan = q0;
  nan[2] = std::nan("");
  EXPECT_EQ(s->set_initial_position(nan), RrsStatus::InvalidArgument);
  EXPECT_EQ(s->set_initial_position(VecX::Zero(7)), RrsStatus::InvalidArgument);
  EXPECT_EQ(s->set_initial_position(deg({0, 30, 60, 0, 0, 0})), RrsStatus::InvalidArgument);  // A3 > 45°
  EXPECT_EQ(s->message_count(), 5);
  EXPECT_EQ(s->get_message()->text, "GET_NEXT_STEP before SET_INITIAL_POSITION");
  ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
  MotionSpec fast = lin(shifted(Vec3(0, 0.1, 0)));
  fast.speeds.vel_cp = 1e9;
  EXPECT_EQ(s->set_next_target(fast), RrsStatus::MotionRefused);
  EXPECT_EQ(s->set_next_target(lin(shifted(Vec3(0, 0.1, 0)))), RrsStatus::Ok);
  EXPECT_EQ(run(*s).back().status, RrsStatus::FinalStep);
  SessionOptions mujoco;
  mujoco.dynamics = static_cast<DynamicsBackend>(7);
  auto bad = Session::initialize(m, mujoco);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error(), "INITIALIZE: dynamics must be \"ode\", \"reference\" or \"none\" (got 7)");
  for (double bad_step : {0.0, -1e-3, std::nan(""), 1.0}) {
    SessionOptions o;
    o.substep_max = bad_step;
    EXPECT_FALSE(Session::initialize(m, o).ok()) << bad_step;
  }
  SessionOptions odd;
  odd.substep_max = 0.005;  // 12 ms in three equal substeps of 4 ms
  auto thirds = Session::initialize(m, odd);
  ASSERT_TRUE(thirds.ok());
  Session::RcsParameter p;
  ASSERT_EQ(thirds.value()->get_rcs_data("substep_s", p), RrsStatus::Ok);
  EXPECT_EQ(p.contents, "0.0050000000000000001");  // reads back what was set (17 digits: the same double)
  ASSERT_EQ(thirds.value()->get_rcs_data("control_step_s", p), RrsStatus::Ok);
  EXPECT_DOUBLE_EQ(std::stod(p.contents), 0.004);
  EXPECT_FALSE(p.writable);
  ASSERT_EQ(thirds.value()->get_rcs_data("substeps_per_cycle", p), RrsStatus::Ok);
  EXPECT_EQ(p.contents, "3");
  EXPECT_EQ(thirds.value()->timing().substeps, 3);
  EXPECT_DOUBLE_EQ(thirds.value()->timing().substep, 0.004);
}

TEST_F(SessionTest, FlyByAsksForTheNextTarget) {
  auto s = open("none");
  ASSERT_TRUE(s);
  ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
  ASSERT_EQ(s->set_next_target(lin(shifted(Vec3(0, 0.15, 0)), Approx::distance(0.02))), RrsStatus::Ok);
  StepOutput out;
  RrsStatus st;
  int steps = 0;
  while ((st = s->get_next_step(out)) == RrsStatus::Ok) ++steps;
  EXPECT_EQ(st, RrsStatus::NeedMoreData);
  const double waited_at = out.elapsed_s;
  EXPECT_EQ(s->get_next_step(out), RrsStatus::NeedMoreData);
  EXPECT_EQ(out.elapsed_s, waited_at);  // no time passes without a step
  ASSERT_EQ(s->set_next_target(lin(shifted(Vec3(-0.1, 0.15, 0)))), RrsStatus::Ok);
  const std::vector<StepOutput> rest = run(*s);
  EXPECT_NEAR(rest.front().elapsed_s, waited_at + 0.012, 1e-12);
  EXPECT_EQ(rest.back().status, RrsStatus::FinalStep);
  EXPECT_EQ(rest.back().target_id, 2);
}

TEST_F(SessionTest, TheSimulatedArmFollowsWithTheLagOfThePositionLoop) {
  // Without velocity feed-forward the P position loop trails a command moving at q̇ by q̇/K_PP
  // (docs/control.md): each axis's largest following error must be that lag (within the acceleration phases'
  // dynamics), the arm must settle on the target, and the ODE world and the reference must agree along the
  // way.
  const auto gains = model_gains(*m);
  ASSERT_TRUE(gains.ok()) << gains.error();
  const VecX target = deg({-20, 40, -120, 30, 20, 10});
  std::vector<std::vector<StepOutput>> traces;
  for (const char* backend : {"reference", "ode", "ode"}) {
    auto s = open(backend, false, traces.size() < 2 ? 2.5e-4 : 1e-3);  // the last at the fast 1 ms
    ASSERT_TRUE(s);
    ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
    ASSERT_EQ(s->set_next_target(ptp(target)), RrsStatus::Ok);
    std::vector<StepOutput> outs = run(*s);
    ASSERT_EQ(outs.back().status, RrsStatus::FinalStep) << backend;
    for (int k = 0; k < 6; ++k) {
      double lag = 0, v = 0;
      for (size_t j = 1; j < outs.size(); ++j) {
        lag = std::max(lag, std::fabs(outs[j].following_error[k]));
        v = std::max(v, std::fabs(outs[j].q_cmd[k] - outs[j - 1].q_cmd[k]) / 0.012);
      }
      const double expected = v / (*gains)[k].K_PP;
      EXPECT_GT(lag, 0.7 * expected) << backend << " A" << k + 1;
      EXPECT_LT(lag, 1.3 * expected + 1e-3) << backend << " A" << k + 1;
    }
    StepOutput out;
    for (int k = 0; k < 100; ++k) ASSERT_EQ(s->get_next_step(out), RrsStatus::FinalStep);  // 1.2 s standing
    EXPECT_LT(out.following_error.cwiseAbs().maxCoeff(), 2e-3) << backend;
    EXPECT_NEAR(out.elapsed_s, outs.back().elapsed_s + 1.2, 1e-9);
    traces.push_back(std::move(outs));
  }
  // [rad]: the two backends, same controller, same command, at 0.25 ms (measured 2.7e-4 apart along this fast
  // move), and ODE at the fast 1 ms substep against that reference (3.9e-4). (The reference's RK4 is the
  // step-sensitive one here: its sign-function Coulomb friction costs it 8.4e-4 rad at 1 ms.)
  auto apart = [&](int a, int b) {
    double worst = 0;
    for (size_t j = 0; j < traces[a].size(); ++j)
      worst = std::max(worst, (traces[a][j].q_act - traces[b][j].q_act).cwiseAbs().maxCoeff());
    return worst;
  };
  ASSERT_EQ(traces[1].size(), traces[0].size());
  ASSERT_EQ(traces[2].size(), traces[0].size());
  EXPECT_LT(apart(1, 0), 4e-4);
  EXPECT_LT(apart(2, 0), 5e-4);
}

TEST_F(SessionTest, ModalSettingsThenTargetsAsAnOlpSendsThem) {
  auto s = open("none");
  ASSERT_TRUE(s);
  ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
  const Iso3 A = shifted(Vec3(0, 0.12, 0)), C = shifted(Vec3(-0.06, 0.06, 0));
  const Vec3 via = X0.translation() + Vec3(-0.06 * std::sqrt(0.5), 0.06 + 0.06 * std::sqrt(0.5), 0);
  EXPECT_EQ(s->select_motion_type(MotionType::Lin), RrsStatus::Ok);
  EXPECT_EQ(s->set_cartesian_position_speed(0.2), RrsStatus::Ok);
  EXPECT_EQ(s->select_flyby_mode(true), RrsStatus::Ok);
  EXPECT_EQ(s->set_flyby_criterion(Approx::distance(0.015)), RrsStatus::Ok);
  EXPECT_EQ(s->set_next_target(10, Target{std::nullopt, A, std::nullopt, std::nullopt}), RrsStatus::Ok);
  EXPECT_EQ(s->select_motion_type(MotionType::Circ), RrsStatus::Ok);
  EXPECT_EQ(s->select_flyby_mode(false), RrsStatus::Ok);
  Iso3 V = Iso3::Identity();
  V.translation() = via;
  EXPECT_EQ(s->set_next_target(11, Target{std::nullopt, V, std::nullopt, std::nullopt}),
            RrsStatus::Ok);  // via
  EXPECT_EQ(s->set_next_target(12, Target{std::nullopt, C, std::nullopt, std::nullopt}), RrsStatus::Ok);
  const std::vector<StepOutput> outs = run(*s);
  EXPECT_EQ(outs.back().status, RrsStatus::FinalStep);
  EXPECT_EQ(outs.back().target_id, 12);
  EXPECT_EQ(s->current_target_id(), 12);
  // The same as the program with these motions.
  Program p;
  p.q_start = q0;
  MotionSpec l = lin(A, Approx::distance(0.015)), c = circ(via, C);
  l.speeds.vel_cp = c.speeds.vel_cp = 0.2;
  p.motions = {l, c};
  const PlanResult r = plan_program(m, p);
  ASSERT_EQ(r.samples.size(), outs.size() + 1);
  for (size_t k = 0; k < outs.size(); ++k) ASSERT_EQ(outs[k].q_cmd, r.samples[k + 1].q) << k;
}

TEST_F(SessionTest, OutOfRangeServiceArgumentsAreErrors) {
  auto s = open("none");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->set_cartesian_position_speed(1e9), RrsStatus::InvalidArgument);
  EXPECT_EQ(s->set_cartesian_position_speed(std::nan("")), RrsStatus::InvalidArgument);
  EXPECT_EQ(s->set_cartesian_position_acceleration(-1), RrsStatus::InvalidArgument);
  EXPECT_EQ(s->set_cartesian_orientation_speed(std::numeric_limits<double>::infinity()),
            RrsStatus::InvalidArgument);
  EXPECT_EQ(s->set_joint_speed_fraction(1.5), RrsStatus::InvalidArgument);
  EXPECT_EQ(s->set_override_speed(0), RrsStatus::InvalidArgument);
  EXPECT_EQ(s->set_flyby_criterion(Approx::distance(-0.01)), RrsStatus::InvalidArgument);
  EXPECT_EQ(s->set_flyby_criterion(Approx{}), RrsStatus::InvalidArgument);
  EXPECT_EQ(s->select_motion_type(MotionType::Wait), RrsStatus::InvalidArgument);
  EXPECT_EQ(s->message_count(), 9);
  EXPECT_EQ(s->get_message()->text, "SET_CARTESIAN_POSITION_SPEED: must be in [0.0001, 10] m/s (got 1e+09)");
  // Still usable, and the bad values changed nothing: the LIN runs at the default 0.3 m/s.
  ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
  EXPECT_EQ(s->select_motion_type(MotionType::Lin), RrsStatus::Ok);
  EXPECT_EQ(s->set_next_target(1, Target{std::nullopt, shifted(Vec3(0, 0.1, 0)), std::nullopt, std::nullopt}),
            RrsStatus::Ok);
  Program p;
  p.q_start = q0;
  p.motions = {lin(shifted(Vec3(0, 0.1, 0)))};
  EXPECT_EQ(run(*s).size() + 1, plan_program(m, p).samples.size());
}

TEST_F(SessionTest, IdentificationKinematicsAndInterpolationTime) {
  auto s = open("none");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->robot_stamp().manipulator, "puma560");
  EXPECT_EQ(s->home_joint_position(), m->home);
  Iso3 X;
  int status = -1, turn = -1;
  ASSERT_EQ(s->forward_kinematic(q0, X, status, turn), RrsStatus::Ok);
  EXPECT_LT((X.matrix() - X0.matrix()).norm(), 1e-15);
  EXPECT_EQ(status, *ik.status_bits(q0));
  EXPECT_EQ(turn, ik.turn_bits(q0));
  VecX q;
  ASSERT_EQ(s->inverse_kinematic(Target{std::nullopt, X, status, turn}, VecX(), q), RrsStatus::Ok);
  EXPECT_LT((q - q0).norm(), 1e-9);
  EXPECT_EQ(s->forward_kinematic(VecX::Zero(3), X, status, turn), RrsStatus::InvalidArgument);
  Iso3 far = X0;
  far.translation() += Vec3(3, 0, 0);
  EXPECT_EQ(s->inverse_kinematic(Target{std::nullopt, far, std::nullopt, std::nullopt}, VecX(), q),
            RrsStatus::MotionRefused);
  // The IPO cycle: KUKA's IPO_FAST, then every step is 4 ms; not while motions are queued.
  ASSERT_EQ(s->set_interpolation_time(0.004), RrsStatus::Ok);
  ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
  ASSERT_EQ(s->set_next_target(ptp(deg({0, 40, -120, 0, 30, 0}))), RrsStatus::Ok);
  EXPECT_EQ(s->set_interpolation_time(0.012), RrsStatus::WrongState);
  const std::vector<StepOutput> outs = run(*s);
  EXPECT_NEAR(outs[0].elapsed_s, 0.004, 1e-15);
  EXPECT_NEAR(outs.back().elapsed_s, 0.004 * outs.size(), 1e-12);
  for (double bad : {0.0, -0.004, std::nan(""), HUGE_VAL})
    EXPECT_EQ(s->set_interpolation_time(bad), RrsStatus::InvalidArgument) << bad;
  ASSERT_EQ(s->set_interpolation_time(0.0041), RrsStatus::Ok);  // 17 equal substeps of at most 0.25 ms
  Session::RcsParameter substep;
  ASSERT_EQ(s->get_rcs_data("control_step_s", substep), RrsStatus::Ok);
  EXPECT_DOUBLE_EQ(std::stod(substep.contents), 0.0041 / 17);
  ASSERT_EQ(s->get_rcs_data("substep_s", substep), RrsStatus::Ok);  // the largest, as set
  EXPECT_DOUBLE_EQ(std::stod(substep.contents), 2.5e-4);
}

TEST_F(SessionTest, ATcpWrenchIsHeldByTheDrives) {
  // Standing still, the drives must hold the tool's push: Δτ_link = Jᵀ·w, up to what static friction takes
  // (at rest it carries up to the Coulomb torque |i|·T_c, so the integrators may stop anywhere in that band).
  const Vec6 w = (Vec6() << 0, 0, -80, 0, 0, 0).finished();  // 80 N down at the TCP (TCP axes)
  VecX tau[2];
  for (int k = 0; k < 2; ++k) {
    auto s = open("reference");
    ASSERT_TRUE(s);
    ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
    if (k == 1) {
      ASSERT_EQ(s->set_tcp_wrench(w), RrsStatus::Ok);
    }
    ASSERT_EQ(s->set_next_target(ptp(q0)), RrsStatus::Ok);
    StepOutput out;
    for (int j = 0; j < 150; ++j) ASSERT_GE(static_cast<int>(s->get_next_step(out)), 0);
    tau[k] = out.tau_motor;
    for (int i = 0; i < 6; ++i) tau[k][i] *= m->drives[i].gear_ratio;  // link side
  }
  const Iso3 X = tcp_in_world(*m, q0);
  Vec6 w_world;
  w_world << X.linear() * w.head<3>(), X.linear() * w.tail<3>();
  const VecX expected = geometric_jacobian(*m, q0).transpose() * w_world;
  const VecX got = tau[1] - tau[0];
  for (int i = 0; i < 6; ++i) {
    const DriveParams& d = m->drives[i];
    const double band = d.abs_ratio() * std::max(d.coulomb_positive, d.coulomb_negative);
    EXPECT_LE(std::fabs(got[i] - expected[i]), band + 1e-3)
        << "A" << i + 1 << ": " << got[i] << " vs " << expected[i];
  }
  EXPECT_GT(got[1] / expected[1], 0.5);  // A2 and A3 carry most of it, with the right sign
  EXPECT_GT(got[2] / expected[2], 0.5);
  auto s = open("none");
  EXPECT_EQ(s->set_tcp_wrench(Vec6::Constant(std::nan(""))), RrsStatus::InvalidArgument);
}

TEST_F(SessionTest, MachineDataByParameterIdResetAndTerminate) {
  auto s = open("ode");
  ASSERT_TRUE(s);
  const std::vector<std::string> ids = s->rcs_parameter_ids();
  EXPECT_EQ(ids.size(), 12u + 6 * 9);
  Session::RcsParameter p;
  for (const std::string& id : ids) EXPECT_EQ(s->get_rcs_data(id, p), RrsStatus::Ok) << id;
  ASSERT_EQ(s->get_rcs_data("A2.K_PP", p), RrsStatus::Ok);
  EXPECT_TRUE(p.writable);
  EXPECT_DOUBLE_EQ(std::stod(p.contents), (*model_gains(*m))[1].K_PP);
  ASSERT_EQ(s->get_rcs_data("ipo_cycle_s", p), RrsStatus::Ok);
  EXPECT_EQ(p.contents, "0.012");
  EXPECT_EQ(s->get_rcs_data("A7.K_PP", p), RrsStatus::InvalidArgument);
  EXPECT_EQ(s->modify_rcs_data("A2.qd_max_rad_s", "3"), RrsStatus::InvalidArgument);  // read-only
  EXPECT_EQ(s->modify_rcs_data("A2.K_PP", "fast"), RrsStatus::InvalidArgument);
  EXPECT_EQ(s->modify_rcs_data("A2.K_PP", "-4"), RrsStatus::InvalidArgument);
  ASSERT_EQ(s->modify_rcs_data("A2.K_PP", "5"), RrsStatus::Ok);
  ASSERT_EQ(s->get_rcs_data("A2.K_PP", p), RrsStatus::Ok);
  EXPECT_EQ(p.contents, "5");
  ASSERT_EQ(s->modify_rcs_data("ipo_cycle_s", "0.004"), RrsStatus::Ok);
  // A2 now trails a long slow move by v/K_PP with the new K_PP (2 s at 33°/s: the lag reaches steady state).
  ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
  MotionSpec slow = ptp(deg({10, 110, -135, 15, 40, -15}));
  slow.speeds.vel_axis = 0.3;
  ASSERT_EQ(s->set_next_target(slow), RrsStatus::Ok);
  EXPECT_EQ(s->modify_rcs_data("A2.K_P", "0.1"), RrsStatus::WrongState);  // not while moving
  StepOutput out;
  double lag = 0, v = 0;
  VecX prev = q0;
  while (s->get_next_step(out) == RrsStatus::Ok) {
    lag = std::max(lag, std::fabs(out.following_error[1]));
    v = std::max(v, std::fabs(out.q_cmd[1] - prev[1]) / 0.004);
    prev = out.q_cmd;
  }
  EXPECT_NEAR(lag, v / 5, 0.05 * v / 5);
  // RESET: queue and messages gone, standing at the last command.
  ASSERT_EQ(s->set_next_target(ptp(q0)), RrsStatus::Ok);
  ASSERT_EQ(s->get_next_step(out), RrsStatus::Ok);
  EXPECT_GT(s->message_count(), 0);
  ASSERT_EQ(s->reset(), RrsStatus::Ok);
  EXPECT_EQ(s->message_count(), 0);
  EXPECT_EQ(s->get_next_step(out), RrsStatus::FinalStep);  // nothing queued any more
  s->terminate();
  EXPECT_EQ(s->get_next_step(out), RrsStatus::WrongState);
  EXPECT_EQ(s->set_initial_position(q0), RrsStatus::WrongState);
}

TEST_F(SessionTest, DynamicsAndWorkFramesChangeBetweenMotions) {
  auto s = open("none");
  ASSERT_TRUE(s);
  ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
  ASSERT_EQ(s->set_next_target(ptp(deg({0, 40, -120, 0, 30, 0}))), RrsStatus::Ok);
  EXPECT_EQ(s->select_dynamics(DynamicsBackend::Ode), RrsStatus::WrongState);  // not while a motion is queued
  std::vector<StepOutput> outs = run(*s);
  EXPECT_EQ(outs.back().following_error.norm(), 0.0);
  ASSERT_EQ(s->select_dynamics(DynamicsBackend::Ode), RrsStatus::Ok);  // from here on the arm is simulated
  EXPECT_EQ(s->select_dynamics(static_cast<DynamicsBackend>(7)), RrsStatus::InvalidArgument);
  ASSERT_EQ(s->set_next_target(ptp(q0)), RrsStatus::Ok);
  outs = run(*s);
  double lag = 0;
  for (const StepOutput& o : outs) lag = std::max(lag, o.following_error.cwiseAbs().maxCoeff());
  EXPECT_GT(lag, 1e-3);
  // The robot base 0.5 m further along x: the same joints put the TCP 0.5 m further, targets follow the
  // frame.
  Iso3 base = Iso3::Identity();
  base.translation() = Vec3(0.5, 0, 0);
  ASSERT_EQ(s->select_work_frames(base, m->tool), RrsStatus::Ok);
  Iso3 X;
  int status = 0, turn = 0;
  ASSERT_EQ(s->forward_kinematic(q0, X, status, turn), RrsStatus::Ok);
  EXPECT_LT((X.translation() - X0.translation() - Vec3(0.5, 0, 0)).norm(), 1e-12);
  Iso3 target = X;
  target.translation() += Vec3(0, 0.1, 0);
  ASSERT_EQ(s->set_next_target(lin(target)), RrsStatus::Ok);
  outs = run(*s);
  EXPECT_LT((outs.back().X_cmd.translation() - target.translation()).norm(), 1e-9);
  Iso3 sheared = Iso3::Identity();
  sheared.linear()(0, 1) = 0.3;
  EXPECT_EQ(s->select_work_frames(sheared, m->tool), RrsStatus::InvalidArgument);
}

TEST_F(SessionTest, StopContinueAndCancelKeepThePath) {
  auto s = open("none");
  ASSERT_TRUE(s);
  ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
  const Iso3 end = shifted(Vec3(0, 0.2, 0));
  auto on_line = [&](const StepOutput& o) {
    const Vec3 r = o.X_cmd.translation() - X0.translation();
    return (r - Vec3::UnitY() * r.y()).norm();
  };
  ASSERT_EQ(s->set_next_target(lin(end)), RrsStatus::Ok);
  std::vector<StepOutput> outs;
  StepOutput out;
  for (int k = 0; k < 30; ++k) ASSERT_EQ(s->get_next_step(out), RrsStatus::Ok), outs.push_back(out);
  ASSERT_EQ(s->stop_motion(), RrsStatus::Ok);
  for (int k = 0; k < 60; ++k) ASSERT_EQ(s->get_next_step(out), RrsStatus::Ok), outs.push_back(out);
  const double stopped_at = out.X_cmd.translation().y();
  ASSERT_EQ(s->get_next_step(out), RrsStatus::Ok);
  EXPECT_EQ(out.X_cmd.translation().y(), stopped_at);        // at rest …
  EXPECT_LT(stopped_at - X0.translation().y(), 0.2 - 0.01);  // … before the end of the line
  ASSERT_EQ(s->continue_motion(), RrsStatus::Ok);
  RrsStatus st;
  while ((st = s->get_next_step(out)) == RrsStatus::Ok) outs.push_back(out);
  outs.push_back(out);
  EXPECT_EQ(st, RrsStatus::FinalStep);
  EXPECT_LT((out.X_cmd.translation() - end.translation()).norm(), 1e-9);
  // On the line throughout, never backwards, and within the joint limits at every step.
  double y = -1e9;
  for (size_t k = 1; k < outs.size(); ++k) {
    EXPECT_LT(on_line(outs[k]), 1e-9) << k;
    EXPECT_GE(outs[k].X_cmd.translation().y(), y - 1e-12) << k;
    y = outs[k].X_cmd.translation().y();
    for (int i = 0; i < 6; ++i) {
      const double v = (outs[k].q_cmd[i] - outs[k - 1].q_cmd[i]) / 0.012;
      EXPECT_LE(std::fabs(v), m->limits[i].qd_max * 1.001) << k;
    }
  }
  // CANCEL: stops on the path and forgets the rest; a new target starts from there.
  ASSERT_EQ(s->set_next_target(lin(shifted(Vec3(0, 0, 0)))), RrsStatus::Ok);
  for (int k = 0; k < 20; ++k) ASSERT_EQ(s->get_next_step(out), RrsStatus::Ok);
  ASSERT_EQ(s->cancel_motion(), RrsStatus::Ok);
  while ((st = s->get_next_step(out)) == RrsStatus::Ok) {
  }
  EXPECT_EQ(st, RrsStatus::FinalStep);
  const double cancelled_at = out.X_cmd.translation().y();
  EXPECT_GT(cancelled_at, X0.translation().y() + 0.01);  // it did not finish the way back
  EXPECT_LT(on_line(out), 1e-9);
  ASSERT_EQ(s->get_next_step(out), RrsStatus::FinalStep);
  EXPECT_EQ(out.X_cmd.translation().y(), cancelled_at);
  ASSERT_EQ(s->set_next_target(lin(shifted(Vec3(0, 0.05, 0)))), RrsStatus::Ok);
  while ((st = s->get_next_step(out)) == RrsStatus::Ok) {
  }
  EXPECT_LT((out.X_cmd.translation() - shifted(Vec3(0, 0.05, 0)).translation()).norm(), 1e-9);
}

TEST_F(SessionTest, ALookaheadChainStopsAndGoesOnMidBlendOnItsContour) {
  // Three LINs with C_DIS 20 mm, a 30° turn at P2, look-ahead depth 1 set as RCS data: GET_NEXT_STEP waits
  // for the window, the steps are the planned ones, and STOP_MOTION inside the corner's blend stops on the
  // contour, CONTINUE goes on along it to the exact stop at P3; CANCEL mid-blend stops on it for good.
  const double zone = 0.02, turn = 30 * kDegToRad;
  const Iso3 P1 = shifted(Vec3(0, 0.08, 0)), P2 = shifted(Vec3(0, 0.16, 0));
  const Iso3 P3 = shifted(Vec3(-0.12 * std::sin(turn), 0.16 + 0.12 * std::cos(turn), 0));
  MotionSpec l1 = lin(P1, Approx::distance(zone)), l2 = lin(P2, Approx::distance(zone)), l3 = lin(P3);
  for (MotionSpec* l : {&l1, &l2, &l3}) l->speeds.vel_cp = 0.3, l->speeds.planner = ProfileKind::Smooth;
  Program p;
  p.q_start = q0;
  p.settings.lookahead_depth = 1;
  p.motions = {l1, l2, l3};
  const PlanResult planned = plan_program(m, p);
  ASSERT_TRUE(planned.ok);
  ASSERT_TRUE(planned.timing[1].flyby);
  // The planned contour at the corner: samples inside the zone and off both lines.
  const Vec3 c = P2.translation(), a_dir = Vec3::UnitY(), b_dir = (P3.translation() - c).normalized();
  auto off_lines = [&](const Vec3& x) {
    const Vec3 e = x - c;
    return std::min((e - e.dot(a_dir) * a_dir).norm(), (e - e.dot(b_dir) * b_dir).norm());
  };
  auto off_plan = [&](const Vec3& x) {  // distance to the polyline of the planned samples [m]
    double d = 1e9;
    for (size_t k = 1; k < planned.samples.size(); ++k) {
      const Vec3 a = planned.samples[k - 1].X_WT.translation(), b = planned.samples[k].X_WT.translation();
      const double u =
          (b - a).squaredNorm() > 0 ? std::clamp((x - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0) : 0;
      d = std::min(d, (a + u * (b - a) - x).norm());
    }
    return d;
  };
  size_t mid = 0;  // the first planned sample well inside the blend
  for (size_t k = 0; k < planned.samples.size() && !mid; ++k)
    if (off_lines(planned.samples[k].X_WT.translation()) > 2e-4) mid = k;
  ASSERT_GT(mid, 0u);

  for (const bool cancel : {false, true}) {
    auto s = open("none");
    ASSERT_TRUE(s);
    ASSERT_EQ(s->modify_rcs_data("lookahead_depth", "1"), RrsStatus::Ok);
    EXPECT_EQ(s->modify_rcs_data("lookahead_depth", "6"), RrsStatus::InvalidArgument);
    Session::RcsParameter depth;
    ASSERT_EQ(s->get_rcs_data("lookahead_depth", depth), RrsStatus::Ok);
    EXPECT_EQ(depth.contents, "1");
    ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
    ASSERT_EQ(s->set_next_target(l1), RrsStatus::Ok);
    StepOutput out;
    EXPECT_EQ(s->get_next_step(out), RrsStatus::NeedMoreData);  // one motion known, the window needs two
    ASSERT_EQ(s->set_next_target(l2), RrsStatus::Ok);
    ASSERT_EQ(s->set_next_target(l3), RrsStatus::Ok);
    std::vector<StepOutput> outs;
    for (size_t k = 1; k <= mid; ++k) {
      ASSERT_EQ(s->get_next_step(out), RrsStatus::Ok);
      EXPECT_LT((out.q_cmd - planned.samples[k].q).cwiseAbs().maxCoeff(), 1e-12) << k;  // as planned
    }
    ASSERT_EQ(cancel ? s->cancel_motion() : s->stop_motion(), RrsStatus::Ok);
    RrsStatus st = RrsStatus::Ok;
    for (int k = 0; k < 60 && st == RrsStatus::Ok; ++k) {
      st = s->get_next_step(out);
      outs.push_back(out);
    }
    const Vec3 rest = out.X_cmd.translation();
    EXPECT_LT((rest - c).norm(), zone) << "stopped outside the corner's zone";
    EXPECT_GT(off_lines(rest), 2e-4) << "stopped on a line, not in the blend";
    if (cancel) {
      EXPECT_EQ(st, RrsStatus::FinalStep);  // the rest is forgotten
    } else {
      ASSERT_EQ(s->get_next_step(out), RrsStatus::Ok);
      EXPECT_EQ(out.X_cmd.translation(), rest);  // standing
      ASSERT_EQ(s->continue_motion(), RrsStatus::Ok);
      while ((st = s->get_next_step(out)) == RrsStatus::Ok) outs.push_back(out);
      EXPECT_EQ(st, RrsStatus::FinalStep);
      EXPECT_LT((out.X_cmd.translation() - P3.translation()).norm(), 1e-9);
    }
    // On the planned contour throughout (the player's quintic between two samples: within their chord's
    // sagitta, (3.6 mm)²/(8·8 mm) ≈ 0.2 mm at the contour's tightest), within the joint speed limits.
    for (size_t k = 0; k < outs.size(); ++k) {
      EXPECT_LT(off_plan(outs[k].X_cmd.translation()), 2e-4) << k;
      if (k == 0) continue;
      for (int i = 0; i < 6; ++i)
        EXPECT_LE(std::fabs(outs[k].q_cmd[i] - outs[k - 1].q_cmd[i]) / 0.012, m->limits[i].qd_max * 1.001);
    }
  }
}

TEST_F(SessionTest, TheSimulatedArmStopsOnThePathAndGoesOn) {
  auto s = open("ode", true);
  ASSERT_TRUE(s);
  ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
  const Iso3 end = shifted(Vec3(0, 0.2, 0));
  ASSERT_EQ(s->set_next_target(lin(end)), RrsStatus::Ok);
  StepOutput out;
  for (int k = 0; k < 30; ++k) ASSERT_EQ(s->get_next_step(out), RrsStatus::Ok);
  ASSERT_EQ(s->stop_motion(), RrsStatus::Ok);
  double off_path = 0;
  for (int k = 0; k < 80; ++k) {
    ASSERT_EQ(s->get_next_step(out), RrsStatus::Ok);
    const Vec3 r = out.X_act.translation() - X0.translation();
    off_path = std::max(off_path, (r - Vec3::UnitY() * r.y()).norm());
  }
  EXPECT_LT(out.qd_act.cwiseAbs().maxCoeff(), 1e-3);  // standing
  EXPECT_LT(off_path, 2e-3);                          // [m] the simulated TCP stayed near the line
  ASSERT_EQ(s->continue_motion(), RrsStatus::Ok);
  RrsStatus st;
  while ((st = s->get_next_step(out)) == RrsStatus::Ok) {
  }
  ASSERT_EQ(st, RrsStatus::FinalStep);
  for (int k = 0; k < 50; ++k) s->get_next_step(out);
  EXPECT_LT((out.X_act.translation() - end.translation()).norm(), 1e-3);
}

TEST_F(SessionTest, PerAxisJointSpeedsAndAccelerations) {
  // A1 at 20 % of its speed, the others at 100 %: the PTP lasts what A1 alone needs at 20 % (if it leads).
  auto s = open("none");
  ASSERT_TRUE(s);
  ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
  const VecX target = deg({-60, 45, -130, 20, 35, -10});  // A1 moves most
  VecX f = VecX::Ones(6);
  f[0] = 0.2;
  ASSERT_EQ(s->set_joint_speeds(f), RrsStatus::Ok);
  ASSERT_EQ(s->set_next_target(1, Target{target, std::nullopt, std::nullopt, std::nullopt}), RrsStatus::Ok);
  const std::vector<StepOutput> outs = run(*s);
  const JointLimits& l = m->limits[0];
  const double t1 =
      Profile::rest_to_rest(ProfileKind::Smooth, target[0] - q0[0], {0.2 * l.qd_max, l.qdd_max, l.qddd_max})
          .duration();
  EXPECT_EQ(static_cast<int>(outs.size()), static_cast<int>(std::ceil(t1 / 0.012 - 1e-9)));
  double v1 = 0;
  for (size_t k = 1; k < outs.size(); ++k)
    v1 = std::max(v1, std::fabs(outs[k].q_cmd[0] - outs[k - 1].q_cmd[0]) / 0.012);
  EXPECT_LE(v1, 0.2 * l.qd_max * 1.0001);
  EXPECT_EQ(s->set_joint_speeds(VecX::Ones(3)), RrsStatus::InvalidArgument);
  f[2] = 1.5;
  EXPECT_EQ(s->set_joint_accelerations(f), RrsStatus::InvalidArgument);
  EXPECT_NE(s->get_message()->text.find("needs one value or 6"), std::string::npos);
  EXPECT_EQ(s->get_message()->text,
            "SET_JOINT_ACCELERATIONS: acc_axis_pct/2: must be in [1, 100] % (got 150)");
}

}  // namespace
}  // namespace rds
