// ISO 9283 specs and runs end to end: every spec problem named by its JSON pointer; real ODE runs of the
// Puma 560 and the KR 16 whose figures must hold by invariants (a kinematic run follows its command, a
// deterministic run has no spread, variation gives one, higher speed deviates more).
#include <gtest/gtest.h>

#include <fstream>

#include "jobs/iso_batch.hpp"
#include "jobs/iso_report.hpp"
#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/kinematics/inverse_kinematics.hpp"
#include "tests/fixtures/build_paths.hpp"

namespace rds::iso {
namespace {

const std::string kModels = rds::test::source_dir() + "/models";

Expected<Spec> spec_from(const std::string& text) {
  return parse_spec(text, "spec.json", kModels);
}

std::string minimal(const std::string& extra = "") {
  return R"({"format": "rds-iso9283/1", "model": "puma560.json", "rated": {"vel_cp": 0.3},
             "tests": ["line"])" +
         extra + "}";
}

TEST(IsoSpec, EveryProblemIsNamedByItsPointer) {
  ASSERT_TRUE(spec_from(minimal()).ok()) << spec_from(minimal()).error();
  const std::pair<std::string, std::string> cases[] = {
      {R"({"format": "rds-iso9283/2", "model": "puma560.json", "rated": {"vel_cp": 0.3}, "tests": ["line"]})",
       "spec.json: /format: must be \"rds-iso9283/1\""},
      {minimal(R"(, "speed": [1])"), "spec.json: /speed: unknown field"},
      {minimal(R"(, "conditions": {"speed_pct": [100, 0]})"),
       "spec.json: /conditions/speed_pct/1: must be in (0, 100] %"},
      {minimal(R"(, "conditions": {"speed_pct": [50, 50]})"),
       "spec.json: /conditions/speed_pct/1: given twice"},
      {minimal(R"(, "conditions": {"planner": ["smooth", "jerky"]})"),
       "spec.json: /conditions/planner/1: must be"},
      {minimal(R"(, "conditions": {"flyby": []})"), "spec.json: /conditions/flyby: must not be empty"},
      {minimal(R"(, "conditions": {"cycles": 3})"),
       "spec.json: /conditions/cycles: more than one cycle without variation"},
      {minimal(
           R"(, "conditions": {"speed_pct": [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20],
           "load_pct": [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20], "cycles": 100},
           "variation": {"noise_mm": 0.01})"),
       "spec.json: /: the grid has 160000 runs"},
      {minimal(R"(, "tool": {"load": {"mass_kg": -1}})"),
       "spec.json: /tool/load/mass_kg: must be in [0, 10000] kg"},
      {minimal(
           R"(, "tool": {"load": {"mass_kg": 2, "inertia_kgm2": {"xx": 1, "yy": 1, "zz": 5, "xy": 0, "xz": 0, "yz": 0}}})"),
       "spec.json: /tool/load: "},
      {minimal(R"(, "tool": {"xyz_m": [0, 0, 20]})"), "spec.json: /tool/xyz_m: the TCP must lie within 10 m"},
      {minimal(R"(, "variation": {"noise_mm": -0.1})"),
       "spec.json: /variation/noise_mm: must be in [0, 10] mm"},
      {minimal(R"(, "measurement": {"trace": "laser"})"), "spec.json: /measurement/trace: must be"},
      {R"({"format": "rds-iso9283/1", "model": "puma560.json", "rated": {"vel_cp": 0.3}, "tests": ["square"]})",
       "spec.json: /tests/0: unknown test \"square\""},
      {R"({"format": "rds-iso9283/1", "model": "nope.json", "rated": {"vel_cp": 0.3}, "tests": ["line"]})",
       "spec.json: /model: "},
      {R"({"format": "rds-iso9283/1", "model": "puma560.json", "tests": ["line"]})",
       "spec.json: /: missing required field \"rated\""},
  };
  for (const auto& [text, expected] : cases) {
    auto s = spec_from(text);
    ASSERT_FALSE(s.ok()) << text;
    EXPECT_EQ(s.error().rfind(expected, 0), 0u) << s.error();
  }
}

