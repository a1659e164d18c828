// Every service over the wire, as the in-process session runs it: the same call on a local session and on
// the server's gives the same status, and a failure the same message code and text (and GET_MESSAGE the same
// messages afterwards) — before SET_INITIAL_POSITION, with bad arguments of every kind, after TERMINATE.
#include <gtest/gtest.h>

#include <functional>

#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/model/load_model.hpp"
#include "tests/fixtures/build_paths.hpp"
#include "tests/server/server_fixture.hpp"

namespace rds {
namespace {

using client::Call;
using client::Reply;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN(), kInf = HUGE_VAL;

struct Row {
  const char* name;
  std::function<void(Call&)> args;  // the wire call's arguments (its service is set from `service`)
  int32_t service;
  std::function<RrsStatus(Session&)> local;  // the same call in process
};

VecX deg(std::initializer_list<double> d) {
  VecX v(static_cast<Eigen::Index>(d.size()));
  int k = 0;
  for (double x : d) v[k++] = x * kDegToRad;
  return v;
}

class ServicesTest : public test::ServerTest {
 protected:
  void SetUp() override {
    ServerTest::SetUp();
    auto loaded = load_model_file(rds::test::source_dir() + "/models/puma560.json");
    ASSERT_TRUE(loaded.ok());
    m = loaded.value();
    auto opened = Session::initialize(m, SessionOptions{});
    ASSERT_TRUE(opened.ok());
    local = std::move(opened).value();
    auto [r, s] = client_->open(server_->id(), model("puma560"));
    ASSERT_EQ(r.status, RrsStatus::Ok) << r.text;
    remote = std::move(s);
  }

  // Runs every row on both sessions, in order; the replies must be what the local session says.
  void same(const std::vector<Row>& rows, const char* when) {
    for (const Row& row : rows) {
      Call c;
      c.service = row.service;
      if (row.args) row.args(c);
      const uint64_t before = local->messages_queued();
      const RrsStatus want = row.local(*local);
      const Reply got = remote->call(c);
      EXPECT_EQ(got.status, want) << when << ": " << row.name << ": " << got.text;
      if (static_cast<int>(want) < 0 && local->messages_queued() > before) {
        EXPECT_EQ(got.code, static_cast<int>(local->newest_message()->code)) << when << ": " << row.name;
        EXPECT_EQ(got.text, local->newest_message()->text) << when << ": " << row.name;
      }
    }
    // The message queues are the same too.
    for (;;) {
      const std::optional<RcsMessage> want = local->get_message();
      const Reply got = remote->get_message();
      ASSERT_EQ(got.status, RrsStatus::Ok);
      ASSERT_EQ(got.message.has_value(), want.has_value()) << when;
      if (!want) break;
      EXPECT_EQ(got.message->text, want->text) << when;
      EXPECT_EQ(got.message->code, want->code) << when;
      EXPECT_EQ(got.message->severity, want->severity) << when;
      EXPECT_EQ(got.message->motion, want->motion) << when;
    }
  }

