// The RRS service set, call by call: every service refuses the states it cannot be called in and every bad
// argument with its own status and a message naming the service, changing nothing; the modal services beyond
// speeds (target type, joint jerks, point accuracy) do what docs/rrs-services.md says, with closed-form
// timings; RESET brings a diverged session back.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <set>

#include "sim/kinematics/forward_kinematics.hpp"
#include "tests/session/session_fixture.hpp"

namespace rds {
namespace {

using test::deg;
using test::SessionTest;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Call {
  const char* service;
  std::function<RrsStatus(Session&)> call;
};

// Every service with arguments that would be fine in the right state.
std::vector<Call> all_services(const VecX& q, const Iso3& X) {
  const Target joints{q, std::nullopt, std::nullopt, std::nullopt};
  return {
      {"SET_INITIAL_POSITION", [=](Session& s) { return s.set_initial_position(q); }},
      {"SET_NEXT_TARGET", [=](Session& s) { return s.set_next_target(1, joints); }},
      {"GET_NEXT_STEP",
       [](Session& s) {
         StepOutput out;
         return s.get_next_step(out);
       }},
      {"FINISH_PROGRAM", [](Session& s) { return s.finish_program(); }},
      {"STOP_MOTION", [](Session& s) { return s.stop_motion(); }},
      {"CONTINUE_MOTION", [](Session& s) { return s.continue_motion(); }},
      {"CANCEL_MOTION", [](Session& s) { return s.cancel_motion(); }},
      {"RESET", [](Session& s) { return s.reset(); }},
      {"SELECT_MOTION_TYPE", [](Session& s) { return s.select_motion_type(MotionType::Lin); }},
      {"SELECT_TARGET_TYPE", [](Session& s) { return s.select_target_type(TargetType::Joint); }},
      {"SELECT_PLANNER", [](Session& s) { return s.select_planner(ProfileKind::Ramp); }},
      {"SET_CARTESIAN_POSITION_SPEED", [](Session& s) { return s.set_cartesian_position_speed(0.1); }},
      {"SET_CARTESIAN_POSITION_ACCELERATION",
       [](Session& s) { return s.set_cartesian_position_acceleration(1); }},
      {"SET_CARTESIAN_ORIENTATION_SPEED", [](Session& s) { return s.set_cartesian_orientation_speed(1); }},
      {"SET_JOINT_SPEEDS", [](Session& s) { return s.set_joint_speeds(VecX::Constant(6, 0.5)); }},
      {"SET_JOINT_ACCELERATIONS",
       [](Session& s) { return s.set_joint_accelerations(VecX::Constant(6, 0.5)); }},
      {"SET_JOINT_JERKS", [](Session& s) { return s.set_joint_jerks(VecX::Constant(6, 0.5)); }},
      {"SET_OVERRIDE_SPEED", [](Session& s) { return s.set_override_speed(0.5); }},
      {"SELECT_FLYBY_MODE", [](Session& s) { return s.select_flyby_mode(true); }},
      {"SELECT_FLYBY_CRITERIA", [](Session& s) { return s.set_flyby_criterion(Approx::distance(0.01)); }},
      {"SET_FLYBY_CRITERIA_PARAMETER",
       [](Session& s) { return s.set_flyby_criteria_parameter(FlybyCriterion::Velocity, 0.3); }},
      {"SELECT_FLYBY_CRITERIA", [](Session& s) { return s.select_flyby_criteria(FlybyCriterion::Ptp); }},
      {"CANCEL_FLYBY_CRITERIA", [](Session& s) { return s.cancel_flyby_criteria(FlybyCriterion::Ptp); }},
      {"CANCEL_FLYBY_CRITERIA", [](Session& s) { return s.cancel_flyby_criteria(); }},
      {"SELECT_POINT_ACCURACY", [](Session& s) { return s.select_point_accuracy(PointAccuracy::Fine); }},
      {"SET_POINT_ACCURACY_PARAMETER",
       [](Session& s) { return s.set_point_accuracy_parameter(PointAccuracy::Fine, 2e-4); }},
      {"SET_INTERPOLATION_TIME", [](Session& s) { return s.set_interpolation_time(0.004); }},
      {"MODIFY_RCS_DATA", [](Session& s) { return s.modify_rcs_data("A1.K_PP", "9"); }},
      {"GET_RCS_DATA",
       [](Session& s) {
         Session::RcsParameter p;
         return s.get_rcs_data("A1.K_PP", p);
       }},
      {"GET_FORWARD_KINEMATIC",
       [=](Session& s) {
         Iso3 T;
         int status = 0, turn = 0;
         return s.forward_kinematic(q, T, status, turn);
       }},
      {"GET_INVERSE_KINEMATIC",
       [=](Session& s) {
         VecX out;
         return s.inverse_kinematic(Target{std::nullopt, X, std::nullopt, std::nullopt}, q, out);
       }},
      {"SELECT_DYNAMICS", [](Session& s) { return s.select_dynamics(DynamicsBackend::Reference); }},
      {"SELECT_WORK_FRAMES",
       [](Session& s) { return s.select_work_frames(Iso3::Identity(), Iso3::Identity()); }},
      {"SET_PAYLOAD_PARAMETER",
       [](Session& s) {
         Payload p;
         p.mass = 1;
         return s.set_payload(p);
       }},
      {"SET_TCP_WRENCH", [](Session& s) { return s.set_tcp_wrench(Vec6::Zero()); }},
  };
}

// The call's status, and that it queued exactly one message naming the service when it failed.
RrsStatus checked(Session& s, const Call& c) {
  const int before = s.message_count();
  const RrsStatus st = c.call(s);
  if (static_cast<int>(st) < 0) {
    EXPECT_EQ(s.message_count(), before + 1) << c.service;
    while (s.message_count() > before + 1) s.get_message();
    std::optional<RcsMessage> last;
    while (auto msg = s.get_message()) last = msg;  // the newest
    // A refused motion is the interpolator's message: it names the motion (number and type) instead.
    const bool names = last && (last->text.find(c.service) != std::string::npos ||
                                (st == RrsStatus::MotionRefused && last->text.find("motion ") == 0));
    EXPECT_TRUE(names) << c.service << ": " << (last ? last->text : "(no message)");
    if (last) EXPECT_EQ(last->text.find('\n'), std::string::npos) << "not one line: " << last->text;
  }
  return st;
}

TEST_F(SessionTest, EveryServiceRefusesTheStatesItCannotBeCalledIn) {
  const std::vector<Call> calls = all_services(q0, X0);
  const std::set<std::string> needs_position = {"SET_NEXT_TARGET", "GET_NEXT_STEP",   "FINISH_PROGRAM",
                                                "STOP_MOTION",     "CONTINUE_MOTION", "CANCEL_MOTION"};
  const std::set<std::string> needs_idle = {"SET_INTERPOLATION_TIME", "MODIFY_RCS_DATA", "SELECT_DYNAMICS",
                                            "SELECT_WORK_FRAMES"};
  // Before SET_INITIAL_POSITION: only what needs a position is refused.
  for (const Call& c : calls) {
    auto s = open("ode");
    ASSERT_TRUE(s);
    const RrsStatus st = checked(*s, c);
    EXPECT_EQ(st == RrsStatus::WrongState, needs_position.count(c.service) > 0) << c.service;
    // ... and the session is usable afterwards: a PTP runs to its final step.
    ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok) << c.service;
    ASSERT_EQ(s->select_motion_type(MotionType::Ptp), RrsStatus::Ok);
    ASSERT_EQ(s->set_next_target(1, Target{deg({0, 45, -130, 10, 35, -10}), {}, {}, {}}), RrsStatus::Ok)
        << c.service;
    EXPECT_EQ(run(*s).back().status, RrsStatus::FinalStep) << c.service;
  }
  // While a motion is queued: what changes the machine is refused.
  for (const Call& c : calls) {
    auto s = open("ode");
    ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
    ASSERT_EQ(s->set_next_target(ptp(deg({0, 45, -130, 10, 35, -10}))), RrsStatus::Ok);
    StepOutput out;
    ASSERT_EQ(s->get_next_step(out), RrsStatus::Ok);
    const RrsStatus st = checked(*s, c);
    EXPECT_EQ(st == RrsStatus::WrongState, needs_idle.count(c.service) > 0) << c.service;
  }
  // After TERMINATE: everything.
  for (const Call& c : calls) {
    auto s = open("ode");
    ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
    s->terminate();
    EXPECT_EQ(checked(*s, c), RrsStatus::WrongState) << c.service;
  }
}

TEST_F(SessionTest, BadArgumentsOfEveryKindChangeNothing) {
  const Iso3 far = shifted(Vec3(5, 0, 0));
  VecX q_nan = q0, q_inf = q0;
  q_nan[1] = kNan;
  q_inf[4] = kInf;
  Iso3 X_nan = X0;
  X_nan.translation().x() = kNan;
  const std::vector<Call> bad = {
      {"SET_INITIAL_POSITION", [&](Session& s) { return s.set_initial_position(q_inf); }},
      {"SELECT_MOTION_TYPE", [](Session& s) { return s.select_motion_type(static_cast<MotionType>(42)); }},
      {"SELECT_TARGET_TYPE", [](Session& s) { return s.select_target_type(static_cast<TargetType>(-1)); }},
      {"SELECT_TARGET_TYPE", [](Session& s) { return s.select_target_type(TargetType::CircVia); }},
      {"SELECT_TARGET_TYPE",
       [&](Session& s) {
         return s.select_target_type(TargetType::CircVia, Target{q_nan, {}, {}, {}});
       }},
      {"SELECT_PLANNER", [](Session& s) { return s.select_planner(static_cast<ProfileKind>(9)); }},
      {"SET_CARTESIAN_POSITION_SPEED", [](Session& s) { return s.set_cartesian_position_speed(kInf); }},
      {"SET_CARTESIAN_POSITION_ACCELERATION",
       [](Session& s) { return s.set_cartesian_position_acceleration(kNan); }},
      {"SET_CARTESIAN_ORIENTATION_SPEED", [](Session& s) { return s.set_cartesian_orientation_speed(1e9); }},
      {"SET_JOINT_SPEEDS", [](Session& s) { return s.set_joint_speeds(VecX::Constant(5, 0.5)); }},
      {"SET_JOINT_SPEEDS", [](Session& s) { return s.set_joint_speed_fraction(0); }},
      {"SET_JOINT_ACCELERATIONS", [&](Session& s) { return s.set_joint_accelerations(q_nan * 0); }},
      {"SET_JOINT_JERKS", [](Session& s) { return s.set_joint_jerks(VecX::Constant(6, 1.01)); }},
      {"SET_OVERRIDE_SPEED", [](Session& s) { return s.set_override_speed(kNan); }},
      {"SET_FLYBY_CRITERIA_PARAMETER",
       [](Session& s) { return s.set_flyby_criterion(Approx::velocity(kInf)); }},
      {"SET_FLYBY_CRITERIA_PARAMETER",
       [](Session& s) { return s.set_flyby_criteria_parameter(FlybyCriterion::Distance, -1); }},
      {"SET_FLYBY_CRITERIA_PARAMETER",
       [](Session& s) { return s.set_flyby_criteria_parameter(static_cast<FlybyCriterion>(0), 1); }},
      {"SELECT_FLYBY_CRITERIA",
       [](Session& s) { return s.select_flyby_criteria(static_cast<FlybyCriterion>(5)); }},
      {"CANCEL_FLYBY_CRITERIA",
       [](Session& s) { return s.cancel_flyby_criteria(static_cast<FlybyCriterion>(-2)); }},
      {"SELECT_POINT_ACCURACY",
       [](Session& s) { return s.select_point_accuracy(static_cast<PointAccuracy>(3)); }},
      {"SET_POINT_ACCURACY_PARAMETER",
       [](Session& s) { return s.set_point_accuracy_parameter(PointAccuracy::Ipo, 1e-3); }},
      {"SET_POINT_ACCURACY_PARAMETER",
       [](Session& s) { return s.set_point_accuracy_parameter(PointAccuracy::Fine, kNan); }},
      {"SET_INTERPOLATION_TIME", [](Session& s) { return s.set_interpolation_time(kInf); }},
      {"MODIFY_RCS_DATA", [](Session& s) { return s.modify_rcs_data("A1.K_PP", "nan"); }},
      {"MODIFY_RCS_DATA", [](Session& s) { return s.modify_rcs_data("A1.K_PP", "1e400"); }},
      {"MODIFY_RCS_DATA", [](Session& s) { return s.modify_rcs_data("A1.gear_ratio", "1"); }},
      {"MODIFY_RCS_DATA", [](Session& s) { return s.modify_rcs_data("A7.K_PP", "1"); }},
      {"MODIFY_RCS_DATA", [](Session& s) { return s.modify_rcs_data("A1.K_PP", "-3"); }},
      {"MODIFY_RCS_DATA", [](Session& s) { return s.modify_rcs_data("A1.\nK_PP", "1"); }},  // quoted escaped
      {"GET_RCS_DATA",
       [](Session& s) {
         Session::RcsParameter p;
         return s.get_rcs_data("", p);
       }},
      {"GET_RCS_DATA",
       [](Session& s) {
         Session::RcsParameter p;
         return s.get_rcs_data("A1.\r\nK_PP", p);
       }},
      {"GET_FORWARD_KINEMATIC",
       [&](Session& s) {
         Iso3 T;
         int status = 0, turn = 0;
         return s.forward_kinematic(q_nan, T, status, turn);
       }},
      {"GET_INVERSE_KINEMATIC",
       [&](Session& s) {
         VecX out;
         return s.inverse_kinematic(Target{std::nullopt, X_nan, std::nullopt, std::nullopt}, q0, out);
       }},
      {"GET_INVERSE_KINEMATIC",
       [&](Session& s) {
         VecX out;
         return s.inverse_kinematic(Target{std::nullopt, far, std::nullopt, std::nullopt}, q0, out);
       }},
      {"SELECT_DYNAMICS", [](Session& s) { return s.select_dynamics(static_cast<DynamicsBackend>(7)); }},
      {"SELECT_WORK_FRAMES",
       [](Session& s) {
         Iso3 sheared = Iso3::Identity();
         sheared.linear()(0, 1) = 0.3;
         return s.select_work_frames(sheared, Iso3::Identity());
       }},
      {"SET_PAYLOAD_PARAMETER",
       [](Session& s) {
         Payload p;
         p.mass = kNan;
         return s.set_payload(p);
       }},
      {"SET_TCP_WRENCH", [](Session& s) { return s.set_tcp_wrench(Vec6::Constant(kInf)); }},
      {"SET_NEXT_TARGET",
       [&](Session& s) {
         return s.set_next_target(3, Target{q_nan, {}, {}, {}});
       }},
      {"SET_NEXT_TARGET",
       [&](Session& s) {
         return s.set_next_target(4, Target{std::nullopt, far, {}, {}});
       }},
  };
  // The reference run: a session with only valid calls, LIN then PTP.
  auto program = [&](Session& s) {
    EXPECT_EQ(s.select_motion_type(MotionType::Lin), RrsStatus::Ok);
    EXPECT_EQ(s.set_next_target(1, Target{std::nullopt, shifted(Vec3(0, 0.1, 0)), {}, {}}), RrsStatus::Ok);
    EXPECT_EQ(s.select_motion_type(MotionType::Ptp), RrsStatus::Ok);
    EXPECT_EQ(s.set_next_target(2, Target{q0, {}, {}, {}}), RrsStatus::Ok);
    return run(s);
  };
  auto clean = open("ode");
  ASSERT_EQ(clean->set_initial_position(q0), RrsStatus::Ok);
  const std::vector<StepOutput> expected = program(*clean);
  auto s = open("ode");
  ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
  for (const Call& c : bad) {
    const RrsStatus st = checked(*s, c);
    EXPECT_TRUE(st == RrsStatus::InvalidArgument || st == RrsStatus::MotionRefused)
        << c.service << ": " << to_string(st);
  }
  ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);  // (the refused targets left nothing queued)
  const std::vector<StepOutput> got = program(*s);
  ASSERT_EQ(got.size(), expected.size());
  for (size_t k = 0; k < got.size(); ++k) {
    ASSERT_EQ(got[k].q_cmd, expected[k].q_cmd) << k;
    ASSERT_EQ(got[k].q_act, expected[k].q_act) << k;  // same gains, frames, payload, wrench, dynamics
  }
}

