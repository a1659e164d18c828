// Programs in JSON: the shipped examples load into SI units; every kind of bad program gets
// "<file>: <json pointer>: <what>".
#include "sim/rcs/program_json.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sim/core/pose.hpp"
#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/kinematics/inverse_kinematics.hpp"
#include "tests/fixtures/build_paths.hpp"
#include "tests/fixtures/sample_robots.hpp"

namespace rds {
namespace {

nlohmann::json program() {
  return nlohmann::json::parse(R"({
    "format": "rds-program/1",
    "start": {"joints_deg": [10, 50, -135, 15, 40, -15]},
    "settings": {"ipo_cycle_s": 0.004, "override_pct": 50, "strict": true},
    "defaults": {"planner": "ramp", "vel_cp": 0.5, "vel_ori_deg": 90},
    "motions": [
      {"type": "PTP", "joints_deg": [0, 40, -120, 0, 30, 0], "vel_axis_pct": 40, "approx": {"ptp_pct": 80}},
      {"type": "LIN", "pose": {"xyz_m": [0.7, 0.1, 0.3], "abc_deg": [0, 60, 0]}, "approx": {"dis_m": 0.01},
       "planner": "smooth", "ori": "constant"},
      {"type": "CIRC", "via": {"xyz_m": [0.65, 0.15, 0.3]}, "pose": {"xyz_m": [0.6, 0.1, 0.3], "abc_deg": [0, 60, 0]}},
      {"type": "PTP", "pose": {"xyz_m": [0.6, 0.0, 0.4], "abc_deg": [0, 90, 0], "status": 2, "turn": 0}},
      {"type": "WAIT", "s": 0.5}
    ]})");
}

class ProgramJson : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(m); }
  // Parses `j` and expects an error whose text is exactly "bad.json: <pointer>: <what>".
  void expect_error(const nlohmann::json& j, const std::string& located) {
    const auto p = parse_program(j.dump(), "bad.json", *m);
    ASSERT_FALSE(p.ok()) << "program unexpectedly valid";
    EXPECT_EQ(p.error(), "bad.json: " + located);
  }
  const RobotModelPtr m = test::load("puma560.json");
};

TEST_F(ProgramJson, ReadsEveryFieldInSiUnits) {
  const auto p = parse_program(program().dump(), "ok.json", *m);
  ASSERT_TRUE(p.ok()) << p.error();
  EXPECT_NEAR(p->q_start[1], 50 * kDegToRad, 1e-15);
  EXPECT_DOUBLE_EQ(p->settings.ipo_cycle, 0.004);
  EXPECT_DOUBLE_EQ(p->settings.override_speed, 0.5);
  EXPECT_TRUE(p->settings.strict);
  ASSERT_EQ(p->motions.size(), 5u);
  const MotionSpec &ptp = p->motions[0], &lin = p->motions[1], &circ = p->motions[2];
  EXPECT_EQ(ptp.type, MotionType::Ptp);
  EXPECT_DOUBLE_EQ(ptp.speeds.vel_axis, 0.4);
  EXPECT_EQ(ptp.speeds.vel_axis_each.size(), 0);
  EXPECT_DOUBLE_EQ(*ptp.approx.ptp_fraction, 0.8);
  EXPECT_EQ(ptp.speeds.planner, ProfileKind::Ramp);    // from the defaults
  EXPECT_EQ(lin.speeds.planner, ProfileKind::Smooth);  // the motion's own
  EXPECT_EQ(lin.speeds.ori, OriMode::Constant);
  EXPECT_DOUBLE_EQ(lin.speeds.vel_cp, 0.5);
  EXPECT_NEAR(lin.speeds.vel_ori, 90 * kDegToRad, 1e-15);
  EXPECT_DOUBLE_EQ(*lin.approx.dis_m, 0.01);
  EXPECT_LT((circ.via.X_WT->translation() - Vec3(0.65, 0.15, 0.3)).norm(), 1e-15);
  EXPECT_EQ(*p->motions[3].target.status, 2);
  EXPECT_DOUBLE_EQ(p->motions[4].wait_s, 0.5);
  EXPECT_EQ(p->motions[4].id, 5);
}

TEST_F(ProgramJson, ShippedExamplesLoad) {
  for (const auto& f : std::filesystem::directory_iterator(rds::test::source_dir() + "/models/programs")) {
    const std::string name = f.path().filename().string();
    const RobotModelPtr model = test::load(name.rfind("kr16", 0) == 0 ? "kr16.json" : "puma560.json");
    const auto p = load_program(f.path().string(), *model);
    EXPECT_TRUE(p.ok()) << name << ": " << p.error();
  }
}

