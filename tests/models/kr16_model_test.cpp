// models/kr16.json against the public KUKA KR 16-2 data it was built from: the DH chain must reproduce the
// URDF chain of ros-industrial/kuka_experimental kuka_kr16_support/urdf/kr16_2_macro.xacro (written out
// independently here), with KUKA's joint signs, and the estimated inertials must be physically valid.
#include <gtest/gtest.h>

#include <array>
#include <random>
#include <string>

#include "sim/core/pose.hpp"
#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/kinematics/inverse_kinematics.hpp"
#include "sim/model/load_model.hpp"
#include "sim/model/validate_inertia.hpp"
#include "tests/fixtures/build_paths.hpp"

namespace rds {
namespace {

const std::string kModelPath = rds::test::source_dir() + "/models/kr16.json";

RobotModelPtr load_kr16() {
  const Expected<RobotModelPtr> m = load_model_file(kModelPath);
  if (!m) ADD_FAILURE() << m.error();
  return m ? *m : nullptr;
}

// kr16_2_macro.xacro: joint_a1..a6 (origin xyz, rpy = 0, axis), and the fixed joint a6-tool0.
struct UrdfJoint {
  Vec3 origin;
  Vec3 axis;
};
const std::array<UrdfJoint, 6> kUrdfJoints = {{
    {{0, 0, 0.675}, {0, 0, -1}},      // joint_a1
    {{0.26, 0, 0}, {0, 1, 0}},        // joint_a2
    {{0.68, 0, 0}, {0, 1, 0}},        // joint_a3
    {{0.67, 0, -0.035}, {-1, 0, 0}},  // joint_a4
    {{0, 0, 0}, {0, 1, 0}},           // joint_a5
    {{0, 0, 0}, {-1, 0, 0}},          // joint_a6
}};
const Vec3 kUrdfFlangeXyz(0.158, 0, 0);           // joint_a6-tool0 origin xyz
const Vec3 kUrdfFlangeRpy(0, 90 * kDegToRad, 0);  // joint_a6-tool0 origin rpy

// URDF limits (deg, deg/s) A1..A6.
const std::array<double, 6> kUrdfLower = {-185, -155, -130, -350, -130, -350};
const std::array<double, 6> kUrdfUpper = {185, 35, 154, 350, 130, 350};
const std::array<double, 6> kUrdfVelocity = {156, 156, 156, 330, 330, 615};

// URDF rpy: R = Rz(yaw)·Ry(pitch)·Rx(roll).
Mat3 urdf_rpy(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy[2], Vec3::UnitZ()) * Eigen::AngleAxisd(rpy[1], Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Vec3::UnitX()))
      .toRotationMatrix();
}

// Pose of tool0 in base_link: ∏ T(origin_i)·Rot(axis_i, q_i), then the fixed flange joint.
Iso3 urdf_tool0(const VecX& q) {
  Iso3 X = Iso3::Identity();
  for (int i = 0; i < 6; ++i) {
    X.translate(kUrdfJoints[i].origin);
    X.rotate(Eigen::AngleAxisd(q[i], kUrdfJoints[i].axis));
  }
  X.translate(kUrdfFlangeXyz);
  X.rotate(urdf_rpy(kUrdfFlangeRpy));
  return X;
}

void expect_pose_near(const Iso3& actual, const Iso3& expected, const std::string& what) {
  EXPECT_LT((actual.translation() - expected.translation()).norm(), 1e-9)
      << what << ": position " << actual.translation().transpose() << " vs URDF "
      << expected.translation().transpose();
  EXPECT_LT(rotation_error(expected.linear(), actual.linear()).norm(), 1e-9)
      << what << ": rotation\n"
      << actual.linear() << "\nvs URDF\n"
      << expected.linear();
}

VecX deg(std::initializer_list<double> values) {
  VecX q(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double v : values) q[i++] = v * kDegToRad;
  return q;
}

TEST(Kr16Model, LoadsWithoutWarnings) {
  const RobotModelPtr m = load_kr16();
  ASSERT_TRUE(m);
  EXPECT_EQ(m->name, "kr16");
  EXPECT_EQ(m->nq, 6);
  EXPECT_EQ(m->convention, DhConvention::Standard);
  EXPECT_TRUE(model_warnings(*m).empty());
  EXPECT_TRUE(m->home.isApprox(deg({0, -90, 90, 0, 0, 0}), 1e-12));
}

TEST(Kr16Model, LimitsAreTheUrdfOnes) {
  const RobotModelPtr m = load_kr16();
  ASSERT_TRUE(m);
  for (int i = 0; i < 6; ++i) {
    SCOPED_TRACE(m->joint_names[i]);
    EXPECT_NEAR(m->limits[i].q_min, kUrdfLower[i] * kDegToRad, 1e-12);
    EXPECT_NEAR(m->limits[i].q_max, kUrdfUpper[i] * kDegToRad, 1e-12);
    EXPECT_NEAR(m->limits[i].qd_max, kUrdfVelocity[i] * kDegToRad, 1e-12);
  }
}