TEST_F(SessionTest, JointJerksLengthenASmoothPtpByTheClosedForm) {
  // A1 alone 120° with V = 190°/s, A = 950°/s², J = 9500°/s³ (V and A reached): T = D/V + V/A + A/J =
  // 0.9316 s; at half the jerk A/J doubles: 1.0316 s. Whole IPO cycles: 78 and 86.
  const VecX target = q0 + deg({-120, 0, 0, 0, 0, 0});
  auto duration = [&](ProfileKind planner, const VecX& jerks) {
    auto s = open("none");
    EXPECT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
    EXPECT_EQ(s->select_planner(planner), RrsStatus::Ok);
    EXPECT_EQ(s->set_joint_jerks(jerks), RrsStatus::Ok);
    EXPECT_EQ(s->set_next_target(1, Target{target, {}, {}, {}}), RrsStatus::Ok);
    return run(*s).back().elapsed_s;
  };
  const VecX full = VecX::Ones(6), half_a1 = (VecX(6) << 0.5, 1, 1, 1, 1, 1).finished();
  EXPECT_NEAR(duration(ProfileKind::Smooth, full), 78 * 0.012, 1e-12);
  EXPECT_NEAR(duration(ProfileKind::Smooth, half_a1), 86 * 0.012, 1e-12);
  EXPECT_NEAR(duration(ProfileKind::Smooth, half_a1.reverse()), 78 * 0.012, 1e-12);  // A6 does not move
  // The ramp planner has no jerk limit: D/V + V/A = 0.8316 s → 70 cycles, whatever the jerk setting.
  EXPECT_NEAR(duration(ProfileKind::Ramp, half_a1), 70 * 0.012, 1e-12);
}