TEST_F(ProgramJson, AStartPoseWithStatusTurnAndLinsWithoutOrientation) {
  // The start as a TCP pose with Status/Turn resolves to the joints it came from; a LIN/CIRC pose without
  // abc_deg keeps the orientation of the target before (a PTP's joints: their TCP; a LIN's pose).
  const VecX q = (VecX(6) << 10, 50, -135, 15, 40, -15).finished() * kDegToRad;
  const Iso3 X = tcp_in_world(*m, q);
  const InverseKinematics ik(m);
  int turn = 0;
  for (int i = 0; i < 6; ++i) turn |= (q[i] < 0 ? 1 : 0) << i;
  const Vec3 p = X.translation(), abc = abc_deg_from_pose(X);
  auto j = program();
  j["start"] = {{"pose",
                 {{"xyz_m", {p.x(), p.y(), p.z()}},
                  {"abc_deg", {abc.x(), abc.y(), abc.z()}},
                  {"status", *ik.status_bits(q)},
                  {"turn", turn}}}};
  j["motions"][1]["pose"].erase("abc_deg");  // after the PTP to joints: that PTP's TCP orientation
  j["motions"][2]["pose"].erase("abc_deg");  // after the LIN: the LIN's (which the PTP's is)
  const auto prog = parse_program(j.dump(), "start.json", *m);
  ASSERT_TRUE(prog.ok()) << prog.error();
  EXPECT_LT((prog->q_start - q).cwiseAbs().maxCoeff(), 1e-9);
  const Mat3 R_ptp = tcp_in_world(*m, *prog->motions[0].target.q).linear();
  EXPECT_LT((prog->motions[1].target.X_WT->linear() - R_ptp).norm(), 1e-12);
  EXPECT_LT((prog->motions[2].target.X_WT->linear() - R_ptp).norm(), 1e-12);
  EXPECT_LT((prog->motions[1].target.X_WT->translation() - Vec3(0.7, 0.1, 0.3)).norm(), 1e-15);
  // Errors: a PTP pose still needs its orientation; an unreachable start says why; one start only.
  j = program();
  j["motions"][3]["pose"].erase("abc_deg");
  expect_error(j, "/motions/3/pose: missing required field \"abc_deg\"");
  j = program();
  j["start"] = {{"pose", {{"xyz_m", {3, 0, 0}}, {"abc_deg", {0, 0, 0}}}}};
  const auto far = parse_program(j.dump(), "bad.json", *m);
  ASSERT_FALSE(far.ok());
  EXPECT_EQ(far.error().rfind("bad.json: /start/pose: out of reach: ", 0), 0u) << far.error();
  j = program();
  j["start"]["pose_name"] = "home";
  expect_error(j, "/start: give exactly one of joints_deg, pose_name and pose");
}

TEST_F(ProgramJson, BadProgramsNameTheirPointer) {
  auto j = program();
  j["motions"][1]["approx"]["dis_m"] = -0.01;
  expect_error(j, "/motions/1/approx/dis_m: must be in [1e-06, 10] m (got -0.01)");
  j = program();
  j["motions"][1]["vel_cp"] = 1e9;
  expect_error(j, "/motions/1/vel_cp: must be in [0.0001, 10] m/s (got 1e+09)");
  j = program();
  j["motions"][0]["approx"] = {{"dis_m", 0.01}};
  expect_error(j, "/motions/0/approx: a PTP flies by with ptp_pct (C_PTP)");
  j = program();
  j["motions"][2]["type"] = "SPLINE";
  expect_error(j, "/motions/2/type: must be \"PTP\", \"LIN\", \"CIRC\" or \"WAIT\" (got \"SPLINE\")");
  j = program();
  j["motions"][2].erase("via");
  expect_error(j, "/motions/2: missing required field \"via\"");
  j = program();
  j["motions"][0]["joints_deg"] = {1, 2, 3};
  expect_error(j, "/motions/0/joints_deg: expected 6 numbers, got 3");
  j = program();
  j["motions"][1]["velcp"] = 0.2;  // a typo must not pass silently
  EXPECT_NE(parse_program(j.dump(), "bad.json", *m).error().find("bad.json: /motions/1/velcp: unknown field"),
            std::string::npos);
  j = program();
  j["motions"][0]["pose"] = {{"xyz_m", {0.6, 0, 0.4}}, {"abc_deg", {0, 90, 0}}};
  expect_error(j, "/motions/0: give exactly one of joints_deg and pose");
  j = program();
  j["motions"][3]["pose"]["status"] = 9;
  expect_error(j, "/motions/3/pose/status: must be an integer in 0..7, got 9");
  j = program();
  j["settings"]["override_pct"] = 0;
  expect_error(j, "/settings/override_pct: must be in [1, 100] % (got 0)");
  j = program();
  j["defaults"]["planner"] = "fast";
  expect_error(j, "/defaults/planner: must be \"smooth\" or \"ramp\"");
  j = program();
  j["start"]["joints_deg"][2] = 60;
  expect_error(j, "/start: A3 is outside its position limits");
  j = program();
  j["motions"] = nlohmann::json::array();
  expect_error(j, "/motions: a program needs at least one motion");
  j = program();
  j["motions"][0]["vel_axis_pct"] = {100, 50, 100, 100, 120, 100};
  expect_error(j, "/motions/0/vel_axis_pct/4: must be in [1, 100] % (got 120)");
  j["motions"][0]["vel_axis_pct"] = {100, 50};
  expect_error(j, "/motions/0/vel_axis_pct: expected 6 numbers, got 2");
  j = program();
  j["motions"][4]["s"] = -1;
  expect_error(j, "/motions/4/s: must be in [0, 3600] s (got -1)");
  const auto syntax = parse_program("{\"start\": ", "bad.json", *m);
  EXPECT_EQ(syntax.error().rfind("bad.json: ", 0), 0u) << syntax.error();
  EXPECT_EQ(load_program("/nonexistent.json", *m).error(),
            "/nonexistent.json: cannot open the program file: No such file or directory");
}

}  // namespace
}  // namespace rds