  std::vector<Row> every_service(const VecX& q, const Iso3& X) const {
    Target joints{q, {}, {}, {}};
    Target pose{{}, X, {}, {}};
    MotionSpec ptp;
    ptp.target.q = q;
    return {
        {"SET_NEXT_TARGET", [=](Call& c) { c.target_id = 1, c.target = joints; }, rds_wire_SET_NEXT_TARGET,
         [=](Session& s) { return s.set_next_target(1, joints); }},
        {"SET_MOTION", [=](Call& c) { c.motion = ptp; }, rds_wire_SET_MOTION,
         [=](Session& s) { return s.set_next_target(ptp); }},
        {"GET_NEXT_STEP", nullptr, rds_wire_GET_NEXT_STEP,
         [](Session& s) {
           StepOutput o;
           return s.get_next_step(o);
         }},
        {"FINISH_PROGRAM", nullptr, rds_wire_FINISH_PROGRAM, [](Session& s) { return s.finish_program(); }},
        {"STOP_MOTION", nullptr, rds_wire_STOP_MOTION, [](Session& s) { return s.stop_motion(); }},
        {"CONTINUE_MOTION", nullptr, rds_wire_CONTINUE_MOTION,
         [](Session& s) { return s.continue_motion(); }},
        {"CANCEL_MOTION", nullptr, rds_wire_CANCEL_MOTION, [](Session& s) { return s.cancel_motion(); }},
        {"SELECT_MOTION_TYPE", [](Call& c) { c.selection = 1; }, rds_wire_SELECT_MOTION_TYPE,
         [](Session& s) { return s.select_motion_type(MotionType::Lin); }},
        {"SELECT_TARGET_TYPE", [](Call& c) { c.target_type = 2; }, rds_wire_SELECT_TARGET_TYPE,
         [](Session& s) { return s.select_target_type(TargetType::Cartesian); }},
        {"SELECT_PLANNER", [](Call& c) { c.selection = 0; }, rds_wire_SELECT_PLANNER,
         [](Session& s) { return s.select_planner(ProfileKind::Ramp); }},
        {"SET_CARTESIAN_POSITION_SPEED", [](Call& c) { c.value = 0.2; },
         rds_wire_SET_CARTESIAN_POSITION_SPEED,
         [](Session& s) { return s.set_cartesian_position_speed(0.2); }},
        {"SET_CARTESIAN_POSITION_ACCELERATION", [](Call& c) { c.value = 1.5; },
         rds_wire_SET_CARTESIAN_POSITION_ACCELERATION,
         [](Session& s) { return s.set_cartesian_position_acceleration(1.5); }},
        {"SET_CARTESIAN_ORIENTATION_SPEED", [](Call& c) { c.value = 2; },
         rds_wire_SET_CARTESIAN_ORIENTATION_SPEED,
         [](Session& s) { return s.set_cartesian_orientation_speed(2); }},
        {"SET_JOINT_SPEED_FRACTION", [](Call& c) { c.value = 0.5; }, rds_wire_SET_JOINT_SPEED_FRACTION,
         [](Session& s) { return s.set_joint_speed_fraction(0.5); }},
        {"SET_JOINT_ACCELERATION_FRACTION", [](Call& c) { c.value = 0.5; },
         rds_wire_SET_JOINT_ACCELERATION_FRACTION,
         [](Session& s) { return s.set_joint_acceleration_fraction(0.5); }},
        {"SET_JOINT_SPEEDS", [](Call& c) { c.joints = VecX::Constant(6, 0.4); }, rds_wire_SET_JOINT_SPEEDS,
         [](Session& s) { return s.set_joint_speeds(VecX::Constant(6, 0.4)); }},
        {"SET_JOINT_ACCELERATIONS", [](Call& c) { c.joints = VecX::Constant(6, 0.4); },
         rds_wire_SET_JOINT_ACCELERATIONS,
         [](Session& s) { return s.set_joint_accelerations(VecX::Constant(6, 0.4)); }},
        {"SET_JOINT_JERKS", [](Call& c) { c.joints = VecX::Constant(6, 0.4); }, rds_wire_SET_JOINT_JERKS,
         [](Session& s) { return s.set_joint_jerks(VecX::Constant(6, 0.4)); }},
        {"SET_OVERRIDE_SPEED", [](Call& c) { c.value = 0.8; }, rds_wire_SET_OVERRIDE_SPEED,
         [](Session& s) { return s.set_override_speed(0.8); }},
        {"SELECT_FLYBY_MODE", [](Call& c) { c.selection = 1; }, rds_wire_SELECT_FLYBY_MODE,
         [](Session& s) { return s.select_flyby_mode(true); }},
        {"SET_FLYBY_CRITERIA_PARAMETER", [](Call& c) { c.criterion = 1, c.value = 0.02; },
         rds_wire_SET_FLYBY_CRITERIA_PARAMETER,
         [](Session& s) { return s.set_flyby_criteria_parameter(FlybyCriterion::Distance, 0.02); }},
        {"SELECT_FLYBY_CRITERIA", [](Call& c) { c.selection = 1; }, rds_wire_SELECT_FLYBY_CRITERIA,
         [](Session& s) { return s.select_flyby_criteria(FlybyCriterion::Distance); }},
        {"CANCEL_FLYBY_CRITERIA", [](Call& c) { c.criterion = 0; }, rds_wire_CANCEL_FLYBY_CRITERIA,
         [](Session& s) { return s.cancel_flyby_criteria(); }},
        {"SET_FLYBY_CRITERION", [](Call& c) { c.approx = Approx::distance(0.01); },
         rds_wire_SET_FLYBY_CRITERION,
         [](Session& s) { return s.set_flyby_criterion(Approx::distance(0.01)); }},
        {"SELECT_POINT_ACCURACY", [](Call& c) { c.selection = 1; }, rds_wire_SELECT_POINT_ACCURACY,
         [](Session& s) { return s.select_point_accuracy(PointAccuracy::Coarse); }},
        {"SET_POINT_ACCURACY_PARAMETER", [](Call& c) { c.criterion = 1, c.value = 2e-3; },
         rds_wire_SET_POINT_ACCURACY_PARAMETER,
         [](Session& s) { return s.set_point_accuracy_parameter(PointAccuracy::Coarse, 2e-3); }},
        {"SET_INTERPOLATION_TIME", [](Call& c) { c.value = 0.012; }, rds_wire_SET_INTERPOLATION_TIME,
         [](Session& s) { return s.set_interpolation_time(0.012); }},
        {"MODIFY_RCS_DATA", [](Call& c) { c.id = "override_speed", c.contents = "0.9"; },
         rds_wire_MODIFY_RCS_DATA, [](Session& s) { return s.modify_rcs_data("override_speed", "0.9"); }},
        {"GET_RCS_DATA", [](Call& c) { c.id = "A2.K_PP"; }, rds_wire_GET_RCS_DATA,
         [](Session& s) {
           Session::RcsParameter p;
           return s.get_rcs_data("A2.K_PP", p);
         }},
        {"GET_FORWARD_KINEMATIC", [=](Call& c) { c.joints = q; }, rds_wire_GET_FORWARD_KINEMATIC,
         [=](Session& s) {
           Iso3 T;
           int st = 0, turn = 0;
           return s.forward_kinematic(q, T, st, turn);
         }},
        {"GET_INVERSE_KINEMATIC", [=](Call& c) { c.target = pose, c.joints = q; },
         rds_wire_GET_INVERSE_KINEMATIC,
         [=](Session& s) {
           VecX out;
           return s.inverse_kinematic(pose, q, out);
         }},
        {"SELECT_DYNAMICS", [](Call& c) { c.selection = 1; }, rds_wire_SELECT_DYNAMICS,
         [](Session& s) { return s.select_dynamics(DynamicsBackend::Reference); }},
        {"SELECT_WORK_FRAMES", nullptr, rds_wire_SELECT_WORK_FRAMES,
         [](Session& s) { return s.select_work_frames(Iso3::Identity(), Iso3::Identity()); }},
        {"SET_PAYLOAD_PARAMETER", [](Call& c) { c.payload.mass = 2; }, rds_wire_SET_PAYLOAD_PARAMETER,
         [](Session& s) {
           Payload p;
           p.mass = 2;
           return s.set_payload(p);
         }},
        {"SET_TCP_WRENCH", [](Call& c) { c.wrench = Vec6::Constant(1); }, rds_wire_SET_TCP_WRENCH,
         [](Session& s) { return s.set_tcp_wrench(Vec6::Constant(1)); }},
        {"RESET", nullptr, rds_wire_RESET, [](Session& s) { return s.reset(); }},
    };
  }

