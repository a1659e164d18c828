// The rds command line as a user runs it: a real process, JSON on stdout, "error: ..." and exit 2 on misuse.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_run.hpp"
#include "tests/fixtures/build_paths.hpp"

namespace {

const std::string kPuma = "--model models/puma560.json";
const std::string kQn = "--q 0,0.7853981633974483,3.141592653589793,0,0.7853981633974483,0";

TEST(Cli, ModelCheck) {
  const CliRun r = rds("model check models/puma560.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["ok"], true);
  EXPECT_EQ(j["joints"], 6);
  EXPECT_EQ(j["closed_form_ik"], true);
}

TEST(Cli, ModelCheckBadFileExits2WithPointer) {
  const std::string path = ::testing::TempDir() + "/bad_model_" + std::to_string(getpid()) + ".json";
  {
    std::ifstream in(rds::test::source_dir() + "/models/planar2.json");
    auto j = nlohmann::json::parse(in);
    j["joints"][1]["link"]["mass_kg"] = -3;
    std::ofstream(path) << j.dump();
  }
  const CliRun r = rds("model check " + path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "error: " + path + ": /joints/1/link/mass_kg: must be in [0.001, 100000] kg, got -3\n");
  EXPECT_TRUE(r.out.empty());
}

TEST(Cli, GravityTorquesAtQn) {
  const CliRun r = rds("id " + kPuma + " " + kQn + " --no-friction");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto tau = r.json()["tau"];
  const double published[] = {0, 31.6399, 6.0351, 0, 0.0283, 0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(tau[i].get<double>(), published[i], 5e-5);
}

TEST(Cli, ForwardKinematics) {
  const CliRun r = rds("fk " + kPuma + " --pose qz");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_NEAR(j["position"][0].get<double>(), 0.4521, 1e-12);
  EXPECT_NEAR(j["position"][1].get<double>(), -0.15005, 1e-12);
  EXPECT_NEAR(j["position"][2].get<double>(), 0.4318, 1e-12);
  ASSERT_EQ(j["T"].size(), 4u);
  EXPECT_EQ(j["T"][3], nlohmann::json({0.0, 0.0, 0.0, 1.0}));
  EXPECT_EQ(j["abc_deg"].size(), 3u);
}

TEST(Cli, InverseKinematicsAllSolutionsReachThePose) {
  const CliRun fk = rds("fk " + kPuma + " --q 0.3,0.9,-2.4,0.5,0.7,-0.4");
  ASSERT_EQ(fk.exit_code, 0) << fk.err;
  const auto p = fk.json()["position"], abc = fk.json()["abc_deg"];
  std::ostringstream args;
  args.precision(17);
  args << "ik " << kPuma << " --position " << p[0].get<double>() << "," << p[1].get<double>() << ","
       << p[2].get<double>() << " --abc-deg " << abc[0].get<double>() << "," << abc[1].get<double>() << ","
       << abc[2].get<double>() << " --seed 0.3,0.9,-2.4,0.5,0.7,-0.4 --all";
  const CliRun r = rds(args.str());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto sols = r.json()["solutions"];
  ASSERT_GE(sols.size(), 2u);
  const double seed[] = {0.3, 0.9, -2.4, 0.5, 0.7, -0.4};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(sols[0]["q"][i].get<double>(), seed[i], 1e-9);
  for (const auto& s : sols) {
    EXPECT_TRUE(s["status"].is_number_integer());
    EXPECT_TRUE(s["turn"].is_number_integer());
  }
}

TEST(Cli, InverseKinematicsOutOfReachExits1) {
  const CliRun r = rds("ik " + kPuma + " --position 3,0,0 --abc-deg 0,0,0");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.json()["solutions"].size(), 0u);
  EXPECT_NE(r.err.find("out of reach"), std::string::npos);
}

TEST(Cli, ForwardDynamicsInvertsInverseDynamics) {
  const std::string state = " --q 0.1,0.5,-1,0.2,0.3,0.4 --qd 0.5,-0.4,0.3,1,-1,2";
  const CliRun id = rds("id " + kPuma + state + " --qdd 1,2,3,-1,-2,-3");
  ASSERT_EQ(id.exit_code, 0) << id.err;
  const auto tau = id.json()["tau"];
  std::ostringstream t;
  t.precision(17);
  for (int i = 0; i < 6; ++i) t << (i ? "," : "") << tau[i].get<double>();
  const CliRun fd = rds("fd " + kPuma + state + " --tau " + t.str());
  ASSERT_EQ(fd.exit_code, 0) << fd.err;
  const double qdd[] = {1, 2, 3, -1, -2, -3};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(fd.json()["qdd"][i].get<double>(), qdd[i], 1e-8);
}

TEST(Cli, MassMatrixIncludesArmature) {
  const CliRun with = rds("mass " + kPuma + " --pose qn"),
               without = rds("mass " + kPuma + " --pose qn --no-armature");
  ASSERT_EQ(with.exit_code, 0) << with.err;
  ASSERT_EQ(without.exit_code, 0) << without.err;
  // dynamics.md §1.5: M_66 at qn is 0.1941 with the rotor, ~4e-5 without.
  EXPECT_NEAR(with.json()["M"][5][5].get<double>(), 0.1941, 1e-4);
  EXPECT_NEAR(without.json()["M"][5][5].get<double>(), 4e-5, 1e-6);
}

TEST(Cli, ToolWrenchAndGravityFlags) {
  const CliRun r = rds("id " + kPuma + " --pose qz --gravity 0,0,0 --no-friction --fext 0,0,10,0,0,0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // At qz the flange z axis is world z and axis 2 is −y: the tool pushing up with 10 N at 0.4521 m in front
  // of axis 2 needs τ2 = (ω2 × r)·F = ((−y) × 0.4521·x)·10·z = +4.521 N·m (τ = Jᵀ·w).
  EXPECT_NEAR(r.json()["tau"][1].get<double>(), 10 * 0.4521, 1e-9);
}

TEST(Cli, MisuseExits2WithOneLine) {
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"fk " + kPuma + " --q 1,2,3,4,5", "error: --q: expected 6 values, got 5\n"},
      {"fk " + kPuma + " --q 1,2,nan,4,5,6",
       "error: --q: \"nan\" is not a finite decimal number (expected comma-separated numbers)\n"},
      {"fk " + kPuma + " --q 1,2,x,4,5,6",
       "error: --q: \"x\" is not a finite decimal number (expected comma-separated numbers)\n"},
      {"fk --model nope.json --q 0",
       "error: nope.json: cannot open the model file: No such file or directory\n"},
      {"fk " + kPuma + " --pose nowhere",
       "error: --pose: model puma560 has no pose \"nowhere\" (it has: qn, qr, qs, qz)\n"},
      {"ik " + kPuma + " --position 1,2 --abc-deg 0,0,0", "error: --position: expected 3 values, got 2\n"},
      {"ik " + kPuma + " --position 0.5,0,0.5 --abc-deg 0,0,0 --status 9",
       "error: --status: must be 0..7 (3 bits), got 9\n"},
      {"fd " + kPuma + " --pose qn --tau 1,1,1,1,1,inf",
       "error: --tau: \"inf\" is not a finite decimal number (expected comma-separated numbers)\n"},
      {"id " + kPuma + " --pose qn --fext 1,2,3", "error: --fext: expected 6 values, got 3\n"},
  };
  for (const Case& c : cases) {
    const CliRun r = rds(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_EQ(r.err, c.message) << c.args;
  }
  const CliRun unknown = rds("frobnicate");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_EQ(unknown.err.rfind("error: ", 0), 0u);
  const CliRun missing = rds("fd " + kPuma + " --pose qn");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("--tau"), std::string::npos) << missing.err;
}

TEST(Cli, ForwardDynamicsOnOdeMatchesReference) {
  const std::string args =
      "fd " + kPuma + " --pose qn --qd 0.5,-0.5,0.5,0.6,-0.7,0.8 --tau 1,2,3,0.1,0.1,0.1";
  const CliRun ref = rds(args), ode = rds(args + " --backend ode");
  ASSERT_EQ(ref.exit_code, 0) << ref.err;
  ASSERT_EQ(ode.exit_code, 0) << ode.err;
  EXPECT_EQ(ode.json()["backend"], "ode");
  for (int i = 0; i < 6; ++i) {
    const double r = ref.json()["qdd"][i].get<double>(), o = ode.json()["qdd"][i].get<double>();
    EXPECT_NEAR(o, r, 1e-4 * (1 + std::fabs(r))) << i;
  }
  const CliRun bad = rds(args + " --backend bullet");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err.rfind("error: --backend: bullet not in {", 0), 0u) << bad.err;
}

