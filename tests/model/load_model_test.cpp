// Model loading: the shipped models load; every kind of bad input gets "<file>: <json pointer>: <what>".
#include "sim/model/load_model.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/fixtures/sample_robots.hpp"

namespace rds {
namespace {

nlohmann::json puma_json() {
  std::ifstream in(test::model_path("puma560.json"));
  return nlohmann::json::parse(in);
}

// Loads `j` and expects an error whose text contains every fragment.
void expect_error(const nlohmann::json& j, std::initializer_list<std::string> fragments) {
  const auto m = load_model_json(j.dump(), "bad.json");
  ASSERT_FALSE(m.ok()) << "model unexpectedly valid";
  for (const auto& f : fragments) EXPECT_NE(m.error().find(f), std::string::npos) << m.error();
  EXPECT_EQ(m.error().rfind("bad.json: ", 0), 0u) << m.error();
}

TEST(LoadModel, ShippedModelsLoad) {
  for (const char* file : {"puma560.json", "planar2.json", "kr16.json"}) {
    const auto m = load_model_file(test::model_path(file));
    EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.error());
  }
}

TEST(LoadModel, PumaValuesInSiUnits) {
  const RobotModelPtr m = test::load("puma560.json");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->nq, 6);
  EXPECT_EQ(m->joint_names[3], "A4");
  EXPECT_NEAR(m->dh[0].alpha, kPi / 2, 1e-15);
  EXPECT_DOUBLE_EQ(m->dh[2].d, 0.15005);
  EXPECT_NEAR(m->limits[1].q_max, 225 * kDegToRad, 1e-15);
  EXPECT_DOUBLE_EQ(m->links[1].mass, 17.4);
  EXPECT_DOUBLE_EQ(m->links[1].com.x(), -0.3638);
  EXPECT_DOUBLE_EQ(m->links[1].inertia(2, 2), 0.539);
  EXPECT_DOUBLE_EQ(m->drives[0].gear_ratio, -62.6111);
  // Link-side equivalents of the motor-side data (dynamics.md §1.5): G²·Jm = 0.7840, G²·B = 5.8018, |G|·Tc+
  // = 24.73.
  EXPECT_NEAR(m->drives[0].armature(), 0.7840, 5e-5);
  EXPECT_NEAR(m->drives[0].viscous_link(), 5.8018, 5e-5);
  EXPECT_NEAR(m->drives[0].abs_ratio() * m->drives[0].coulomb_positive, 24.7314, 5e-5);
  ASSERT_EQ(m->poses.count("qn"), 1u);
  EXPECT_NEAR(m->poses.at("qn")[4], kPi / 4, 1e-15);
  EXPECT_EQ(model_warnings(*m).size(), 1u);  // the waived link-3 triangle check is reported
}

TEST(LoadModel, MissingField) {
  auto j = puma_json();
  j["joints"][2]["link"].erase("mass_kg");
  expect_error(j, {"/joints/2/link: missing required field \"mass_kg\""});
}

TEST(LoadModel, WrongType) {
  auto j = puma_json();
  j["joints"][0]["drive"]["gear_ratio"] = "62";
  expect_error(j, {"/joints/0/drive/gear_ratio: expected a number, got a string"});
}

TEST(LoadModel, NonPositiveMass) {
  auto j = puma_json();
  j["joints"][1]["link"]["mass_kg"] = -1.0;
  expect_error(j, {"/joints/1/link/mass_kg: must be in [0.001, 100000] kg, got "});
  j["joints"][1]["link"]["mass_kg"] = 0;
  expect_error(j, {"/joints/1/link/mass_kg: must be in [0.001, 100000] kg, got "});
}

TEST(LoadModel, InertiaNotPositiveDefinite) {
  auto j = puma_json();
  j["joints"][1]["link"]["inertia_kgm2"]["xy"] = 1.0;  // |xy| > sqrt(xx·yy)
  expect_error(j, {"/joints/1/link/inertia_kgm2: inertia tensor is not positive definite"});
}

TEST(LoadModel, InertiaTriangleInequality) {
  auto j = puma_json();
  j["joints"][1]["link"]["inertia_kgm2"]["zz"] = 0.7;  // 0.13 + 0.524 < 0.7
  expect_error(j, {"/joints/1/link/inertia_kgm2: inertia tensor violates the triangle inequality"});
  // Without its waiver, the published Puma link 3 is refused too.
  j = puma_json();
  j["joints"][2]["link"].erase("triangle_inequality_waived");
  expect_error(j, {"/joints/2/link/inertia_kgm2", "triangle inequality"});
  j = puma_json();
  j["joints"][2]["link"]["triangle_inequality_waived"] = "";
  expect_error(j, {"/joints/2/link/triangle_inequality_waived: must give the reason"});
}

TEST(LoadModel, LimitsMinAboveMax) {
  auto j = puma_json();
  j["joints"][4]["limits"]["position_deg"] = {100, -100};
  expect_error(j, {"/joints/4/limits/position_deg: min must be < max, got [100, -100]"});
  j = puma_json();
  j["joints"][4]["limits"]["velocity_deg_s"] = 0;
  expect_error(j, {"/joints/4/limits/velocity_deg_s: must be in [0.0001, 100000] deg/s, got 0"});
}

