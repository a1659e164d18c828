#pragma once
// Checks shared by the dynamics backends: input torques and the state after a step. On failure they fill
// `message` with the axis and the time, e.g. "axis A3 at t = 1.234 s: joint speed 45.1 rad/s exceeds 10 × its
// limit (3.84 rad/s)".
#include <string>

#include "sim/core/status.hpp"
#include "sim/model/robot_model.hpp"

namespace rds {

// Input bounds of the dynamics (docs/dynamics.md): beyond them no arm's numbers mean anything and ODE's own
// asserts would fire. |q| ≤ 1000 rad; |q̇| ≤ 10 × its limit (where a simulation counts as diverged); |q̈| ≤
// 1000 × its limit; |τ| ≤ 1000 × the drive's link-side peak |i|·τ_max; a tool wrench ≤ 1e6 N and N·m.
struct InputBounds {
  static constexpr double q = 1000;               // [rad]
  static constexpr double qd_over_limit = 10;     // × qd_max
  static constexpr double qdd_over_limit = 1000;  // × qdd_max
  static constexpr double tau_over_peak = 1000;   // × |i|·τ_max
  static constexpr double wrench = 1e6;           // |f| [N], |m| [N·m]
};
// "" when fine, else what is wrong, naming the axis: "qd: axis A1 = 1e+160 rad/s is beyond 10 × its limit
// (…)". Vectors of size 0 are not checked (give only what the call has); sizes must be nq.
std::string check_joint_inputs(const RobotModel& model, const VecX& q, const VecX& qd, const VecX& qdd,
                               const VecX& tau);
std::string check_wrench(const Vec6& wrench);  // [f, m]

// InvalidInput unless tau has nq finite values, q is within InputBounds and dt is a positive finite step.
Status check_step_input(const RobotModel& model, const VecX& q, const VecX& qd, const VecX& tau, double dt,
                        double time, std::string& message);

// NonFinite for NaN/inf in q or q̇, Diverged when a joint speed exceeds 10 × its velocity limit.
Status check_state(const RobotModel& model, const VecX& q, const VecX& qd, double time, std::string& message);

// Bit i set where q_i lies on or beyond a position limit (within tol) [rad].
uint64_t limit_mask(const RobotModel& model, const VecX& q, double tol);

}  // namespace rds