TEST(Cli, SwingSummaryAndTrace) {
  const std::string csv = ::testing::TempDir() + "/swing_" + std::to_string(getpid()) + ".csv";
  const CliRun r =
      rds("swing --model models/planar2.json --q0 -1.2,0.8 --tau 5,-1 --duration 2 --backend ode"
          " --out " +
          csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["backend"], "ode");
  EXPECT_NEAR(j["duration_s"].get<double>(), 2.0, 1e-12);
  EXPECT_EQ(j["final"]["q"].size(), 2u);
  // With friction the drive's work and the losses balance the energy change up to the integration error.
  EXPECT_LT(std::fabs(j["energy"]["balance_residual_J"].get<double>()),
            1e-2 * std::fabs(j["energy"]["work_in_J"].get<double>()) + 1e-3);
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "t,q1,q2,qd1,qd2");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 2001);  // t = 0 and every 1 ms
  std::remove(csv.c_str());
  // The reference backend gives the same final state to ~1e-3 rad.
  const CliRun ref =
      rds("swing --model models/planar2.json --q0 -1.2,0.8 --tau 5,-1 --duration 2 --backend reference");
  ASSERT_EQ(ref.exit_code, 0) << ref.err;
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(ref.json()["final"]["q"][i].get<double>(), j["final"]["q"][i].get<double>(), 2e-3);
  const CliRun bad = rds("swing --model models/planar2.json --q0 0,0 --duration -1");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, "error: --duration: must be in [1e-6, 1e6] s\n");
}