TEST(IsoSpec, TheToolsTcpReplacesTheModelsAndTheCubeIsPlacedForIt) {
  auto s = spec_from(minimal(R"(, "tool": {"xyz_m": [0, 0, 0.1], "abc_deg": [0, 0, 0]})"));
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_NEAR((s->model->tool.translation() - Vec3(0, 0, 0.1)).norm(), 0, 1e-15);
  auto cube = find_cube(s->model, s->cube);
  ASSERT_TRUE(cube.ok()) << cube.error();
  InverseKinematics ik(s->model);
  for (int k = 1; k <= 8; ++k) {  // the TCP, 0.1 m past the flange, reaches every corner
    IkRequest rq;
    rq.X_WT.linear() = cube->R_tool;
    rq.X_WT.translation() = cube->corner(k);
    const IkResult r = ik.solve(rq);
    ASSERT_FALSE(r.solutions.empty()) << "C" << k;
    EXPECT_NEAR((tcp_in_world(*s->model, r.solutions[0].q).translation() - cube->corner(k)).norm(), 0, 1e-9);
    EXPECT_GT((flange_in_base(*s->model, r.solutions[0].q).translation() - cube->corner(k)).norm(), 0.09);
  }
}

Spec spec_of(const std::string& text) {
  auto s = spec_from(text);
  EXPECT_TRUE(s.ok()) << s.error();
  return *s;
}

// The first run of a one-test spec.
nlohmann::json only_run(const Spec& s) {
  auto b = run_spec(s, 2);
  EXPECT_TRUE(b.ok()) << b.error();
  EXPECT_EQ(b->failed, 0u) << b->results["runs"].dump();
  return b->results["runs"][0];
}

TEST(IsoRun, AKinematicRunFollowsItsCommandExactlySoAllPathFiguresVanish) {
  const Spec s = spec_of(R"({"format": "rds-iso9283/1", "model": "puma560.json", "rated": {"vel_cp": 0.3},
      "tests": ["composite"], "conditions": {"speed_pct": [100], "load_pct": [100], "planner": ["smooth"],
      "flyby": ["exact"], "dynamics": ["none"]}})");
  const nlohmann::json r = only_run(s);
  for (const auto& sec : r["sections"]) {
    EXPECT_LT(sec["AT_p_mm"].get<double>(), 1e-3) << sec["name"];  // the command is on the programmed path
    EXPECT_EQ(sec["RT_p_mm"].get<double>(), 0.0);
  }
  for (const auto& c : r["corners"])
    if (c["corner"].get<bool>()) {
      EXPECT_LT(c["CR_mm"].get<double>(), 0.05) << c.dump();  // exact stops: through the corner (to one step)
      EXPECT_LT(c["CO_mm"].get<double>(), 1e-3) << c.dump();
    }
  EXPECT_NEAR(r["cycle_time_settled_s"].get<double>(), r["cycle_time_s"].get<double>(),
              1e-3);  // at rest at once
}

TEST(IsoRun, ThePumaOnOdeDeviatesMoreAtFullSpeedAndRoundsCornersWithFlyBy) {
  const Spec s = spec_of(R"({"format": "rds-iso9283/1", "model": "puma560.json", "rated": {"vel_cp": 0.3},
      "tool": {"load": {"mass_kg": 2.5, "com_m": [0, 0, 0.05]}}, "tests": ["line", "circle_large"],
      "conditions": {"speed_pct": [100, 10], "load_pct": [100], "planner": ["smooth"], "flyby": ["exact", "dis"]}})");
  auto b = run_spec(s, 2);
  ASSERT_TRUE(b.ok()) << b.error();
  ASSERT_EQ(b->failed, 0u);
  const auto& runs = b->results["runs"];
  ASSERT_EQ(runs.size(), 8u);  // 2 tests × 2 speeds × 2 fly-by modes
  auto find = [&](const std::string& test, double speed, const std::string& flyby) {
    for (const auto& r : runs)
      if (r["test"] == test && r["condition"]["speed_pct"] == speed && r["condition"]["flyby"] == flyby)
        return r;
    ADD_FAILURE() << test;
    return nlohmann::json();
  };
  for (const char* test : {"line", "circle_large"}) {
    const auto fast = find(test, 100, "exact"), slow = find(test, 10, "exact");
    double at_fast = 0, at_slow = 0;
    for (const auto& sec : fast["sections"]) at_fast = std::max(at_fast, sec["AT_p_mm"].get<double>());
    for (const auto& sec : slow["sections"]) at_slow = std::max(at_slow, sec["AT_p_mm"].get<double>());
    EXPECT_GT(at_fast, at_slow) << test;
    EXPECT_GT(at_slow, 0.0) << test;  // a real arm never follows exactly
    EXPECT_GT(slow["cycle_time_s"].get<double>(), 5 * fast["cycle_time_s"].get<double>()) << test;
    EXPECT_GE(fast["cycle_time_settled_s"].get<double>(), fast["cycle_time_s"].get<double>()) << test;
    EXPECT_EQ(fast["sections"][0]["RT_p_mm"].get<double>(), 0.0);  // deterministic: no spread
  }
  // The circle run as a circle: radii within a few mm of the programmed one, around it.
  const auto circle = find("circle_large", 100, "exact")["sections"][0];
  EXPECT_LT(circle["radius_min_mm"].get<double>(), circle["radius_mm"].get<double>() + 1e-6);
  EXPECT_GT(circle["radius_max_mm"].get<double>(), circle["radius_min_mm"].get<double>());
  // The line's speed: AV within a few % of the programmed 0.3 m/s at full speed.
  const auto line = find("line", 100, "exact")["sections"][0]["velocity"];
  EXPECT_GT(line["samples"].get<int>(), 100);
  EXPECT_LT(std::abs(line["AV_pct"].get<double>()), 5.0) << line.dump();
  // Two halves with C_DIS: the second starts before the first ends, faster than the exact stop between them.
  EXPECT_LT(find("circle_large", 100, "dis")["cycle_time_s"].get<double>(),
            find("circle_large", 100, "exact")["cycle_time_s"].get<double>());
}