TEST_F(SessionTest, TheTargetTypeSelectsWhatATargetMeans) {
  const VecX q1 = deg({0, 45, -130, 10, 35, -10});
  const Iso3 X1 = tcp_in_world(*m, q1);
  auto s = open("none");
  ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
  // Joint: a pose-only target is refused; with both, the joints count.
  ASSERT_EQ(s->select_target_type(TargetType::Joint), RrsStatus::Ok);
  EXPECT_EQ(s->set_next_target(1, Target{std::nullopt, X1, {}, {}}), RrsStatus::InvalidArgument);
  ASSERT_EQ(s->set_next_target(2, Target{q1, X0, {}, {}}), RrsStatus::Ok);
  EXPECT_LT((run(*s).back().q_cmd - q1).norm(), 1e-12);
  // Cartesian: joints are taken as the pose they reach, so a LIN can go to joints (on a straight line).
  ASSERT_EQ(s->select_target_type(TargetType::Cartesian), RrsStatus::Ok);
  ASSERT_EQ(s->select_motion_type(MotionType::Lin), RrsStatus::Ok);
  ASSERT_EQ(s->set_next_target(3, Target{q0, {}, {}, {}}), RrsStatus::Ok);
  const std::vector<StepOutput> line = run(*s);
  // With both, the pose counts: back to X1 although the joints say q0.
  ASSERT_EQ(s->set_next_target(4, Target{q0, X1, {}, {}}), RrsStatus::Ok);
  EXPECT_LT((run(*s).back().X_cmd.translation() - X1.translation()).norm(), 1e-9);
  EXPECT_LT((line.back().q_cmd - q0).norm(), 1e-9);
  const Vec3 a = X1.translation(), b = X0.translation();
  for (const StepOutput& o : line) {
    const Vec3 p = o.X_cmd.translation();
    EXPECT_LT(((p - a).cross(b - a)).norm() / (b - a).norm(), 1e-9);  // distance from the line
  }
  // CIRC auxiliary point by SELECT_TARGET_TYPE, then one target: the same as giving two targets.
  const Iso3 end = shifted(Vec3(-0.06, 0.06, 0));
  Iso3 via = Iso3::Identity();
  via.translation() = X0.translation() + Vec3(-0.06 * std::sqrt(0.5), 0.06 * (1 - std::sqrt(0.5)), 0);
  std::vector<StepOutput> arcs[2];
  for (int k = 0; k < 2; ++k) {
    auto c = open("none");
    ASSERT_EQ(c->set_initial_position(q0), RrsStatus::Ok);
    ASSERT_EQ(c->select_motion_type(MotionType::Circ), RrsStatus::Ok);
    if (k == 0) {
      ASSERT_EQ(c->set_next_target(1, Target{std::nullopt, via, {}, {}}), RrsStatus::Ok);
    } else {
      ASSERT_EQ(c->select_target_type(TargetType::CircVia, Target{std::nullopt, via, {}, {}}), RrsStatus::Ok);
    }
    ASSERT_EQ(c->set_next_target(2, Target{std::nullopt, end, {}, {}}), RrsStatus::Ok);
    arcs[k] = run(*c);
  }
  ASSERT_EQ(arcs[0].size(), arcs[1].size());
  ASSERT_GT(arcs[0].size(), 10u);
  for (size_t k = 0; k < arcs[0].size(); ++k) EXPECT_EQ(arcs[0][k].q_cmd, arcs[1][k].q_cmd) << k;
}

