#pragma once
// ClosedLoop: the cascade controller driving a dynamics backend, one dynamics substep per call. It watches
// each axis's following error against a limit (a controller's "following error" machine datum), so unstable
// gains or an overloaded axis end the run with the axis and the time instead of a NaN blow-up.
#include <string>

#include "sim/control/cascade.hpp"
#include "sim/dynamics/dynamics.hpp"

namespace rds {

class ClosedLoop {
 public:
  // following_error_max: (nq) [rad]; the run stops with Status::FollowingError when |q_cmd − q| exceeds it.
  ClosedLoop(RobotModelPtr model, Dynamics& dynamics, CascadeParams params, RobotState initial,
             VecX following_error_max);

  // Advances by dt (one controller update + one dynamics step). On an error the state stays as it was.
  Status step(const VecX& q_cmd, const VecX& qd_cmd, double dt, const VecX* tau_ff = nullptr);

  const RobotState& state() const { return state_; }
  const CascadeOutput& output() const { return out_; }
  const CascadeState& controller() const { return ctrl_; }
  const std::string& error_message() const { return message_; }

 private:
  RobotModelPtr model_;
  Dynamics& dynamics_;
  CascadeParams params_;
  CascadeState ctrl_, saved_;  // saved_: rolled back to when a step fails
  CascadeOutput out_;
  RobotState state_, next_;
  VecX following_error_max_;
  std::string message_;
};

}  // namespace rds