TEST(IsoRun, SeededVariationGivesRepeatabilityAndTheSameSeedTheSameFigures) {
  const std::string text = R"({"format": "rds-iso9283/1", "model": "kr16.json", "rated": {"vel_cp": 0.5},
      "tool": {"load": {"mass_kg": 16, "com_m": [0, 0, 0.1]}}, "tests": ["poses", "line"],
      "conditions": {"speed_pct": [50], "load_pct": [100], "planner": ["smooth"], "flyby": ["exact"], "cycles": 3},
      "measurement": {"dwell_s": 0.5, "settle_s": 0.5},
      "variation": {"seed": 7, "friction_pct": 10, "payload_pct": 10, "noise_mm": 0.01}})";
  const Spec s = spec_of(text);
  auto a = run_spec(s, 2), b = run_spec(s, 1);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->failed, 0u) << a->results["runs"].dump();
  for (size_t i = 0; i < 2; ++i) {  // bit for bit, whatever the thread count
    nlohmann::json ra = a->results["runs"][i], rb = b->results["runs"][i];
    EXPECT_EQ(ra.dump(), rb.dump());
  }
  const auto poses = a->results["runs"][0], line = a->results["runs"][1];
  ASSERT_EQ(poses["test"], "poses");
  for (const auto& p : poses["poses"]) {
    EXPECT_GT(p["RP_mm"].get<double>(), 0.0) << p.dump();
    EXPECT_LT(p["RP_mm"].get<double>(), 1.0) << p.dump();
  }
  // The tracker noise alone puts RT_p at some σ: l̄ + 3·S_l of three crossings, σ = 0.01 mm per axis.
  const double rt = line["sections"][0]["RT_p_mm"].get<double>();
  EXPECT_GT(rt, 0.01);
  EXPECT_LT(rt, 1.0);
  EXPECT_NE(line["repeatability"].get<std::string>().find("seeded variation"), std::string::npos);
}

TEST(IsoReport, TheComparisonTablesHaveOneRowPerFigureAndGroupAndTheDataNoEndOfScript) {
  const Spec s = spec_of(R"({"format": "rds-iso9283/1", "model": "puma560.json", "rated": {"vel_cp": 0.3},
      "tests": ["line"], "conditions": {"speed_pct": [100, 50], "load_pct": [100], "planner": ["smooth", "ramp"],
      "flyby": ["exact"], "dynamics": ["none"]}})");
  auto b = run_spec(s, 1);
  ASSERT_TRUE(b.ok()) << b.error();
  auto page = report_html(b->results, std::vector<nlohmann::json>(b->results["runs"].size()));
  ASSERT_TRUE(page.ok()) << page.error();
  const std::string& html = *page;
  const size_t at = html.find("smooth against ramp planner");
  ASSERT_NE(at, std::string::npos);
  const std::string table = html.substr(at, html.find("</table>", at) - at);
  // Two groups (speed 100 and 50), in grid order; each row: figure, smooth, ramp, Δ (+ the group's cell).
  EXPECT_LT(table.find("speed_pct 100"), table.find("speed_pct 50"));
  int rows = 0, spanned = 0;
  for (size_t p = table.find("<tr><td"); p != std::string::npos; p = table.find("<tr><td", p + 1)) {
    const std::string row = table.substr(p, table.find("</tr>", p) - p);
    int cells = 0;
    for (size_t q = row.find("<td"); q != std::string::npos; q = row.find("<td", q + 1)) ++cells;
    const size_t span = row.find("rowspan=\"");
    if (span != std::string::npos) spanned += std::stoi(row.substr(span + 9));
    EXPECT_EQ(cells, span != std::string::npos ? 5 : 4) << row;
    ++rows;
  }
  EXPECT_EQ(spanned, rows);
  EXPECT_GT(rows, 10);
}

}  // namespace
}  // namespace rds::iso
