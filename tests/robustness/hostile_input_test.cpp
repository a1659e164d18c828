// Values that pass a type check but no robot can have, and requests whose work has no bound: each is refused
// up front with the field (JSON pointer) or the service and the limit that applies, by the same checks on
// every path — the model loader, INITIALIZE on machine data built in code, the program loader, the session's
// services — and never turned into a silent 0-s motion, a hang, a non-finite number or an allocation without
// bound (issue #11).
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sim/core/input_text.hpp"
#include "sim/model/json_reader.hpp"
#include "sim/model/load_model.hpp"
#include "sim/model/validate_model.hpp"
#include "sim/rcs/interpolator.hpp"
#include "sim/rcs/program_json.hpp"
#include "sim/rcs/validate_motion.hpp"
#include "tests/session/session_fixture.hpp"

namespace rds {
namespace {

using test::deg;

nlohmann::json read_json(const std::string& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

std::string load_error(const nlohmann::json& j) {
  const auto m = load_model_json(j.dump(), "m.json");
  return m.ok() ? std::string("(loaded)") : m.error();
}

// ---- text: numbers, messages, files ----

TEST(InputText, DecimalsOnly) {
  EXPECT_EQ(parse_decimal("1.5"), 1.5);
  EXPECT_EQ(parse_decimal(" -2e3 "), -2000.0);
  EXPECT_EQ(parse_decimal(".5"), 0.5);
  EXPECT_EQ(parse_decimal("5e-324"), 5e-324);  // a denormal is a number; range checks judge it
  for (const char* bad : {"nan", "inf", "-inf", "0x1p3", "1e999", "", " ", "1,2", "1e", "--1", "1.5x", "e5"})
    EXPECT_FALSE(parse_decimal(bad)) << bad;
}

TEST(InputText, OneLineEscapesAndCuts) {
  EXPECT_EQ(one_line("a\nerror: forged\r\t\x1b[31m"), "a\\nerror: forged\\r\\t\\x1b[31m");
  const std::string cut = one_line(std::string(5000, 'x'), 100);
  EXPECT_EQ(cut.size(), 100u + std::string("…").size());
  EXPECT_EQ(one_line("äää", 3), "ä…");  // never inside a UTF-8 character
}

TEST(InputText, OneLineIsValidUtf8WhateverTheBytes) {
  // A byte that is not part of a UTF-8 character: a stray continuation, a cut sequence, an overlong form
  // ("/" as C0 AF), a surrogate (ED A0 80), beyond U+10FFFF (F4 90 80 80), a lead byte never used (FF).
  EXPECT_EQ(one_line("a\x80"
                     "b"),
            "a\\x80b");
  EXPECT_EQ(one_line("fu\xc2"), "fu\\xc2");
  EXPECT_EQ(one_line("\xc0\xaf"), "\\xc0\\xaf");
  EXPECT_EQ(one_line("\xed\xa0\x80"), "\\xed\\xa0\\x80");
  EXPECT_EQ(one_line("\xf4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80");
  EXPECT_EQ(one_line("\xff"), "\\xff");
  // C1 controls (NEL breaks a line for some readers) and the Unicode line and paragraph separators.
  EXPECT_EQ(one_line("a\u0085b\u2028c\u2029d\x7f"), "a\\u0085b\\u2028c\\u2029d\\x7f");
  // What is one line of UTF-8 stays as it is: 2-, 3- and 4-byte characters.
  const std::string fine = "Prüfung – Zelle 3 ✓ 𝜔_n";
  EXPECT_EQ(one_line(fine), fine);
  EXPECT_TRUE(one_line_text(fine));
  const std::vector<std::string> bad = {"a\nb",         "tab\t",   "fu\xc2",  "\xc0\xaf",
                                        "\xed\xa0\x80", "x\u0085", "x\u2028", std::string("nul\0", 4)};
  for (const std::string& b : bad) EXPECT_FALSE(one_line_text(b)) << one_line(b);
  // Escaped, every one of these is one line of UTF-8.
  for (int b = 0; b < 256; ++b) {
    const std::string one(1, static_cast<char>(b)), escaped = one_line(one);
    EXPECT_TRUE(one_line_text(escaped)) << b;
  }
}

TEST(InputText, FilesAreReadWithinTheirBudget) {
  EXPECT_EQ(read_text_file("/tmp", 100, "model file").error(), "/tmp: is a directory, not a model file");
  const auto start = std::chrono::steady_clock::now();
  const auto zero = read_text_file("/dev/zero", size_t{1} << 20, "model file");
  EXPECT_EQ(zero.error(), "/dev/zero: larger than the 1 MiB a model file may have");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

// ---- JSON ----

TEST(JsonText, DuplicateKeysDeepNestingAndOverflowAreLocated) {
  auto error_of = [](const std::string& text) {
    try {
      parse_json_text(text, "f.json");
    } catch (const JsonError& e) {
      return located_message("f.json", e);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("(parsed)");
  };
  EXPECT_EQ(error_of(R"({"a": {"mass_kg": -3, "mass_kg": 5}})"),
            "f.json: /a/mass_kg: duplicate key: given twice in the same object");
  EXPECT_EQ(error_of(R"({"a": [1, {"b": 1, "b": 2}]})"),
            "f.json: /a/1/b: duplicate key: given twice in the same object");
  EXPECT_EQ(error_of(std::string(100000, '[')).rfind("f.json: /0/0/0", 0), 0u);
  EXPECT_NE(error_of(std::string(100000, '[')).find("nested deeper than 64 levels"), std::string::npos);
  EXPECT_EQ(
      error_of("{\n \"x\": 1e999}"),
      "f.json: line 2, column 7: invalid JSON: number overflow parsing '1e999' (numbers must be finite)");
  // A key with a newline cannot forge a second line.
  const std::string forged = error_of("{\"a\\nerror: forged\": 1, \"a\\nerror: forged\": 2}");
  EXPECT_EQ(forged.find('\n'), std::string::npos) << forged;
}

// ---- machine data ----

TEST(MachineData, PhysicalQuantitiesAreBounded) {
  const nlohmann::json puma = read_json(test::model_path("puma560.json"));
  struct Case {
    nlohmann::json::json_pointer at;
    nlohmann::json value;
    std::string expected;
  };
  const Case cases[] = {
      {"/joints/1/link/mass_kg"_json_pointer, 1e300,
       "m.json: /joints/1/link/mass_kg: must be in [0.001, 100000] kg, got 1e+300"},
      {"/joints/1/link/mass_kg"_json_pointer, 5e-324,
       "m.json: /joints/1/link/mass_kg: must be in [0.001, 100000] kg"},
      {"/joints/2/dh/a_m"_json_pointer, 1e300,
       "m.json: /joints/2/dh/a_m: must be in [-100, 100] m, got 1e+300"},
      {"/kinematics/tool/xyz_m/0"_json_pointer, 1e300,
       "m.json: /kinematics/tool/xyz_m: must be at most 100 m long, got 1e+300"},
      {"/joints/0/drive/current_time_constant_s"_json_pointer, 1e-300,
       "m.json: /joints/0/drive/current_time_constant_s: must be in [1e-06, 1] s, got 1e-300"},
      {"/joints/0/limits/velocity_deg_s"_json_pointer, 1e-300,
       "m.json: /joints/0/limits/velocity_deg_s: must be in [0.0001, 100000] deg/s, got 1e-300"},
      {"/joints/0/drive/gear_ratio"_json_pointer, 1e300,
       "m.json: /joints/0/drive/gear_ratio: its magnitude must be in"},
      {"/gravity_mps2/2"_json_pointer, -1e10, "m.json: /gravity_mps2: must be at most 100 m/s² long"},
      {"/joints/1/link/inertia_kgm2/xx"_json_pointer, 1e300,
       "m.json: /joints/1/link/inertia_kgm2: every entry must be finite"},
  };
  for (const Case& c : cases) {
    nlohmann::json j = puma;
    j[c.at] = c.value;
    EXPECT_EQ(load_error(j).rfind(c.expected, 0), 0u) << load_error(j);
  }
}

TEST(MachineData, InitializeRunsTheChecksOfModelCheck) {
  const RobotModelPtr puma = test::load("puma560.json");
  ASSERT_TRUE(puma);
  RobotModel heavy = *puma;  // machine data built in code, never through the loader
  heavy.links[1].mass = 1e300;
  heavy.source_file = "";
  auto s = Session::initialize(std::make_shared<const RobotModel>(heavy), {});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(
      s.error().rfind("INITIALIZE: machine data: /joints/1/link/mass_kg: must be in [0.001, 100000] kg", 0),
      0u)
      << s.error();
  // The control design is part of both: an s_p beyond K_I is located at the axis's control data.
  RobotModel bad_design = *puma;
  bad_design.control[0] = AxisControl{0.5, 5.0, 1e4, false, 0, 0, 0};
  const auto refused = check_machine_data(bad_design);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().find("/joints/0/control: axis A1: s_p must lie in (0, K_I)"), std::string::npos)
      << refused.error();
  EXPECT_TRUE(check_machine_data(*puma).ok());
}

// ---- programs and the planner's budgets ----

class Budgets : public test::RcsTest {
 protected:
  std::string program_error(const nlohmann::json& j) {
    const auto p = parse_program(j.dump(), "p.json", *m);
    return p.ok() ? std::string("(parsed)") : p.error();
  }
  nlohmann::json base() const {
    return nlohmann::json::parse(
        R"({"format": "rds-program/1", "start": {"joints_deg": [10, 50, -135, 15, 40, -15]},
      "motions": [{"type": "PTP", "joints_deg": [0, 45, -120, 0, 30, 0]}]})");
  }
};

TEST_F(Budgets, IntegersAreRangeCheckedExactly) {
  nlohmann::json j = base();
  j["motions"][0] = nlohmann::json::parse(
      R"({"type": "PTP", "pose": {"xyz_m": [0.6, 0, 0.4], "abc_deg": [0, 90, 0], "status": 4294967303}})");
  EXPECT_EQ(program_error(j), "p.json: /motions/0/pose/status: must be an integer in 0..7, got 4294967303");
  j["motions"][0]["pose"]["status"] = 2.0;
  EXPECT_EQ(program_error(j), "p.json: /motions/0/pose/status: expected an integer in 0..7, got 2.0");
  EXPECT_EQ(max_turn(6), 63);
  EXPECT_EQ(max_turn(31), 0x7fffffff);
  EXPECT_EQ(max_turn(64), 0x7fffffff);
}

TEST_F(Budgets, SpeedsTooSmallToBeMeantAreRefused) {
  nlohmann::json j = base();
  j["defaults"] = {{"vel_ori_deg", 1e-308}};
  EXPECT_EQ(program_error(j), "p.json: /defaults/vel_ori_deg: must be in [0.01, 3600] °/s (got 1e-308)");
  j = base();
  j["settings"] = {{"override_pct", 1e-4}};
  EXPECT_EQ(program_error(j), "p.json: /settings/override_pct: must be in [1, 100] % (got 0.0001)");
}

TEST_F(Budgets, AMotionOverItsBudgetIsRefusedBeforeItsSamples) {
  // A one-hour WAIT at a 0.1 ms IPO cycle would be 36 million samples: error 210 names the budget.
  nlohmann::json j = base();
  j["settings"] = {{"ipo_cycle_s", 1e-4}};
  j["motions"].push_back({{"type", "WAIT"}, {"s", 3600}});
  const auto p = parse_program(j.dump(), "p.json", *m);
  ASSERT_TRUE(p.ok()) << p.error();
  const auto start = std::chrono::steady_clock::now();
  const PlanResult r = plan_program(m, *p);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  EXPECT_FALSE(r.ok);
  ASSERT_FALSE(r.messages.empty());
  EXPECT_EQ(r.messages.back().code, RcsCode::BudgetExceeded);
  EXPECT_EQ(r.messages.back().motion, 2);
  EXPECT_NE(r.messages.back().text.find("over the budget of 300000 (max_motion_cycles"), std::string::npos)
      << r.messages.back().text;
  // Raised in the program, it plans (at the default 12 ms: 300 000 cycles, exactly the default budget).
  j["settings"] = nlohmann::json::object();
  const auto fits = parse_program(j.dump(), "p.json", *m);
  const PlanResult ok = plan_program(m, *fits);
  EXPECT_TRUE(ok.ok);
  EXPECT_NEAR(ok.duration(), ok.timing[0].end_s + 3600, 0.012);
}

TEST_F(Budgets, TheQueueAheadOfTheRobotIsBounded) {
  PlannerSettings s;
  s.max_motion_cycles = 1000;
  s.max_queued_cycles = 1500;
  Interpolator ip(m, s, q0);
  MotionSpec wait;
  wait.type = MotionType::Wait;
  wait.wait_s = 10;  // 834 cycles
  EXPECT_TRUE(ip.add(wait));
  EXPECT_FALSE(ip.add(wait));  // 834 + 834 > 1500
  EXPECT_EQ(ip.messages().back().code, RcsCode::BudgetExceeded);
  IpoSample out;
  while (ip.next(out) == IpoStatus::Ok) {
  }
  EXPECT_TRUE(ip.add(wait));  // once the robot has moved on
}

TEST_F(Budgets, AnUnreachableLineIsRefusedAtOnce) {
  const auto start = std::chrono::steady_clock::now();
  const auto p = PlannedMotion::plan(*m, ik, lin(shifted(Vec3(1e3, 0, 0))), 1, q0, {}, messages);
  EXPECT_FALSE(p);
  EXPECT_EQ(messages.back().code, RcsCode::TargetOutOfReach);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(500));
  MotionSpec far = lin(shifted(Vec3(1e7, 0, 0)));
  EXPECT_EQ(validate_motion(*m, far)->text(),
            "pose/xyz_m: must lie within 10000 m of the world origin (got 1e+07 m)");
}

// ---- the session's services ----

class HostileRequests : public test::SessionTest {};

TEST_F(HostileRequests, ServiceArgumentsHaveTheProgramsBounds) {
  auto s = open("ode");
  ASSERT_TRUE(s);
  ASSERT_EQ(s->set_initial_position(q0), RrsStatus::Ok);
  EXPECT_EQ(s->modify_rcs_data("ipo_cycle_s", "0x1p-6"), RrsStatus::InvalidArgument);
  EXPECT_NE(s->get_message()->text.find("needs a decimal number, got \"0x1p-6\""), std::string::npos);
  EXPECT_EQ(s->modify_rcs_data("substep_s", "1e-12"), RrsStatus::InvalidArgument);
  EXPECT_NE(s->get_message()->text.find("the substep must be in [1e-05, 0.1] s"), std::string::npos);
  EXPECT_EQ(s->modify_rcs_data("max_motion_cycles", "1.5"), RrsStatus::InvalidArgument);
  s->get_message();
  EXPECT_EQ(s->modify_rcs_data("max_motion_cycles", "10"), RrsStatus::Ok);
  Session::RcsParameter p;
  ASSERT_EQ(s->get_rcs_data("max_motion_cycles", p), RrsStatus::Ok);
  EXPECT_EQ(p.contents, "10");
  // Now a 1 s PTP (84 cycles) is over the session's budget: refused with 210 before it is sampled.
  EXPECT_EQ(s->set_next_target(ptp(deg({-20, 40, -120, 30, 20, 10}))), RrsStatus::MotionRefused);
  EXPECT_EQ(s->get_message()->code, RcsCode::BudgetExceeded);
  EXPECT_EQ(s->set_override_speed(1e-6), RrsStatus::InvalidArgument);
  EXPECT_EQ(s->set_cartesian_orientation_speed(1e-308), RrsStatus::InvalidArgument);
  Vec6 w = Vec6::Zero();
  w[0] = 1e300;
  EXPECT_EQ(s->set_tcp_wrench(w), RrsStatus::InvalidArgument);
  Payload tiny;
  tiny.mass = 5e-324;
  EXPECT_EQ(s->set_payload(tiny), RrsStatus::InvalidArgument);
  Iso3 far_tool = m->tool;
  far_tool.translation().x() = 1e300;
  EXPECT_EQ(s->select_work_frames(m->base, far_tool), RrsStatus::InvalidArgument);
  while (s->get_message()) {
  }
  // None of it changed the session: it still runs a motion.
  ASSERT_EQ(s->modify_rcs_data("max_motion_cycles", "300000"), RrsStatus::Ok);
  ASSERT_EQ(s->set_next_target(ptp(deg({0, 45, -130, 10, 35, -10}))), RrsStatus::Ok);
  const auto outs = run(*s);
  EXPECT_EQ(s->message_count(), 0);
  EXPECT_TRUE(outs.back().q_act.allFinite());
}

TEST_F(HostileRequests, SubstepsPerCycleAreBounded) {
  SessionOptions o;
  o.planner.ipo_cycle = 1.0;
  o.substep_max = 1e-5;  // 100 000 substeps per GET_NEXT_STEP
  const auto s = Session::initialize(m, o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("would take more than 10000 substeps per cycle"), std::string::npos) << s.error();
}

}  // namespace
}  // namespace rds
