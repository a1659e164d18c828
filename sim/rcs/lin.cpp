#include "sim/rcs/lin.hpp"

#include <cmath>

namespace rds {
namespace {

void set_orientations(const Iso3& X0, const Iso3& X1, OriMode ori, Quat& r0, Quat& r1) {
  r0 = Quat(X0.linear()).normalized();
  r1 = ori == OriMode::Constant ? r0 : Quat(X1.linear()).normalized();
  if (r0.dot(r1) < 0) r1.coeffs() = -r1.coeffs();  // the short way round
}

}  // namespace

Expected<CartesianMotion> CartesianMotion::lin(const Iso3& X0, const Iso3& X1, ProfileKind kind,
                                               const CartesianLimits& limits, OriMode ori) {
  CartesianMotion m;
  m.p0_ = X0.translation();
  m.p1_ = X1.translation();
  m.length_ = (m.p1_ - m.p0_).norm();
  set_orientations(X0, X1, ori, m.r0_, m.r1_);
  m.time(kind, limits);
  return m;
}

Expected<CartesianMotion> CartesianMotion::circ(const Iso3& X0, const Vec3& via, const Iso3& X1,
                                                ProfileKind kind, const CartesianLimits& limits,
                                                OriMode ori) {
  CartesianMotion m;
  m.arc_ = true;
  m.p0_ = X0.translation();
  m.p1_ = X1.translation();
  const Vec3 u = via - m.p0_, v = m.p1_ - m.p0_, n = u.cross(v);
  const double scale = std::max(u.squaredNorm(), v.squaredNorm());
  if (v.norm() < 1e-9) return Error{"the target equals the start (a full circle is not a CIRC)"};
  if (u.norm() < 1e-9 || (via - m.p1_).norm() < 1e-9)
    return Error{"the auxiliary point equals the start or target"};
  if (n.norm() < 1e-9 * scale) return Error{"start, auxiliary point and target are colinear (no circle)"};
  m.normal_ = n.normalized();
  m.center_ = m.p0_ + (u.squaredNorm() * v - v.squaredNorm() * u).cross(n) / (2 * n.squaredNorm());
  const Vec3 r0 = m.p0_ - m.center_;
  auto angle_ccw = [&](const Vec3& p) {  // angle from the start about the normal, in [0, 2π)
    const Vec3 r = p - m.center_;
    double a = std::atan2(m.normal_.dot(r0.cross(r)), r0.dot(r));
    return a < 0 ? a + 2 * kPi : a;
  };
  const double a_via = angle_ccw(via), a_end = angle_ccw(m.p1_);
  m.arc_angle_ = a_via < a_end ? a_end : a_end - 2 * kPi;  // the way that passes the auxiliary point
  m.length_ = r0.norm() * std::fabs(m.arc_angle_);
  set_orientations(X0, X1, ori, m.r0_, m.r1_);
  m.time(kind, limits);
  return m;
}

void CartesianMotion::time(ProfileKind kind, const CartesianLimits& limits) {
  angle_ = r0_.angularDistance(r1_);
  translation_ = Profile::rest_to_rest(kind, length_, limits.translation);
  rotation_ = Profile::rest_to_rest(kind, angle_, limits.rotation);
  duration_ = std::max(translation_.duration(), rotation_.duration());
  translation_.stretch_to(duration_);
  rotation_.stretch_to(duration_);
}

void CartesianMotion::stretch_to(double duration) {
  if (duration <= duration_) return;
  duration_ = duration;
  translation_.stretch_to(duration);
  rotation_.stretch_to(duration);
}

Vec3 CartesianMotion::position_at_fraction(double s) const {
  if (!arc_) return p0_ + s * (p1_ - p0_);
  return center_ + Eigen::AngleAxisd(s * arc_angle_, normal_) * (p0_ - center_);
}

PathCurve CartesianMotion::curve() const {
  if (!arc_) return PathCurve::line(p0_, p1_, r0_, r1_);
  return PathCurve::arc(p0_, center_, normal_, arc_angle_, r0_, r1_);
}

Iso3 CartesianMotion::pose(double t) const {
  Iso3 X = Iso3::Identity();
  X.translation() = position_at_fraction(length_ > 0 ? translation_.sample(t).p / length_ : 0.0);
  X.linear() = r0_.slerp(rotation_fraction(t), r1_).toRotationMatrix();
  return X;
}

}  // namespace rds
