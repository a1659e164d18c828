#include "sim/dynamics/state_check.hpp"

#include <cmath>
#include <sstream>

namespace rds {
namespace {

std::string where(const RobotModel& model, int axis, double time) {
  std::ostringstream os;
  os << "axis " << model.joint_names[axis] << " at t = " << time << " s: ";
  return os.str();
}

}  // namespace

std::string check_joint_inputs(const RobotModel& model, const VecX& q, const VecX& qd, const VecX& qdd,
                               const VecX& tau) {
  using B = InputBounds;
  // What each input is checked against (runs in every step: the text is made only on a failure).
  enum Kind { Q, Qd, Qdd, Tau };
  struct Input {
    const char* name;
    const VecX* v;
    const char* unit;
    const char* against;
  };
  const Input inputs[] = {{"q", &q, "rad", "the input bound"},
                          {"qd", &qd, "rad/s", "10 × its velocity limit"},
                          {"qdd", &qdd, "rad/s²", "1000 × its acceleration limit"},
                          {"tau", &tau, "N·m", "1000 × its drive's peak |i|·τ_max"}};
  auto bound = [&](Kind k, int i) {
    const JointLimits& l = model.limits[i];
    const DriveParams& d = model.drives[i];
    return k == Q     ? B::q
           : k == Qd  ? B::qd_over_limit * l.qd_max
           : k == Qdd ? B::qdd_over_limit * l.qdd_max
                      : B::tau_over_peak * d.abs_ratio() * d.motor_torque_max;
  };
  for (int k = Q; k <= Tau; ++k) {
    const Input& in = inputs[k];
    if (in.v->size() == 0) continue;
    if (in.v->size() != model.nq)
      return std::string(in.name) + ": needs " + std::to_string(model.nq) + " values, got " +
             std::to_string(in.v->size());
    for (int i = 0; i < model.nq; ++i) {
      const double x = (*in.v)[i], b = bound(static_cast<Kind>(k), i);
      if (std::isfinite(x) && std::fabs(x) <= b) continue;
      std::ostringstream os;
      os << in.name << ": axis " << model.joint_names[i] << " = " << x << " " << in.unit << " is beyond "
         << in.against << " (" << b << " " << in.unit << ")";
      return os.str();
    }
  }
  return {};
}

std::string check_wrench(const Vec6& w) {
  if (w.allFinite() && w.head<3>().norm() <= InputBounds::wrench && w.tail<3>().norm() <= InputBounds::wrench)
    return {};
  return "the wrench must be finite with |f| ≤ 1e6 N and |m| ≤ 1e6 N·m";
}

Status check_step_input(const RobotModel& model, const VecX& q, const VecX& qd, const VecX& tau, double dt,
                        double time, std::string& message) {
  const auto n = model.nq;
  if (q.size() != n || qd.size() != n || tau.size() != n) {
    message = "state or torque vector has the wrong size (expected " + std::to_string(n) + ")";
    return Status::InvalidInput;
  }
  if (!(dt > 0) || !std::isfinite(dt)) {
    message = "time step must be a positive finite number of seconds";
    return Status::InvalidInput;
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(tau[i])) {
      message = where(model, i, time) + "drive torque is not finite";
      return Status::InvalidInput;
    }
  }
  if (check_state(model, q, qd, time, message) != Status::Ok) return Status::InvalidInput;
  // (torques are clipped to the motors' limits by the step; forward dynamics callers check theirs)
  if (std::string bad = check_joint_inputs(model, q, VecX(), VecX(), VecX()); !bad.empty()) {
    message = "at t = " + std::to_string(time) + " s: " + bad;
    return Status::InvalidInput;
  }
  return Status::Ok;
}

Status check_state(const RobotModel& model, const VecX& q, const VecX& qd, double time,
                   std::string& message) {
  for (int i = 0; i < model.nq; ++i) {
    if (!std::isfinite(q[i]) || !std::isfinite(qd[i])) {
      message = where(model, i, time) + "joint position or speed is not finite (the simulation diverged)";
      return Status::NonFinite;
    }
    const double limit = model.limits[i].qd_max;
    if (std::fabs(qd[i]) > 10 * limit) {
      std::ostringstream os;
      os << where(model, i, time) << "joint speed " << qd[i] << " rad/s exceeds 10 × its limit (" << limit
         << " rad/s): the simulation diverged";
      message = os.str();
      return Status::Diverged;
    }
  }
  return Status::Ok;
}

uint64_t limit_mask(const RobotModel& model, const VecX& q, double tol) {
  uint64_t mask = 0;
  for (int i = 0; i < model.nq; ++i)
    if (q[i] <= model.limits[i].q_min + tol || q[i] >= model.limits[i].q_max - tol) mask |= uint64_t{1} << i;
  return mask;
}

}  // namespace rds