TEST_F(SessionTest, FlybyCriteriaByNumberAsRrsSelectsThem) {
  // Two LINs around a corner with C_DIS 15 mm, given the RRS way (parameter, select) and in one call: the
  // same samples; a rejected value changes nothing; cancelled, the corner is an exact stop (longer).
  const Iso3 A = shifted(Vec3(0, 0.12, 0)), B = shifted(Vec3(-0.1, 0.12, 0));
  auto corner = [&](const std::function<void(Session&)>& criteria) {
    auto s = open("none");
    EXPECT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
    EXPECT_EQ(s->select_motion_type(MotionType::Lin), RrsStatus::Ok);
    EXPECT_EQ(s->select_flyby_mode(true), RrsStatus::Ok);
    criteria(*s);
    EXPECT_EQ(s->set_next_target(1, Target{std::nullopt, A, {}, {}}), RrsStatus::Ok);
    EXPECT_EQ(s->set_next_target(2, Target{std::nullopt, B, {}, {}}), RrsStatus::Ok);
    EXPECT_EQ(s->finish_program(), RrsStatus::Ok);
    return run(*s);
  };
  const auto rrs = corner([](Session& s) {
    EXPECT_EQ(s.set_flyby_criteria_parameter(FlybyCriterion::Distance, 0.015), RrsStatus::Ok);
    EXPECT_EQ(s.select_flyby_criteria(FlybyCriterion::Velocity), RrsStatus::Ok);
    EXPECT_EQ(s.select_flyby_criteria(FlybyCriterion::Distance), RrsStatus::Ok);  // replaces C_VEL
  });
  const auto one_call = corner([](Session& s) {
    EXPECT_EQ(s.set_flyby_criterion(Approx{0.015, 2.0, std::nullopt, std::nullopt}),
              RrsStatus::InvalidArgument);  // C_VEL 200 %: neither value is taken
    EXPECT_EQ(s.set_flyby_criterion(Approx::distance(0.015)), RrsStatus::Ok);
  });
  const auto cancelled = corner([](Session& s) {
    EXPECT_EQ(s.set_flyby_criterion(Approx::distance(0.015)), RrsStatus::Ok);
    EXPECT_EQ(s.cancel_flyby_criteria(FlybyCriterion::Distance), RrsStatus::Ok);
  });
  Program p;
  p.q_start = q0;
  p.motions = {lin(A, Approx::distance(0.015)), lin(B)};
  const PlanResult planned = plan_program(m, p);
  ASSERT_EQ(rrs.size() + 1, planned.samples.size());
  ASSERT_EQ(one_call.size(), rrs.size());
  for (size_t k = 0; k < rrs.size(); ++k) {
    EXPECT_EQ(rrs[k].q_cmd, planned.samples[k + 1].q) << k;
    EXPECT_EQ(one_call[k].q_cmd, rrs[k].q_cmd) << k;
  }
  EXPECT_GT(cancelled.size(), rrs.size() + 5);  // the exact stop costs cycles
}

