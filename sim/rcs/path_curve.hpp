#pragma once
// The geometry of one LIN or CIRC by arc length, for the look-ahead planner (issue #13): the TCP position,
// its unit tangent and curvature vector at a distance s ∈ [0, length] along the path, and the orientation,
// which turns about one fixed axis in proportion to the path (fraction s/length; KUKA #VAR). No timing here:
// the look-ahead plans one path-speed profile over a chain of curves and their blends (blend_curve.hpp).
#include "sim/core/types.hpp"

namespace rds {

struct PathPoint {
  Vec3 x;      // position [m]
  Vec3 t;      // unit tangent dx/ds
  Vec3 kappa;  // curvature vector d²x/ds² [1/m] (0 on a line)
};

class PathCurve {
 public:
  static PathCurve line(const Vec3& p0, const Vec3& p1, const Quat& r0, const Quat& r1);
  // The arc about `center` with unit `normal` from p0 through the signed angle `arc_angle` [rad].
  static PathCurve arc(const Vec3& p0, const Vec3& center, const Vec3& normal, double arc_angle,
                       const Quat& r0, const Quat& r1);

  double length() const { return length_; }         // [m]
  double rotation_angle() const { return angle_; }  // [rad] between the end orientations
  double radius() const { return arc_ ? radius_ : 0.0; }
  bool is_arc() const { return arc_; }
  PathPoint at(double s) const;      // s clamped to [0, length]
  Quat orientation(double s) const;  // slerp by s/length (start orientation for length 0)
  const Quat& orientation_start() const { return r0_; }
  const Quat& orientation_end() const { return r1_; }
  Vec3 end() const { return at(length_).x; }

 private:
  bool arc_ = false;
  Vec3 p0_ = Vec3::Zero(), p1_ = Vec3::Zero();
  Vec3 center_ = Vec3::Zero(), normal_ = Vec3::UnitZ();
  double arc_angle_ = 0, radius_ = 0, length_ = 0, angle_ = 0;
  Quat r0_ = Quat::Identity(), r1_ = Quat::Identity();
};

}  // namespace rds
