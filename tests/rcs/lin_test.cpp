// LIN: the TCP stays on the straight line (to 1e-9 m) with a slerped orientation, in the start configuration,
// for the longer of the translation and rotation durations.
#include "sim/rcs/lin.hpp"

#include <gtest/gtest.h>

#include "sim/core/pose.hpp"
#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/rcs/cartesian_sampler.hpp"
#include "tests/fixtures/sample_robots.hpp"

namespace rds {
namespace {

double distance_from_line(const Vec3& x, const Vec3& a, const Vec3& b) {
  const Vec3 d = (b - a).normalized();
  return ((x - a) - d * d.dot(x - a)).norm();
}

// The Puma 560 at a pose in front of it with room to move, its IK and its TCP pose there.
class CartesianTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(m); }
  const RobotModelPtr m = test::load("puma560.json");
  const InverseKinematics ik{m};
  const VecX q0 = (VecX(6) << 0.2, 0.9, -2.4, 0.3, 0.7, -0.3).finished();
  const Iso3 X0 = tcp_in_world(*m, q0);
};

TEST_F(CartesianTest, StaysOnTheLineInTheStartConfiguration) {
  Iso3 X1 = X0;
  X1.translation() += Vec3(-0.10, 0.05, 0.06);
  X1.linear() =
      Eigen::AngleAxisd(20 * kDegToRad, Vec3(1, 1, 0).normalized()).toRotationMatrix() * X0.linear();
  const CartesianLimits lim{{0.3, 2.0, 20.0}, {200 * kDegToRad, 400 * kDegToRad, 4000 * kDegToRad}};
  for (const ProfileKind kind : {ProfileKind::Ramp, ProfileKind::Smooth}) {
    const auto lin = CartesianMotion::lin(X0, X1, kind, lim);
    ASSERT_TRUE(lin.ok()) << lin.error();
    const double L = (X1.translation() - X0.translation()).norm(), angle = 20 * kDegToRad;
    EXPECT_DOUBLE_EQ(lin->duration(), std::max(Profile::rest_to_rest(kind, L, lim.translation).duration(),
                                               Profile::rest_to_rest(kind, angle, lim.rotation).duration()));
    CartesianSampler sampler(*m, ik, q0);
    const PoseFunction pose = [&](double t) { return lin->pose(t); };
    VecX q = q0;
    double along_prev = -1;
    for (int k = 0; k <= 200; ++k) {
      const double t = lin->duration() * k / 200;
      IpoSample s;
      ASSERT_FALSE(sampler.sample(pose, t, s)) << "t = " << t;
      q = s.q;
      const Iso3 X = tcp_in_world(*m, q);
      EXPECT_LT(distance_from_line(X.translation(), X0.translation(), X1.translation()), 1e-9);
      const double along = (X.translation() - X0.translation()).norm();
      EXPECT_GE(along, along_prev - 1e-12);  // never backwards
      along_prev = along;
      // Orientation: a rotation about the one fixed axis, by the rotation profile's fraction of the angle.
      EXPECT_LT(rotation_error(lin->pose(t).linear(), X.linear()).norm(), 1e-9);
      const Vec3 turned = rotation_error(X.linear(), X0.linear());
      if (turned.norm() > 1e-6) {
        EXPECT_LT(turned.normalized().cross(Vec3(1, 1, 0).normalized()).norm(), 1e-6);
      }
      EXPECT_EQ(*ik.status_bits(q), *ik.status_bits(q0));
    }
    EXPECT_LT((tcp_in_world(*m, q).translation() - X1.translation()).norm(), 1e-9);
  }
}

TEST_F(CartesianTest, StaysOnTheCircleThroughTheAuxiliaryPoint) {
  // A circle of radius 0.08 m in a tilted plane: start at angle 0, via at 100°, target at 230°.
  const Vec3 c = X0.translation() + Vec3(-0.08, 0, 0), e1 = Vec3(1, 0, 0), e2 = Vec3(0, 0.6, 0.8);
  auto on_circle = [&](double deg) {
    return Vec3(c + 0.08 * (std::cos(deg * kDegToRad) * e1 + std::sin(deg * kDegToRad) * e2));
  };
  Iso3 X1 = X0;
  X1.translation() = on_circle(230);
  const CartesianLimits lim{{0.3, 2.0, 20.0}, {3.0, 6.0, 60.0}};
  const auto circ = CartesianMotion::circ(X0, on_circle(100), X1, ProfileKind::Smooth, lim);
  ASSERT_TRUE(circ.ok()) << circ.error();
  EXPECT_NEAR(circ->path_length(), 0.08 * 230 * kDegToRad, 1e-12);
  EXPECT_LT((circ->position_at_fraction(100.0 / 230.0) - on_circle(100)).norm(),
            1e-12);  // passes the via point
  EXPECT_DOUBLE_EQ(
      circ->duration(),
      Profile::rest_to_rest(ProfileKind::Smooth, circ->path_length(), lim.translation).duration());
  CartesianSampler sampler(*m, ik, q0);
  const PoseFunction pose = [&](double t) { return circ->pose(t); };
  VecX q = q0;
  for (int k = 0; k <= 200; ++k) {
    const double t = circ->duration() * k / 200;
    IpoSample s;
    ASSERT_FALSE(sampler.sample(pose, t, s));
    q = s.q;
    const Vec3 p = tcp_in_world(*m, q).translation();
    EXPECT_NEAR((p - c).norm(), 0.08, 1e-9);            // on the sphere of the circle …
    EXPECT_NEAR((p - c).dot(e1.cross(e2)), 0.0, 1e-9);  // … and in its plane
  }
  EXPECT_LT((tcp_in_world(*m, q).translation() - X1.translation()).norm(), 1e-9);
  // The other way round (via on the long side) takes the long arc.
  const auto longway = CartesianMotion::circ(X0, on_circle(300), X1, ProfileKind::Smooth, lim);
  ASSERT_TRUE(longway.ok()) << longway.error();
  EXPECT_NEAR(longway->path_length(), 0.08 * 130 * kDegToRad, 1e-12);
}

TEST_F(CartesianTest, ColinearPointsAndFullCirclesAreRefused) {
  Iso3 X1 = X0;
  X1.translation() += Vec3(0.1, 0, 0);
  const CartesianLimits lim{{0.3, 2, 20}, {3, 6, 60}};
  EXPECT_EQ(
      CartesianMotion::circ(X0, X0.translation() + Vec3(0.05, 0, 0), X1, ProfileKind::Ramp, lim).error(),
      "start, auxiliary point and target are colinear (no circle)");
  EXPECT_EQ(
      CartesianMotion::circ(X0, X0.translation() + Vec3(0, 0.05, 0), X0, ProfileKind::Ramp, lim).error(),
      "the target equals the start (a full circle is not a CIRC)");
}

}  // namespace
}  // namespace rds