TEST(Cli, DesignFromTheCommandLineAndFromModelGains) {
  const CliRun r = rds("design " + kPuma + " --axis 2 --nT 10 --sp 10");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto a = r.json()["axes"][0];
  EXPECT_EQ(a["axis"], 2);
  EXPECT_NEAR(a["zeta"].get<double>(), 0.5, 1e-15);
  EXPECT_NEAR(a["K_P"].get<double>(), 19 * 0.817e-3, 1e-15);  // (2·n_T − 1)·D
  EXPECT_NEAR(a["s_p"].get<double>(), 10, 1e-12);
  EXPECT_EQ(a["poles_position"].size(), 3u);
  EXPECT_EQ(a["poles_speed"][0].size(), 2u);
  // Gains in the model file win over its design choices, and are analysed, not redesigned.
  const std::string path = ::testing::TempDir() + "/gains_" + std::to_string(getpid()) + ".json";
  {
    std::ifstream in(rds::test::source_dir() + "/models/puma560.json");
    auto j = nlohmann::json::parse(in);
    j["joints"][1]["control"] = {
        {"n_T", 10},
        {"s_p_per_s", 10},
        {"gains", {{"K_PP_per_s", a["K_PP"]}, {"K_P_Nms_per_rad", a["K_P"]}, {"K_I_per_s", a["K_I"]}}}};
    std::ofstream(path) << j.dump();
  }
  const CliRun g = rds("design --model " + path + " --axis 2");
  ASSERT_EQ(g.exit_code, 0) << g.err;
  EXPECT_EQ(g.json()["axes"][0]["source"], "gains from the model file");
  EXPECT_NEAR(g.json()["axes"][0]["s_p"].get<double>(), 10, 1e-6);
  std::remove(path.c_str());
  const CliRun bad = rds("design " + kPuma + " --axis 1 --nT 10 --sp 1000");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err.rfind("error: axis A1: s_p must lie in (0, K_I) = (0, ", 0), 0u) << bad.err;
  const CliRun missing = rds("design --model models/planar2.json");  // planar2 carries no control data
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err, "error: axis J1: no n_T: give /joints/0/control/n_T in the model (or --nT)\n");
  const CliRun from_file = rds("design " + kPuma);  // the Puma file carries design choices for every axis
  ASSERT_EQ(from_file.exit_code, 0) << from_file.err;
  EXPECT_EQ(from_file.json()["axes"].size(), 6u);
  EXPECT_EQ(from_file.json()["axes"][5]["source"], "design (model file)");
}

