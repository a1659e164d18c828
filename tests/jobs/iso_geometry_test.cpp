// The ISO 9283 test geometry: the cube's plane and poses by their definitions, the cube found for the
// shipped models (every point reached, a larger cube not), the test paths' corners and lengths in closed
// form, and their programs run by the interpolator.
#include <gtest/gtest.h>

#include <cmath>

#include "jobs/iso_paths.hpp"
#include "sim/kinematics/inverse_kinematics.hpp"
#include "sim/model/load_model.hpp"
#include "sim/rcs/interpolator.hpp"
#include "sim/rcs/program_json.hpp"
#include "tests/fixtures/build_paths.hpp"

namespace rds::iso {
namespace {

RobotModelPtr load(const char* name) {
  auto m = load_model_file(rds::test::source_dir() + "/models/" + name + ".json");
  EXPECT_TRUE(m.ok()) << m.error();
  return *m;
}

Cube unit_cube() {
  Cube c;
  c.centre = Vec3(0.6, 0.1, 0.4);
  c.side = 0.4;
  return c;
}

TEST(IsoGeometry, ThePlaneHoldsC1C2C7C8AndThePosesLieOnItsDiagonalsAtATenthFromTheCorners) {
  const Cube c = unit_cube();
  const Plane p = test_plane(c);
  for (int k : {1, 2, 7, 8}) EXPECT_NEAR(p.normal.dot(c.corner(k) - c.centre), 0, 1e-15) << "C" << k;
  for (int k : {3, 4, 5, 6}) EXPECT_GT(std::abs(p.normal.dot(c.corner(k) - c.centre)), 0.1) << "C" << k;
  EXPECT_NEAR((c.corner(2) - c.corner(1)).norm(), c.side, 1e-15);
  EXPECT_NEAR(2 * p.half_w, c.side * std::sqrt(2.0), 1e-15);
  const auto P = test_poses(c);
  EXPECT_EQ(P[0], c.centre);
  const double diagonal = c.side * std::sqrt(3.0);  // C1–C7: a space diagonal of the cube
  const int corner_of[5] = {0, 1, 2, 7, 8};
  for (int k = 1; k < 5; ++k) {
    EXPECT_NEAR(p.normal.dot(P[k] - c.centre), 0, 1e-15);
    EXPECT_NEAR((P[k] - c.corner(corner_of[k])).norm(), 0.1 * diagonal, 1e-15) << "P" << k + 1;
  }
}

TEST(IsoGeometry, TheCubeFoundForEachModelIsReachedEverywhereAndALargerOneIsNot) {
  for (const char* name : {"puma560", "kr16"}) {
    const RobotModelPtr m = load(name);
    CubeSearch search;
    auto cube = find_cube(m, search);
    ASSERT_TRUE(cube.ok()) << name << ": " << cube.error();
    EXPECT_GT(cube->side, 0.2) << name;
    // Every corner by the model's own IK, in the cube's configuration and orientation.
    InverseKinematics ik(m);
    for (int k = 1; k <= 8; ++k) {
      IkRequest rq;
      rq.X_WT.linear() = cube->R_tool;
      rq.X_WT.translation() = cube->corner(k);
      rq.status = cube->status;
      EXPECT_FALSE(ik.solve(rq).solutions.empty()) << name << " C" << k;
    }
    search.centre = cube->centre;
    search.side = cube->side + 0.003;  // the search stops within 1 mm of the largest side
    EXPECT_FALSE(find_cube(m, search).ok()) << name;
    search.side = cube->side;
    EXPECT_TRUE(find_cube(m, search).ok()) << name;
  }
  CubeSearch far;
  far.centre = Vec3(5, 0, 0);
  auto none = find_cube(load("puma560"), far);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().find("centre (5.0000, 0.0000, 0.0000) m"), std::string::npos) << none.error();
}

TEST(IsoGeometry, TheCompositePathHasItsCornersTransitionsAndLengthsByConstruction) {
  const Cube c = unit_cube();
  const TestPath p = make_test("composite", c);
  ASSERT_EQ(p.sections.size(), 14u);
  ASSERT_EQ(p.junctions.size(), 13u);
  const double deg = kDegToRad;
  // L1 → L2 turns 90°; L2 → L3 by 180° − atan(0.2/0.3) (the sharp one); the arcs join tangentially.
  EXPECT_NEAR(p.junctions[0].turn_rad, 90 * deg, 1e-12);
  EXPECT_NEAR(p.junctions[1].turn_rad, kPi - std::atan(0.2 / 0.3), 1e-12);
  for (int k : {4, 5, 6, 7}) EXPECT_NEAR(p.junctions[k].turn_rad, 0, 1e-9) << p.junctions[k].kind;
  EXPECT_EQ(p.junctions[4].kind, "line-circle");
  EXPECT_EQ(p.junctions[5].kind, "circle-line");
  // The large arc is a half circle of 0.25 a, the small circle a whole one of 0.05 a.
  EXPECT_NEAR(p.sections[5].length(), kPi * 0.25 * c.side, 1e-12);
  EXPECT_NEAR(p.sections[7].length() + p.sections[8].length(), 2 * kPi * 0.05 * c.side, 1e-12);
  EXPECT_NEAR(p.sections[0].length(), 0.8 * c.side, 1e-12);
  // Every point on the plane, inside its rectangle.
  const Plane pl = test_plane(c);
  for (const Section& s : p.sections)
    for (int i = 0; i <= 20; ++i) {
      const Vec3 q = s.point(s.length() * i / 20);
      EXPECT_NEAR(pl.normal.dot(q - c.centre), 0, 1e-12);
      EXPECT_LE(std::abs(pl.e_u.dot(q - c.centre)), pl.half_u);
      EXPECT_LE(std::abs(pl.e_w.dot(q - c.centre)), pl.half_w);
    }
  // along / distance: a point 1 mm off the large arc's middle, outward.
  const Section& arc = p.sections[5];
  const Vec3 mid = arc.point(arc.length() / 2), out = mid + 0.001 * (mid - arc.centre).normalized();
  EXPECT_NEAR(arc.along(out), arc.length() / 2, 1e-12);
  EXPECT_NEAR(arc.distance(out), 0.001, 1e-12);
  const TestPath circle = make_test("circle_large", c), line = make_test("line", c);
  EXPECT_NEAR(circle.length(), 2 * kPi * 0.4 * c.side, 1e-12);
  EXPECT_NEAR(line.length(), 0.8 * std::sqrt(3.0) * c.side, 1e-12);  // 80 % of the plane's diagonal a·√3
}

TEST(IsoGeometry, EveryTestProgramRunsThroughTheInterpolatorOnBothModels) {
  for (const char* name : {"puma560", "kr16"}) {
    const RobotModelPtr m = load(name);
    auto cube = find_cube(m, CubeSearch{});
    ASSERT_TRUE(cube.ok()) << cube.error();
    for (const char* test : kTestNames) {
      const TestPath path = make_test(test, *cube);
      MotionParams params;
      params.flyby = MotionParams::Flyby::Distance;
      const std::string text = test_program(path, *cube, params).dump();
      auto program = parse_program(text, test, *m);
      ASSERT_TRUE(program.ok()) << program.error();
      ASSERT_EQ(program->motions.size(), path.poses.empty() ? path.sections.size() : 2 * path.poses.size());
      Interpolator ipo(m, program->settings, program->q_start);
      for (const MotionSpec& mo : program->motions) ASSERT_TRUE(ipo.add(mo)) << name << " " << test;
      ipo.finish();
      IpoSample s;
      IpoStatus st = IpoStatus::Ok;
      long n = 0;
      while ((st = ipo.next(s)) != IpoStatus::Final && n < 1000000) ++n;
      EXPECT_EQ(st, IpoStatus::Final) << name << " " << test;
      for (const RcsMessage& msg : ipo.messages())
        EXPECT_NE(msg.severity, Severity::Error) << name << " " << test << ": " << msg.text;
    }
  }
}

}  // namespace
}  // namespace rds::iso