TEST(Kr16Model, ZeroPoseMatchesUrdf) {
  const RobotModelPtr m = load_kr16();
  ASSERT_TRUE(m);
  const VecX q = VecX::Zero(6);
  expect_pose_near(tcp_in_world(*m, q), urdf_tool0(q), "q = 0");
  // The URDF zero: arm stretched forward along +x, upper arm and forearm horizontal, flange 1.768 m out at
  // 0.64 m.
  EXPECT_LT((tcp_in_world(*m, q).translation() - Vec3(1.768, 0, 0.64)).norm(), 1e-12);
}

TEST(Kr16Model, HomeIsKukaHome) {
  const RobotModelPtr m = load_kr16();
  ASSERT_TRUE(m);
  const Iso3 X = tcp_in_world(*m, m->home);
  expect_pose_near(X, urdf_tool0(m->home), "home");
  // Upper arm up, forearm forward: $FLANGE at x = 0.26 + 0.67 + 0.158, z = 0.675 + 0.68 − 0.035, A,B,C = 0,
  // 90, 0.
  EXPECT_LT((X.translation() - Vec3(1.088, 0, 1.32)).norm(), 1e-12);
  EXPECT_LT(rotation_error(rotation_from_abc(0, 90 * kDegToRad, 0), X.linear()).norm(), 1e-12);
}

TEST(Kr16Model, RandomPosesMatchUrdf) {
  const RobotModelPtr m = load_kr16();
  ASSERT_TRUE(m);
  std::mt19937 rng(16);
  for (int k = 0; k < 50; ++k) {
    VecX q(6);
    for (int i = 0; i < 6; ++i)
      q[i] = std::uniform_real_distribution<double>(m->limits[i].q_min, m->limits[i].q_max)(rng);
    expect_pose_near(tcp_in_world(*m, q), urdf_tool0(q), "sample " + std::to_string(k));
  }
}

TEST(Kr16Model, EveryNamedPoseMatchesUrdf) {
  const RobotModelPtr m = load_kr16();
  ASSERT_TRUE(m);
  EXPECT_GE(m->poses.size(), 4u);
  for (const auto& [name, q] : m->poses) expect_pose_near(tcp_in_world(*m, q), urdf_tool0(q), "pose " + name);
}

TEST(Kr16Model, InertialsArePhysical) {
  const RobotModelPtr m = load_kr16();
  ASSERT_TRUE(m);
  double total = 0;
  for (int i = 0; i < m->nq; ++i) {
    SCOPED_TRACE(m->joint_names[i]);
    const LinkInertial& link = m->links[i];
    EXPECT_GT(link.mass, 0);
    EXPECT_TRUE(link.triangle_waiver.empty());
    EXPECT_EQ((link.inertia - link.inertia.transpose()).norm(), 0.0);
    EXPECT_FALSE(check_positive_definite(link.inertia).has_value());
    EXPECT_FALSE(check_triangle_inequality(link.inertia).has_value());
    EXPECT_LT(link.com.norm(), 0.5);  // within the link's own extent (the longest link is 0.68 m)
    total += link.mass;
  }
  // KR 16-2 data sheet: 235 kg including the fixed base frame.
  EXPECT_GE(total, 200.0);
  EXPECT_LE(total, 270.0);
}

TEST(Kr16Model, DrivesAreConsistent) {
  const RobotModelPtr m = load_kr16();
  ASSERT_TRUE(m);
  for (int i = 0; i < m->nq; ++i) {
    SCOPED_TRACE(m->joint_names[i]);
    const DriveParams& d = m->drives[i];
    // The velocity limit is reached at a plausible AC-servo speed (3000..6000 rpm).
    const double motor_rpm = d.abs_ratio() * m->limits[i].qd_max * 60 / (2 * kPi);
    EXPECT_GT(motor_rpm, 3000);
    EXPECT_LT(motor_rpm, 6000);
    EXPECT_GT(d.motor_inertia, 0);
    EXPECT_GT(d.motor_torque_max, d.coulomb_positive);
  }
}

TEST(Kr16Model, ClosedFormIkFindsAllEightConfigurations) {
  const RobotModelPtr m = load_kr16();
  ASSERT_TRUE(m);
  const InverseKinematics ik(m);
  ASSERT_TRUE(ik.has_closed_form()) << ik.closed_form_note();
  // A pose close to axis 1, reachable in front and overhead: all 2 × 2 × 2 configurations are within the
  // limits.
  IkRequest req;
  req.X_WT = tcp_in_world(*m, deg({0, -120, 60, 20, -50, 30}));
  const IkResult r = ik.solve(req);
  EXPECT_EQ(r.method, "closed_form");
  ASSERT_EQ(r.solutions.size(), 8u) << r.error;
  int statuses = 0;
  for (const IkSolution& s : r.solutions) {
    expect_pose_near(urdf_tool0(s.q), req.X_WT, "IK solution (URDF FK)");
    ASSERT_TRUE(s.status.has_value());
    statuses |= 1 << *s.status;
  }
  EXPECT_EQ(statuses, 0xff);  // eight distinct Status values
}

}  // namespace
}  // namespace rds