TEST(Cli, PlanAProgram) {
  const std::string csv = ::testing::TempDir() + "/plan_" + std::to_string(getpid()) + ".csv";
  const CliRun r = rds("plan " + kPuma + " --program models/programs/puma_corner.json --out " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["ok"], true);
  ASSERT_EQ(j["motions"].size(), 7u);
  EXPECT_EQ(j["motions"][1]["type"], "LIN");
  EXPECT_EQ(j["motions"][1]["flyby"], true);
  EXPECT_EQ(j["motions"][5]["type"], "WAIT");
  EXPECT_NEAR(j["motions"][5]["end_s"].get<double>() - j["motions"][5]["start_s"].get<double>(), 0.204, 1e-9);
  for (const auto& axis : j["limit_use"]) {
    EXPECT_LE(axis["velocity"].get<double>(), 1 + 1e-6);
    EXPECT_LE(axis["acceleration"].get<double>(), 1 + 1e-6);
  }
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t,q_cmd1,q_cmd2,q_cmd3,q_cmd4,q_cmd5,q_cmd6,qd_cmd1,", 0), 0u) << header;
  EXPECT_NE(header.find(",qdd_cmd6,x,y,z,A,B,C,motion"), std::string::npos) << header;
  int rows = 0, motion_prev = -1;
  double t_prev = -1;
  while (std::getline(in, line)) {  // one row per IPO cycle, from t = 0; the motion column counts up
    const double t = std::stod(line.substr(0, line.find(',')));
    EXPECT_NEAR(t, t_prev < 0 ? 0.0 : t_prev + 0.012, 1e-9);
    const int motion = std::stoi(line.substr(line.rfind(',') + 1));
    EXPECT_TRUE(motion_prev < 0 ? motion == 0 : motion == motion_prev || motion == motion_prev + 1) << line;
    t_prev = t, motion_prev = motion;
    ++rows;
  }
  EXPECT_EQ(motion_prev, static_cast<int>(j["motions"].size()));
  EXPECT_EQ(rows, j["samples"].get<int>());
  EXPECT_NEAR(t_prev, j["duration_s"].get<double>(), 1e-12);
  std::remove(csv.c_str());
  // The ramp planner is faster on paper (no jerk limit); the smooth one is what the controller does.
  const CliRun ramp = rds("plan " + kPuma + " --program models/programs/puma_corner.json --planner ramp");
  ASSERT_EQ(ramp.exit_code, 0) << ramp.err;
  EXPECT_LT(ramp.json()["duration_s"].get<double>(), j["duration_s"].get<double>());
  const std::string svg = ::testing::TempDir() + "/plan_" + std::to_string(getpid()) + ".svg";
  const CliRun plot = rds("plan " + kPuma + " --program models/programs/puma_corner.json --svg " + svg);
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  const std::string text = slurp(svg);
  EXPECT_EQ(text.rfind("<svg ", 0), 0u);
  for (const char* panel :
       {"TCP path, top view", "TCP path speed", "joint velocity / its limit", "P2 (fly-by)"})
    EXPECT_NE(text.find(panel), std::string::npos) << panel;
  std::remove(svg.c_str());
  const CliRun slow = rds("plan " + kPuma + " --program models/programs/puma_corner.json --override 50");
  ASSERT_EQ(slow.exit_code, 0) << slow.err;
  EXPECT_GT(slow.json()["duration_s"].get<double>(), 1.9 * j["duration_s"].get<double>());
}