TEST_F(SessionTest, SubstepAndControllerCyclesAreRcsData) {
  // MODIFY_RCS_DATA substep_s gives the same run as a session opened with that substep; a sampled speed loop
  // (speed_cycle_s) changes the run; bad values and a moving arm are refused.
  const VecX target = deg({-20, 40, -120, 30, 20, 10});
  auto run_to = [&](Session& s) {
    EXPECT_EQ(s.set_initial_position(q0), RrsStatus::Ok);
    EXPECT_EQ(s.set_next_target(ptp(target)), RrsStatus::Ok);
    return run(s);
  };
  auto fast = open("ode", true, 1e-3);
  const std::vector<StepOutput> expected = run_to(*fast);
  auto s = open("ode", true);
  Session::RcsParameter p;
  for (const char* bad : {"0", "-1e-3", "0.2", "nan"})
    EXPECT_EQ(s->modify_rcs_data("substep_s", bad), RrsStatus::InvalidArgument) << bad;
  EXPECT_EQ(s->modify_rcs_data("speed_cycle_s", "-0.001"), RrsStatus::InvalidArgument);
  ASSERT_EQ(s->modify_rcs_data("substep_s", "0.001"), RrsStatus::Ok);
  ASSERT_EQ(s->get_rcs_data("substep_s", p), RrsStatus::Ok);
  EXPECT_DOUBLE_EQ(std::stod(p.contents), 0.001);
  const std::vector<StepOutput> got = run_to(*s);
  ASSERT_EQ(got.size(), expected.size());
  for (size_t k = 0; k < got.size(); ++k) ASSERT_EQ(got[k].q_act, expected[k].q_act) << k;
  ASSERT_EQ(s->modify_rcs_data("speed_cycle_s", "0.002"), RrsStatus::Ok);
  ASSERT_EQ(s->get_rcs_data("speed_cycle_s", p), RrsStatus::Ok);
  EXPECT_EQ(p.contents, "0.002");
  const std::vector<StepOutput> sampled = run_to(*s);
  double apart = 0;
  for (size_t k = 0; k < std::min(sampled.size(), got.size()); ++k)
    apart = std::max(apart, (sampled[k].q_act - got[k].q_act).cwiseAbs().maxCoeff());
  EXPECT_GT(apart, 1e-5);  // a 2 ms speed loop is not the continuous one
  ASSERT_EQ(s->set_next_target(ptp(q0)), RrsStatus::Ok);
  StepOutput out;
  ASSERT_EQ(s->get_next_step(out), RrsStatus::Ok);
  EXPECT_EQ(s->modify_rcs_data("position_cycle_s", "0.001"), RrsStatus::WrongState);
}