TEST(LoadModel, NonFiniteNumbers) {
  // JSON has no NaN or inf literal; 1e999 overflows double and must be refused, never turned into inf.
  std::string text = puma_json().dump();
  const std::string key = "\"d_m\":0.15005";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "\"d_m\":1e999");
  const auto m = load_model_json(text, "inf.json");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().rfind("inf.json: line 1, column ", 0), 0u) << m.error();
  EXPECT_NE(m.error().find(": invalid JSON: number overflow parsing '1e999' (numbers must be finite)"),
            std::string::npos);
  const auto nan = load_model_json("{\"format\": NaN}", "nan.json");
  ASSERT_FALSE(nan.ok());
  EXPECT_NE(nan.error().find("nan.json: line 1, column"), std::string::npos) << nan.error();
}

TEST(LoadModel, SyntaxErrorHasLineAndColumn) {
  const auto m = load_model_json("{\n  \"format\": \"rds-model/1\",\n  \"name\": ,\n}", "syntax.json");
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().find("syntax.json: line 3, column 11: invalid JSON"), std::string::npos) << m.error();
}

TEST(LoadModel, UnknownFieldIsATypo) {
  auto j = puma_json();
  j["joints"][0]["link"]["mas_kg"] = 1.0;
  expect_error(j, {"/joints/0/link/mas_kg: unknown field"});
}

TEST(LoadModel, CoulombSigns) {
  auto j = puma_json();
  j["joints"][0]["drive"]["coulomb_friction_motor_Nm"]["negative"] = 0.4;
  expect_error(j, {"/joints/0/drive/coulomb_friction_motor_Nm/negative: must be in [-10000, 0] N·m"});
  j = puma_json();
  j["joints"][0]["drive"]["gear_ratio"] = 0;
  expect_error(j, {"/joints/0/drive/gear_ratio: its magnitude must be in [0.01, 10000]"});
}

TEST(LoadModel, PosesWithinLimitsAndSized) {
  auto j = puma_json();
  j["poses_deg"]["qn"] = {0, 45, 180, 0, 45, 0};
  expect_error(j, {"/poses_deg/qn/2: joint A3 = 180 deg is outside its position limits [-225, 45] deg"});
  j = puma_json();
  j["home_deg"] = {0, 0, 0};
  expect_error(j, {"/home_deg: expected 6 numbers, got 3"});
}

TEST(LoadModel, JointCountAndTypes) {
  auto j = puma_json();
  j["joints"] = nlohmann::json::array();
  expect_error(j, {"/joints: a robot needs at least one joint"});
  j = puma_json();
  j["joints"][3]["type"] = "prismatic";
  expect_error(j, {"/joints/3/type: unsupported joint type \"prismatic\""});
  j = puma_json();
  j["joints"][3]["name"] = "A1";
  expect_error(j, {"/joints/3/name: duplicate joint name \"A1\""});
}

TEST(LoadModel, ControlSection) {
  auto j = puma_json();
  j["joints"][1]["control"] = {{"zeta", 0.7}, {"n_T", 8}, {"s_p_per_s", 12}};
  auto m = load_model_json(j.dump(), "c.json");
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_DOUBLE_EQ(*(*m)->control[1].zeta, 0.7);
  EXPECT_DOUBLE_EQ(*(*m)->control[0].n_T, 10.0);  // from the shipped file
  EXPECT_FALSE((*m)->control[1].has_gains);
  j["joints"][1]["control"]["zeta"] = 1.5;
  expect_error(j, {"/joints/1/control/zeta: must be in [0.01, 1], got 1.5"});
  j["joints"][1]["control"] = {{"gains", {{"K_PP_per_s", 10}, {"K_P_Nms_per_rad", 0.01}}}};
  expect_error(j, {"/joints/1/control/gains: missing required field \"K_I_per_s\""});
}

TEST(LoadModel, ControllerCycles) {
  auto j = puma_json();
  j["controller"] = {{"position_cycle_s", 0.001}, {"speed_cycle_s", 0.000125}};
  auto m = load_model_json(j.dump(), "c.json");
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_DOUBLE_EQ((*m)->position_cycle, 0.001);
  EXPECT_DOUBLE_EQ((*m)->speed_cycle, 0.000125);
  j["controller"]["speed_cycle_s"] = -1;
  expect_error(j, {"/controller/speed_cycle_s: must be in [0, 0.1] s (0: continuous), got"});
}

TEST(LoadModel, AnyJointCount) {
  // A one-joint pendulum built from planar2's first joint: n = 1 is a robot too.
  std::ifstream in(test::model_path("planar2.json"));
  auto j = nlohmann::json::parse(in);
  j["joints"].erase(1);
  j["home_deg"] = {0};
  j.erase("poses_deg");
  const auto m = load_model_json(j.dump(), "one.json");
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_EQ((*m)->nq, 1);
}

TEST(LoadModel, MissingFileAndFormat) {
  const auto m = load_model_file("/nonexistent/robot.json");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error(), "/nonexistent/robot.json: cannot open the model file: No such file or directory");
  auto j = puma_json();
  j["format"] = "rds-model/9";
  expect_error(j, {"/format: unsupported format \"rds-model/9\""});
  j = puma_json();
  j["kinematics"]["convention"] = "dh";
  expect_error(j, {"/kinematics/convention: must be \"standard_dh\" or \"modified_dh\""});
}

}  // namespace
}  // namespace rds