TEST(Cli, PlanBadAndRefusedPrograms) {
  const std::string path = ::testing::TempDir() + "/prog_" + std::to_string(getpid()) + ".json";
  auto write = [&](const std::string& text) { std::ofstream(path) << text; };
  write(R"({"start": {"joints_deg": [10, 50, -135, 15, 40, -15]},
            "motions": [{"type": "LIN", "pose": {"xyz_m": [0.7, 0, 0.3], "abc_deg": [0, 60, 0]},
                         "approx": {"dis_m": 0}}]})");
  const CliRun bad = rds("plan " + kPuma + " --program " + path);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, "error: " + path + ": /motions/0/approx/dis_m: must be in [1e-06, 10] m (got 0)\n");
  EXPECT_TRUE(bad.out.empty());
  write(R"({"start": {"joints_deg": [10, 50, -135, 15, 40, -15]},
            "motions": [{"type": "PTP", "joints_deg": [0, 30, 0, 0, 30, 0]},
                        {"type": "PTP", "joints_deg": [0, 30, 60, 0, 30, 0]}]})");
  const CliRun refused = rds("plan " + kPuma + " --program " + path);
  EXPECT_EQ(refused.exit_code, 1);  // a valid program the robot cannot run: the answer is in the JSON
  const auto j = refused.json();
  EXPECT_EQ(j["ok"], false);
  ASSERT_EQ(j["messages"].size(), 1u);
  EXPECT_EQ(j["messages"][0]["severity"], "error");
  EXPECT_EQ(j["messages"][0]["code"], 202);
  EXPECT_EQ(j["messages"][0]["motion"], 2);
  EXPECT_EQ(j["messages"][0]["text"].get<std::string>().rfind("motion 2 (PTP): target A3 = 60°", 0), 0u);
  EXPECT_EQ(j["motions"].size(), 1u);  // planned up to the refused motion
  EXPECT_EQ(rds("plan " + kPuma + " --program " + path + " --planner fast").exit_code, 2);
  std::remove(path.c_str());
}