  RobotModelPtr m;
  std::unique_ptr<Session> local;
  std::unique_ptr<client::RemoteSession> remote;
};

TEST_F(ServicesTest, BeforeAnInitialPositionEveryServiceAnswersAsInProcess) {
  const VecX q = deg({10, 50, -135, 15, 40, -15});
  same(every_service(q, tcp_in_world(*m, q)), "before SET_INITIAL_POSITION");
}

TEST_F(ServicesTest, AProgramWithBadArgumentsOfEveryKindAnswersAsInProcess) {
  const VecX q0 = deg({10, 50, -135, 15, 40, -15});
  VecX q_nan = q0;
  q_nan[1] = kNan;
  Iso3 far = tcp_in_world(*m, q0);
  far.translation().x() += 5;
  std::vector<Row> rows = {
      {"SET_INITIAL_POSITION", [&](Call& c) { c.joints = q0; }, rds_wire_SET_INITIAL_POSITION,
       [&](Session& s) { return s.set_initial_position(q0); }},
      {"SET_INITIAL_POSITION nan", [&](Call& c) { c.joints = q_nan; }, rds_wire_SET_INITIAL_POSITION,
       [&](Session& s) { return s.set_initial_position(q_nan); }},
      {"SELECT_MOTION_TYPE 42", [](Call& c) { c.selection = 42; }, rds_wire_SELECT_MOTION_TYPE,
       [](Session& s) { return s.select_motion_type(static_cast<MotionType>(42)); }},
      {"SET_CARTESIAN_POSITION_SPEED inf", [](Call& c) { c.value = kInf; },
       rds_wire_SET_CARTESIAN_POSITION_SPEED,
       [](Session& s) { return s.set_cartesian_position_speed(kInf); }},
      {"SET_JOINT_SPEEDS 5 of 6", [](Call& c) { c.joints = VecX::Constant(5, 0.5); },
       rds_wire_SET_JOINT_SPEEDS, [](Session& s) { return s.set_joint_speeds(VecX::Constant(5, 0.5)); }},
      {"MODIFY_RCS_DATA nan", [](Call& c) { c.id = "A1.K_PP", c.contents = "nan"; }, rds_wire_MODIFY_RCS_DATA,
       [](Session& s) { return s.modify_rcs_data("A1.K_PP", "nan"); }},
      {"GET_RCS_DATA unknown", [](Call& c) { c.id = "A7.K_PP"; }, rds_wire_GET_RCS_DATA,
       [](Session& s) {
         Session::RcsParameter p;
         return s.get_rcs_data("A7.K_PP", p);
       }},
      {"SELECT_DYNAMICS 7", [](Call& c) { c.selection = 7; }, rds_wire_SELECT_DYNAMICS,
       [](Session& s) { return s.select_dynamics(static_cast<DynamicsBackend>(7)); }},
      {"SET_TCP_WRENCH inf", [](Call& c) { c.wrench = Vec6::Constant(kInf); }, rds_wire_SET_TCP_WRENCH,
       [](Session& s) { return s.set_tcp_wrench(Vec6::Constant(kInf)); }},
      {"SET_NEXT_TARGET far",
       [&](Call& c) {
         c.target_id = 4, c.target = Target{{}, far, {}, {}};
       },
       rds_wire_SET_NEXT_TARGET,
       [&](Session& s) {
         return s.set_next_target(4, Target{{}, far, {}, {}});
       }},
      {"SET_PAYLOAD nan", [](Call& c) { c.payload.mass = kNan; }, rds_wire_SET_PAYLOAD_PARAMETER,
       [](Session& s) {
         Payload p;
         p.mass = kNan;
         return s.set_payload(p);
       }},
  };
  same(rows, "with bad arguments");
  // ... and the session drives on: every service once more, then the motion to its end.
  same(every_service(deg({0, 40, -120, 0, 30, 0}), tcp_in_world(*m, q0)), "after the bad arguments");
}

// Modal settings, then RRS targets: a wrongly mapped setting would move the arm differently.
TEST_F(ServicesTest, ModalSettingsThenTargetsMoveTheArmAsInProcess) {
  const VecX q0 = deg({10, 50, -135, 15, 40, -15});
  Iso3 corner = tcp_in_world(*m, q0);
  corner.translation() += Vec3(0, 0.15, 0);
  Iso3 back = corner;
  back.translation() += Vec3(-0.1, 0, 0.1);
  const std::vector<Row> rows = {
      {"SET_INITIAL_POSITION", [&](Call& c) { c.joints = q0; }, rds_wire_SET_INITIAL_POSITION,
       [&](Session& s) { return s.set_initial_position(q0); }},
      {"SELECT_MOTION_TYPE LIN", [](Call& c) { c.selection = 1; }, rds_wire_SELECT_MOTION_TYPE,
       [](Session& s) { return s.select_motion_type(MotionType::Lin); }},
      {"SELECT_PLANNER ramp", [](Call& c) { c.selection = 0; }, rds_wire_SELECT_PLANNER,
       [](Session& s) { return s.select_planner(ProfileKind::Ramp); }},
      {"SET_CARTESIAN_POSITION_SPEED", [](Call& c) { c.value = 0.17; }, rds_wire_SET_CARTESIAN_POSITION_SPEED,
       [](Session& s) { return s.set_cartesian_position_speed(0.17); }},
      {"SET_CARTESIAN_POSITION_ACCELERATION", [](Call& c) { c.value = 1.3; },
       rds_wire_SET_CARTESIAN_POSITION_ACCELERATION,
       [](Session& s) { return s.set_cartesian_position_acceleration(1.3); }},
      {"SET_OVERRIDE_SPEED", [](Call& c) { c.value = 0.7; }, rds_wire_SET_OVERRIDE_SPEED,
       [](Session& s) { return s.set_override_speed(0.7); }},
      {"SELECT_FLYBY_MODE", [](Call& c) { c.selection = 1; }, rds_wire_SELECT_FLYBY_MODE,
       [](Session& s) { return s.select_flyby_mode(true); }},
      {"SET_FLYBY_CRITERIA_PARAMETER", [](Call& c) { c.criterion = 1, c.value = 0.03; },
       rds_wire_SET_FLYBY_CRITERIA_PARAMETER,
       [](Session& s) { return s.set_flyby_criteria_parameter(FlybyCriterion::Distance, 0.03); }},
      {"SELECT_FLYBY_CRITERIA", [](Call& c) { c.selection = 1; }, rds_wire_SELECT_FLYBY_CRITERIA,
       [](Session& s) { return s.select_flyby_criteria(FlybyCriterion::Distance); }},
      {"SET_NEXT_TARGET 1",
       [&](Call& c) {
         c.target_id = 1, c.target = Target{{}, corner, {}, {}};
       },
       rds_wire_SET_NEXT_TARGET,
       [&](Session& s) {
         return s.set_next_target(1, Target{{}, corner, {}, {}});
       }},
      {"SET_NEXT_TARGET 2",
       [&](Call& c) {
         c.target_id = 2, c.target = Target{{}, back, {}, {}};
       },
       rds_wire_SET_NEXT_TARGET,
       [&](Session& s) {
         return s.set_next_target(2, Target{{}, back, {}, {}});
       }},
      {"FINISH_PROGRAM", nullptr, rds_wire_FINISH_PROGRAM, [](Session& s) { return s.finish_program(); }},
  };
  same(rows, "modal settings");
  StepOutput want;
  int steps = 0;
  for (RrsStatus st = RrsStatus::Ok; st == RrsStatus::Ok && steps < 2000; ++steps) {
    st = local->get_next_step(want);
    const Reply got = remote->get_next_step();
    ASSERT_EQ(got.status, st) << steps << ": " << got.text;
    ASSERT_EQ(got.step.q_cmd, want.q_cmd) << steps;
    ASSERT_EQ(got.step.q_act, want.q_act) << steps;
    ASSERT_EQ(got.step.target_id, want.target_id) << steps;
  }
  EXPECT_GT(steps, 50);
  EXPECT_EQ(want.target_id, 2);
}

TEST_F(ServicesTest, AfterTerminateEveryServiceIsAWrongStateButTheSessionIsGone) {
  const VecX q = deg({10, 50, -135, 15, 40, -15});
  const Reply t = remote->terminate();
  EXPECT_EQ(t.status, RrsStatus::Ok);
  // The server has closed the session: its handle is unknown now, whatever the service.
  for (const Row& row : every_service(q, tcp_in_world(*m, q))) {
    Call c;
    c.service = row.service;
    if (row.args) row.args(c);
    const Reply r = remote->call(c);
    EXPECT_EQ(r.status, RrsStatus::UnknownSession) << row.name;
    EXPECT_NE(r.text.find("no session"), std::string::npos) << r.text;
  }
}

TEST_F(ServicesTest, EveryOptionOfInitializeReachesTheSession) {
  // Options off every default: each RCS data item of the remote session reads as in process (lookahead_depth
  // was once lost on the wire, and the server's default 3 ran instead).
  SessionOptions o;
  o.dynamics = DynamicsBackend::Reference;
  o.planner.ipo_cycle = 0.008;
  o.planner.override_speed = 0.5;
  o.planner.lookahead_depth = 0;
  o.planner.max_motion_cycles = 1234;
  o.planner.max_queued_cycles = 5678;
  o.substep_max = 4e-4;
  o.velocity_feedforward = false;
  auto opened = Session::initialize(m, o);
  ASSERT_TRUE(opened.ok()) << opened.error();
  client::Client::Open open = model("puma560");
  open.options = o;
  auto [r, there] = client_->open(server_->id(), open);
  ASSERT_EQ(r.status, RrsStatus::Ok) << r.text;
  for (const std::string& id : opened.value()->rcs_parameter_ids()) {
    Session::RcsParameter want;
    ASSERT_EQ(opened.value()->get_rcs_data(id, want), RrsStatus::Ok) << id;
    const Reply got = there->get_rcs_data(id);
    ASSERT_EQ(got.status, RrsStatus::Ok) << id << ": " << got.text;
    EXPECT_EQ(got.parameter.contents, want.contents) << id;
  }
  open.options.planner.lookahead_depth = 6;  // past the range: refused by name, as in process
  const Reply refused = client_->open(server_->id(), open).first;
  EXPECT_EQ(refused.status, RrsStatus::InvalidArgument);
  EXPECT_NE(refused.text.find("lookahead_depth"), std::string::npos) << refused.text;
}

TEST_F(ServicesTest, ResultsCrossTheWireUnchanged) {
  const VecX q = deg({10, 50, -135, 15, 40, -15});
  Iso3 X;
  int status = 0, turn = 0;
  ASSERT_EQ(local->forward_kinematic(q, X, status, turn), RrsStatus::Ok);
  const Reply fk = remote->forward_kinematic(q);
  ASSERT_EQ(fk.status, RrsStatus::Ok);
  EXPECT_TRUE(fk.pose.matrix() == X.matrix());
  EXPECT_EQ(fk.status_bits, status);
  EXPECT_EQ(fk.turn_bits, turn);
  VecX q_ik;
  ASSERT_EQ(local->inverse_kinematic({{}, X, status, turn}, q, q_ik), RrsStatus::Ok);
  const Reply ik = remote->inverse_kinematic({{}, X, status, turn}, q);
  ASSERT_EQ(ik.status, RrsStatus::Ok);
  EXPECT_EQ(ik.joints, q_ik);
  // RRS's first/next walk of GET_RCS_DATA gives the ids in rcs_parameter_ids() order.
  const std::vector<std::string> ids = local->rcs_parameter_ids();
  Reply p = remote->get_rcs_data("", 1);
  for (const std::string& id : ids) {
    ASSERT_EQ(p.status, RrsStatus::Ok) << id << ": " << p.text;
    EXPECT_EQ(p.parameter.id, id);
    Session::RcsParameter want;
    ASSERT_EQ(local->get_rcs_data(id, want), RrsStatus::Ok);
    EXPECT_EQ(p.parameter.contents, want.contents) << id;
    EXPECT_EQ(p.parameter.writable, want.writable) << id;
    p = remote->get_rcs_data(id, 2);
  }
  EXPECT_EQ(p.status, RrsStatus::InvalidArgument);  // after the last one
  const Reply stamp = remote->robot_stamp();
  EXPECT_EQ(stamp.stamp.software, local->robot_stamp().software);
  EXPECT_EQ(stamp.stamp.manipulator, local->robot_stamp().manipulator);
}

}  // namespace
}  // namespace rds
