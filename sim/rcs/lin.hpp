#pragma once
// LIN and CIRC geometry and timing: the TCP moves on a straight line, or on the circular arc from its start
// through an auxiliary point to the target, while the orientation turns about one fixed axis (quaternion
// slerp) or stays constant. Path length and rotation each get a profile under their own limits; the longer
// one sets the duration and the other is stretched to it. No IK here: planned_motion.hpp samples the joints
// and checks them.
#include "sim/core/expected.hpp"
#include "sim/core/types.hpp"
#include "sim/rcs/motion_spec.hpp"
#include "sim/rcs/path_curve.hpp"
#include "sim/rcs/profile.hpp"

namespace rds {

struct CartesianLimits {
  ProfileLimits translation;  // path speed, acceleration, jerk [m/s, m/s², m/s³]
  ProfileLimits rotation;     // orientation [rad/s, rad/s², rad/s³]
};

class CartesianMotion {
 public:
  // LIN from X_WT_start to X_WT_target. OriMode::Constant keeps the start orientation (the target's is not
  // used); OriMode::Joint is planned like Var here (the wrist joints are interpolated by the sampler).
  static Expected<CartesianMotion> lin(const Iso3& X_WT_start, const Iso3& X_WT_target, ProfileKind kind,
                                       const CartesianLimits& limits, OriMode ori = OriMode::Var);
  // CIRC through the position `via` to X_WT_target; refuses colinear points and full circles.
  static Expected<CartesianMotion> circ(const Iso3& X_WT_start, const Vec3& via, const Iso3& X_WT_target,
                                        ProfileKind kind, const CartesianLimits& limits,
                                        OriMode ori = OriMode::Var);

  double duration() const { return duration_; }
  double path_length() const { return length_; }    // [m]
  double rotation_angle() const { return angle_; }  // [rad]
  // Slows the motion uniformly in time to last `duration` ≥ duration() (path kept; v/k, a/k², j/k³).
  void stretch_to(double duration);
  Iso3 pose(double t) const;                  // command TCP pose in the world at t
  Vec3 position_at_fraction(double s) const;  // the geometric path, s ∈ [0, 1] of its length
  PathCurve curve() const;                    // the same path by arc length, orientation by path fraction
  double path_done(double t) const { return translation_.sample(t).p; }   // [m] travelled at t
  double path_speed(double t) const { return translation_.sample(t).v; }  // [m/s]
  double angle_done(double t) const { return rotation_.sample(t).p; }     // [rad] turned at t
  double rotation_fraction(double t) const { return angle_ > 0 ? angle_done(t) / angle_ : 0.0; }

 private:
  void time(ProfileKind kind, const CartesianLimits& limits);
  bool arc_ = false;
  Vec3 p0_, p1_;          // start and end positions
  Vec3 center_, normal_;  // arc only
  double arc_angle_ = 0;  // signed, about normal_ [rad]
  Quat r0_, r1_;
  Profile translation_, rotation_;
  double length_ = 0, angle_ = 0, duration_ = 0;
};

}  // namespace rds