class PointAccuracyTest : public SessionTest {
 protected:
  // Seconds from the first step to the final step of a PTP, an exact stop and a PTP back, with `accuracy`;
  // `start_error`: the following error (largest axis) when the second motion's first sample is taken.
  double exact_stop_cycle(const std::string& dynamics, PointAccuracy accuracy, double window,
                          double* start_error, int* warnings) {
    auto s = open(dynamics, true);  // with velocity feed-forward, as the session runs by default
    EXPECT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
    EXPECT_EQ(s->select_point_accuracy(accuracy), RrsStatus::Ok);
    if (accuracy != PointAccuracy::Ipo) {
      EXPECT_EQ(s->set_point_accuracy_parameter(accuracy, window), RrsStatus::Ok);
    }
    EXPECT_EQ(s->set_next_target(1, Target{deg({-20, 40, -120, 30, 20, 10}), {}, {}, {}}), RrsStatus::Ok);
    EXPECT_EQ(s->set_next_target(2, Target{q0, {}, {}, {}}), RrsStatus::Ok);
    const std::vector<StepOutput> outs = run(*s);
    for (size_t k = 1; k < outs.size(); ++k)
      if (outs[k].target_id == 2 && outs[k - 1].target_id == 1)
        *start_error = outs[k - 1].following_error.cwiseAbs().maxCoeff();
    *warnings = 0;
    while (auto msg = s->get_message()) *warnings += msg->code == RcsCode::PositioningTimeout;
    if (accuracy != PointAccuracy::Ipo && window > 1e-9) {  // the final step waits for the window too
      EXPECT_LE(outs.back().following_error.cwiseAbs().maxCoeff(), window);
    }
    return outs.back().elapsed_s;
  }
};

