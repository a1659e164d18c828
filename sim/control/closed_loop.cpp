#include "sim/control/closed_loop.hpp"

#include <cmath>
#include <cstdio>

namespace rds {

ClosedLoop::ClosedLoop(RobotModelPtr model, Dynamics& dynamics, CascadeParams params, RobotState initial,
                       VecX following_error_max)
    : model_(std::move(model)),
      dynamics_(dynamics),
      params_(std::move(params)),
      ctrl_(model_->nq),
      out_(model_->nq),
      state_(std::move(initial)),
      following_error_max_(std::move(following_error_max)) {}

Status ClosedLoop::step(const VecX& q_cmd, const VecX& qd_cmd, double dt, const VecX* tau_ff) {
  saved_ = ctrl_;  // members, so the step allocates nothing
  cascade_update(params_, ctrl_, q_cmd, qd_cmd, state_.q, state_.qd, dt, out_, tau_ff);
  next_ = state_;
  if (const Status s = dynamics_.step(next_, out_.link_torque, dt); s != Status::Ok) {
    ctrl_ = saved_;
    message_ = dynamics_.error_message();
    return s;
  }
  for (int k = 0; k < model_->nq; ++k) {
    const double e = q_cmd[k] - next_.q[k];
    if (!(std::fabs(e) <= following_error_max_[k])) {  // also catches NaN
      char text[200];
      std::snprintf(text, sizeof text,
                    "axis %s at t = %.6g s: following error %.4g rad exceeds its limit %.4g rad "
                    "(unstable gains or an overloaded drive)",
                    model_->joint_names[k].c_str(), next_.time, e, following_error_max_[k]);
      message_ = text;
      ctrl_ = saved_;
      return Status::FollowingError;
    }
  }
  std::swap(state_, next_);
  return Status::Ok;
}

}  // namespace rds
