#pragma once
// Synchronous PTP in joint space: every axis gets its own time-optimal profile under its own limits (scaled
// by the axis overrides), the slowest axis sets the duration, and the others are slowed uniformly in time to
// finish with it — no common-limit throttling of fast axes; all start and stop together.
#include <vector>

#include "sim/model/robot_model.hpp"
#include "sim/rcs/profile.hpp"

namespace rds {

struct PtpOverrides {
  double velocity = 1.0;      // fraction of each axis's velocity limit, (0, 1]
  double acceleration = 1.0;  // fraction of its acceleration limit (and of its jerk limit), (0, 1]
  double jerk = 1.0;  // further fraction of the jerk limit (½ for a motion that takes part in a fly-by)
  VecX velocity_each,
      acceleration_each;  // per axis (nq values), instead of velocity / acceleration when given
  VecX jerk_each;         // per axis (nq values), multiplies `jerk` when given
};

struct JointCommand {
  VecX q, qd, qdd;  // (nq) [rad], [rad/s], [rad/s²]
};

class PtpMotion {
 public:
  PtpMotion(const RobotModel& model, const VecX& q_start, const VecX& q_target, ProfileKind kind,
            const PtpOverrides& overrides = {});
  double duration() const { return duration_; }
  int leading_axis() const { return leading_; }
  // Slows all axes uniformly in time to last `duration` ≥ duration() (speed override, IPO rounding).
  void stretch_to(double duration);
  // Command at t ∈ [0, duration()] into `out` (sized nq).
  void sample(double t, JointCommand& out) const;

 private:
  VecX q_start_;
  std::vector<Profile> axes_;
  double duration_ = 0;
  int leading_ = 0;
};

}  // namespace rds