TEST_F(PointAccuracyTest, WaitsForTheAxesAtAnExactStop) {
  double e_ipo = 0, e_coarse = 0, e_fine = 0, e_none = 0, e_never = 0;
  int w = 0;
  const double t_ipo = exact_stop_cycle("ode", PointAccuracy::Ipo, 0, &e_ipo, &w);
  EXPECT_EQ(w, 0);
  const double t_coarse = exact_stop_cycle("ode", PointAccuracy::Coarse, 1e-3, &e_coarse, &w);
  EXPECT_EQ(w, 0);
  const double t_fine = exact_stop_cycle("ode", PointAccuracy::Fine, 1e-4, &e_fine, &w);
  EXPECT_EQ(w, 0);
  std::printf("exact stop: IPO %.3f s (error %.2e rad), coarse %.3f s (%.2e), fine %.3f s (%.2e)\n", t_ipo,
              e_ipo, t_coarse, e_coarse, t_fine, e_fine);
  // The P position loop lags q̇/K_PP; at the command's end the axes are still on their way.
  EXPECT_GT(e_ipo, 1e-3);
  EXPECT_LE(e_coarse, 1e-3);
  EXPECT_LE(e_fine, 1e-4);
  EXPECT_GT(t_coarse, t_ipo);
  EXPECT_GT(t_fine, t_coarse);
  // Kinematic only: nothing to wait for.
  EXPECT_DOUBLE_EQ(exact_stop_cycle("none", PointAccuracy::Fine, 1e-4, &e_none, &w), t_ipo);
  // A window no axis reaches: after settle_timeout_s the program goes on with warning 106 (twice: at the
  // exact stop and at the end).
  const double t_never = exact_stop_cycle("ode", PointAccuracy::Fine, 1e-12, &e_never, &w);
  EXPECT_EQ(w, 2);
  EXPECT_NEAR(t_never, t_ipo + 2 * Session::settle_timeout_s, 0.05);
}

