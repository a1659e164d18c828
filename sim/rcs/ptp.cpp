#include "sim/rcs/ptp.hpp"

namespace rds {

PtpMotion::PtpMotion(const RobotModel& model, const VecX& q_start, const VecX& q_target, ProfileKind kind,
                     const PtpOverrides& o)
    : q_start_(q_start) {
  for (int k = 0; k < model.nq; ++k) {
    const JointLimits& l = model.limits[k];
    const double fv = o.velocity_each.size() ? o.velocity_each[k] : o.velocity;
    const double fa = o.acceleration_each.size() ? o.acceleration_each[k] : o.acceleration;
    const double fj = o.jerk * (o.jerk_each.size() ? o.jerk_each[k] : 1.0);
    const ProfileLimits lim{l.qd_max * fv, l.qdd_max * fa, l.qddd_max * fa * fj};
    axes_.push_back(Profile::rest_to_rest(kind, q_target[k] - q_start[k], lim));
    if (axes_.back().duration() > duration_) {
      duration_ = axes_.back().duration();
      leading_ = k;
    }
  }
  for (Profile& p : axes_) p.stretch_to(duration_);
}

void PtpMotion::stretch_to(double duration) {
  if (duration <= duration_) return;
  duration_ = duration;
  for (Profile& p : axes_) p.stretch_to(duration);
}

void PtpMotion::sample(double t, JointCommand& out) const {
  for (size_t k = 0; k < axes_.size(); ++k) {
    const MotionSample s = axes_[k].sample(t);
    out.q[k] = q_start_[k] + s.p;
    out.qd[k] = s.v;
    out.qdd[k] = s.a;
  }
}

}  // namespace rds