TEST(Cli, SimulateAProgram) {
  const std::string stem = ::testing::TempDir() + "/sim_" + std::to_string(getpid());
  const std::string prog = " --program models/programs/puma_corner.json";
  const CliRun none = rds("simulate " + kPuma + prog + " --dynamics none --out " + stem + "_none.csv");
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_EQ(none.json()["max_tcp_deviation_m"].get<double>(), 0.0);  // kinematic only: actual = command
  const CliRun plan = rds("plan " + kPuma + prog);
  EXPECT_NEAR(none.json()["cycle_time_s"].get<double>(), plan.json()["duration_s"].get<double>(), 1e-9);
  const CliRun a = rds("simulate " + kPuma + prog + " --out " + stem + "_a.csv");
  const CliRun b = rds("simulate " + kPuma + prog + " --out " + stem + "_b.csv");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(slurp(stem + "_a.csv"), slurp(stem + "_b.csv"));  // deterministic, byte for byte
  const auto j = a.json();
  EXPECT_EQ(j["ok"], true);
  EXPECT_GT(j["max_tcp_deviation_m"].get<double>(), 1e-3);  // the simulated arm lags its command
  // ... less so from its path (the nearest point on it) than from where the command is at that instant.
  EXPECT_GT(j["max_path_deviation_m"].get<double>(), 0.0);
  EXPECT_LT(j["max_path_deviation_m"].get<double>(), j["max_tcp_deviation_m"].get<double>());
  EXPECT_EQ(j["max_following_error"].size(), 6u);
  // Without velocity feed-forward every axis trails by q̇/K_PP: a larger lag.
  const CliRun bare = rds("simulate " + kPuma + prog + " --no-velocity-feedforward");
  ASSERT_EQ(bare.exit_code, 0) << bare.err;
  EXPECT_GT(bare.json()["max_tcp_deviation_m"].get<double>(), 2 * j["max_tcp_deviation_m"].get<double>());
  EXPECT_EQ(rds("simulate " + kPuma + prog + " --substep 0").exit_code, 2);
  // Exact stops that wait for the axes take longer; the program's motion times are the same.
  const CliRun fine = rds("simulate " + kPuma + prog + " --point-accuracy fine");
  ASSERT_EQ(fine.exit_code, 0) << fine.err;
  EXPECT_GT(fine.json()["cycle_time_s"].get<double>(), j["cycle_time_s"].get<double>());
  EXPECT_EQ(rds("simulate " + kPuma + prog + " --point-accuracy exact").exit_code, 2);
  std::ifstream in(stem + "_a.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t,q_cmd1,", 0), 0u);
  EXPECT_NE(
      header.find(",tau_motor6,tcp_cmd_x,tcp_cmd_y,tcp_cmd_z,tcp_act_x,tcp_act_y,tcp_act_z,status,target_id"),
      std::string::npos);
  const CliRun both =
      rds("simulate " + kPuma + prog + " --planner both --out " + stem + ".csv --svg " + stem + ".svg");
  ASSERT_EQ(both.exit_code, 0) << both.err;
  const auto jb = both.json();
  EXPECT_EQ(jb["comparison_plot"], stem + ".svg");
  EXPECT_NE(slurp(stem + ".svg").find("smooth vs ramp planner"), std::string::npos);
  std::remove((stem + ".svg").c_str());
  for (const char* planner : {"_smooth.svg", "_ramp.svg"}) {  // the plots, one per planner
    const std::string svg = slurp(stem + planner);
    EXPECT_EQ(svg.rfind("<svg", 0), 0u) << planner;
    EXPECT_NE(svg.find("distance of the simulated TCP from the command path"), std::string::npos);
    std::remove((stem + planner).c_str());
  }
  EXPECT_EQ(jb["planner"], nlohmann::json({"smooth", "ramp"}));
  for (auto it = jb.begin(); it != jb.end(); ++it) {  // every summary field as [smooth, ramp]
    if (it.key() != "comparison_plot") {
      EXPECT_TRUE(it->is_array() && it->size() == 2) << it.key() << ": " << *it;
    }
  }
  EXPECT_EQ(jb["cycle_time_s"][0], j["cycle_time_s"]);  // the smooth column is the program's own run
  EXPECT_LT(jb["cycle_time_s"][1].get<double>(), jb["cycle_time_s"][0].get<double>());
  EXPECT_EQ(slurp(stem + "_smooth.csv"), slurp(stem + "_a.csv"));
  EXPECT_FALSE(slurp(stem + "_ramp.csv").empty());
  for (const char* s : {"_none.csv", "_a.csv", "_b.csv", "_smooth.csv", "_ramp.csv"})
    std::remove((stem + s).c_str());
  EXPECT_EQ(rds("simulate " + kPuma + prog + " --dynamics mujoco").exit_code, 2);
  EXPECT_EQ(rds("simulate " + kPuma + prog + " --payload-kg -1").exit_code, 2);
}

TEST(Cli, Demo) {
  const CliRun r = rds("demo " + kPuma + " --pose qn");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_NEAR(j["gravity_torques_Nm"][1].get<double>(), 31.6399, 5e-5);
  EXPECT_GE(j["ik"]["solutions"].size(), 1u);
  EXPECT_NEAR(j["fk_tcp_in_world"]["position"][0].get<double>(), 0.596303, 1e-6);
}

}  // namespace