TEST_F(SessionTest, ResetBringsAFailedSessionBack) {
  SessionOptions o;
  o.following_error_max = 0.01;  // [rad]: a full-speed PTP lags q̇/K_PP ≈ 0.2 rad, far beyond
  auto opened = Session::initialize(m, o);
  ASSERT_TRUE(opened.ok());
  Session& s = *opened.value();
  ASSERT_EQ(s.set_initial_position(q0), RrsStatus::Ok);
  ASSERT_EQ(s.set_next_target(ptp(deg({-20, 40, -120, 30, 20, 10}))), RrsStatus::Ok);
  StepOutput out;
  RrsStatus st = RrsStatus::Ok;
  for (int k = 0; k < 200 && st == RrsStatus::Ok; ++k) st = s.get_next_step(out);
  ASSERT_EQ(st, RrsStatus::SimulationFailed);
  EXPECT_EQ(s.get_next_step(out), RrsStatus::WrongState);
  EXPECT_EQ(s.set_next_target(ptp(q0)), RrsStatus::WrongState);
  auto failure = s.get_message();  // the cause, kept in its code and text
  ASSERT_TRUE(failure);
  EXPECT_EQ(failure->code, RcsCode::FollowingErrorExceeded);
  EXPECT_EQ(failure->severity, Severity::Error);
  EXPECT_NE(failure->text.find("GET_NEXT_STEP: axis A"), std::string::npos) << failure->text;
  EXPECT_NE(failure->text.find("following error"), std::string::npos) << failure->text;
  ASSERT_EQ(s.reset(), RrsStatus::Ok);
  EXPECT_EQ(s.message_count(), 0);
  EXPECT_EQ(s.get_next_step(out), RrsStatus::FinalStep);  // standing where the command was
  EXPECT_NEAR(out.elapsed_s, 0.012, 1e-15);               // the clock starts again
  MotionSpec slow = ptp(out.q_cmd + deg({2, 0, 0, 0, 0, 0}));
  slow.speeds.vel_axis = 0.02;
  ASSERT_EQ(s.set_next_target(slow), RrsStatus::Ok);
  EXPECT_EQ(run(s).back().status, RrsStatus::FinalStep);
}

}  // namespace
}  // namespace rds
