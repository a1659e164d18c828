#include "sim/rcs/path_curve.hpp"

#include <algorithm>
#include <cmath>

namespace rds {
namespace {

Quat short_way(const Quat& r0, const Quat& r1) {
  Quat q = r1.normalized();
  if (r0.dot(q) < 0) q.coeffs() = -q.coeffs();
  return q;
}

}  // namespace

PathCurve PathCurve::line(const Vec3& p0, const Vec3& p1, const Quat& r0, const Quat& r1) {
  PathCurve c;
  c.p0_ = p0;
  c.p1_ = p1;
  c.length_ = (p1 - p0).norm();
  c.r0_ = r0.normalized();
  c.r1_ = short_way(c.r0_, r1);
  c.angle_ = c.r0_.angularDistance(c.r1_);
  return c;
}

PathCurve PathCurve::arc(const Vec3& p0, const Vec3& center, const Vec3& normal, double arc_angle,
                         const Quat& r0, const Quat& r1) {
  PathCurve c = line(p0, p0, r0, r1);
  c.arc_ = true;
  c.center_ = center;
  c.normal_ = normal.normalized();
  c.arc_angle_ = arc_angle;
  c.radius_ = (p0 - center).norm();
  c.length_ = c.radius_ * std::fabs(arc_angle);
  c.p1_ = c.at(c.length_).x;
  return c;
}

PathPoint PathCurve::at(double s) const {
  s = std::clamp(s, 0.0, length_);
  if (!arc_) {
    const Vec3 t = length_ > 0 ? Vec3((p1_ - p0_) / length_) : Vec3::Zero();
    return {p0_ + s * t, t, Vec3::Zero()};
  }
  const double sign = arc_angle_ < 0 ? -1.0 : 1.0;
  const Vec3 r = Eigen::AngleAxisd(sign * s / radius_, normal_) * (p0_ - center_);  // centre → point
  return {center_ + r, sign * normal_.cross(r) / radius_, -r / (radius_ * radius_)};
}

Quat PathCurve::orientation(double s) const {
  if (length_ <= 0) return r0_;
  return r0_.slerp(std::clamp(s / length_, 0.0, 1.0), r1_);
}

}  // namespace rds
