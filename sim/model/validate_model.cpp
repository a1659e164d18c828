#include "sim/model/validate_model.hpp"

#include <cmath>
#include <cstdio>

#include <Eigen/Eigenvalues>

#include "sim/core/input_text.hpp"
#include "sim/model/validate_inertia.hpp"

namespace rds {
namespace {

using B = MachineBounds;

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// Nothing when lo < x ≤ hi (lo ≤ x with closed_lo); the text in file units (x·scale).
Problem range(const std::string& field, double x, double lo, double hi, const char* unit, double scale = 1,
              bool closed_lo = false) {
  if (std::isfinite(x) && (closed_lo ? x >= lo : x > lo) && x <= hi) return std::nullopt;
  return FieldProblem{field, std::string("must be in ") + (closed_lo ? "[" : "(") + num(lo * scale) + ", " +
                                 num(hi * scale) + "]" + (*unit ? " " : "") + unit + ", got " +
                                 num(x * scale)};
}

Problem magnitude(const std::string& field, double x, double hi, const char* unit, double scale = 1) {
  return range(field, x, -hi, hi, unit, scale, true);
}

Problem vec_within(const std::string& field, const Vec3& v, double hi, const char* unit) {
  if (v.allFinite() && v.stableNorm() <= hi) return std::nullopt;  // (stableNorm: 1e300 is not inf)
  return FieldProblem{field, "must be at most " + num(hi) + " " + unit + " long, got " + num(v.stableNorm())};
}

Problem check_limits(const std::string& at, const JointLimits& l) {
  Problem e;
  const std::string pos = at + "/position_deg";
  if ((e = magnitude(pos + "/0", l.q_min, B::position, "deg", kRadToDeg))) return e;
  if ((e = magnitude(pos + "/1", l.q_max, B::position, "deg", kRadToDeg))) return e;
  if (!(l.q_min < l.q_max))
    return FieldProblem{
        pos, "min must be < max, got [" + num(l.q_min * kRadToDeg) + ", " + num(l.q_max * kRadToDeg) + "]"};
  if ((e = range(at + "/velocity_deg_s", l.qd_max, B::velocity_min, B::velocity, "deg/s", kRadToDeg, true)))
    return e;
  if ((e = range(at + "/acceleration_deg_s2", l.qdd_max, B::accel_min, B::accel, "deg/s²", kRadToDeg, true)))
    return e;
  return range(at + "/jerk_deg_s3", l.qddd_max, B::jerk_min, B::jerk, "deg/s³", kRadToDeg, true);
}

Problem check_link(const std::string& at, const LinkInertial& L) {
  Problem e;
  if ((e = range(at + "/mass_kg", L.mass, B::mass_min, B::mass, "kg", 1, true))) return e;
  if ((e = vec_within(at + "/com_m", L.com, B::length, "m"))) return e;
  const std::string in = at + "/inertia_kgm2";
  if (!L.inertia.allFinite() || L.inertia.cwiseAbs().maxCoeff() > B::inertia)
    return FieldProblem{in, "every entry must be finite and at most " + num(B::inertia) + " kg·m²"};
  if (auto bad = check_positive_definite(L.inertia)) return FieldProblem{in, *bad};
  const Vec3 m = Eigen::SelfAdjointEigenSolver<Mat3>(L.inertia).eigenvalues();
  if (m[0] < B::inertia_min)
    return FieldProblem{
        in, "the smallest principal moment must be ≥ " + num(B::inertia_min) + " kg·m², got " + num(m[0])};
  if (L.triangle_waiver.empty())
    if (auto bad = check_triangle_inequality(L.inertia)) return FieldProblem{in, *bad};
  return e;
}

Problem check_drive(const std::string& at, const DriveParams& d) {
  Problem e;
  if (!(std::isfinite(d.gear_ratio) && d.abs_ratio() >= B::gear_min && d.abs_ratio() <= B::gear))
    return FieldProblem{at + "/gear_ratio",
                        "its magnitude must be in [" + num(B::gear_min) + ", " + num(B::gear) +
                            "] (the sign gives the direction of motor rotation), got " + num(d.gear_ratio)};
  if ((e = range(at + "/motor_inertia_kgm2", d.motor_inertia, 0, B::motor_inertia, "kg·m²", 1, true)))
    return e;
  if ((e = range(at + "/viscous_friction_motor_Nms_per_rad", d.viscous_friction, 0, B::friction, "N·m·s/rad",
                 1, true)))
    return e;
  const std::string c = at + "/coulomb_friction_motor_Nm";
  if ((e = range(c + "/positive", d.coulomb_positive, 0, B::friction, "N·m", 1, true))) return e;
  if ((e = range(c + "/negative", d.coulomb_negative, -B::friction, 0, "N·m", 1, true))) return e;
  if ((e = range(at + "/motor_torque_max_Nm", d.motor_torque_max, B::torque_min, B::torque, "N·m", 1, true)))
    return e;
  return range(at + "/current_time_constant_s", d.current_time_constant, B::time_constant_min,
               B::time_constant, "s", 1, true);
}

Problem check_control(const std::string& at, const AxisControl& c) {
  Problem e;
  if (c.zeta && (e = range(at + "/zeta", *c.zeta, B::zeta_min, 1, "", 1, true))) return e;
  if (c.n_T && (e = range(at + "/n_T", *c.n_T, 0.5, B::n_T, ""))) return e;
  if (c.s_p && (e = range(at + "/s_p_per_s", *c.s_p, 0, B::s_p, "1/s"))) return e;
  if (!c.has_gains) return e;
  const std::string g = at + "/gains";
  if ((e = range(g + "/K_PP_per_s", c.K_PP, 0, B::gain, "1/s"))) return e;
  if ((e = range(g + "/K_P_Nms_per_rad", c.K_P, 0, B::gain, "N·m·s/rad"))) return e;
  return range(g + "/K_I_per_s", c.K_I, 0, B::gain, "1/s");
}

Problem within_limits(const std::string& at, const RobotModel& m, const VecX& q) {
  if (q.size() != m.nq) return FieldProblem{at, "needs " + std::to_string(m.nq) + " joint values"};
  for (int i = 0; i < m.nq; ++i) {
    const JointLimits& l = m.limits[i];
    if (std::isfinite(q[i]) && q[i] >= l.q_min && q[i] <= l.q_max) continue;
    return FieldProblem{at + "/" + std::to_string(i),
                        "joint " + m.joint_names[i] + " = " + num(q[i] * kRadToDeg) +
                            " deg is outside its position limits [" + num(l.q_min * kRadToDeg) + ", " +
                            num(l.q_max * kRadToDeg) + "] deg"};
  }
  return std::nullopt;
}

Problem check_frame(const std::string& at, const Iso3& X, double offset) {
  const Mat3 R = X.linear();
  if (!X.matrix().allFinite() || (R.transpose() * R - Mat3::Identity()).norm() > 1e-9)
    return FieldProblem{at, "must be a finite rigid transform"};
  return vec_within(at + "/xyz_m", X.translation(), offset, "m");
}

}  // namespace

Problem validate_cycle(const char* field, double s) {
  return range(field, s, 0, B::cycle, "s (0: continuous)", 1, true);
}

Problem validate_model(const RobotModel& m) {
  Problem e;
  if (m.name.empty()) return FieldProblem{"/name", "must not be empty"};
  if (m.nq < 1 || m.nq > B::max_joints)
    return FieldProblem{
        "/joints", "needs 1 to " + std::to_string(B::max_joints) + " joints, got " + std::to_string(m.nq)};
  const size_t n = static_cast<size_t>(m.nq);
  if (m.joint_names.size() != n || m.dh.size() != n || m.limits.size() != n || m.links.size() != n ||
      m.drives.size() != n || m.control.size() != n || m.parents.size() != n)
    return FieldProblem{"/joints",
                        "every joint needs its name, DH row, limits, link, drive and control data"};
  if ((e = vec_within("/gravity_mps2", m.gravity, B::gravity, "m/s²"))) return e;
  if ((e = check_frame("/kinematics/base", m.base, B::base_offset))) return e;
  if ((e = check_frame("/kinematics/tool", m.tool, B::length))) return e;
  for (int i = 0; i < m.nq; ++i) {
    const std::string at = "/joints/" + std::to_string(i);
    if (m.joint_names[i].empty()) return FieldProblem{at + "/name", "must not be empty"};
    for (int k = 0; k < i; ++k)
      if (m.joint_names[k] == m.joint_names[i])
        return FieldProblem{at + "/name", "duplicate joint name " + quoted_value(m.joint_names[i])};
    if (m.parents[i] != i - 1)
      return FieldProblem{at, "RDS models serial chains: the parent must be joint i - 1"};
    const DhParams& dh = m.dh[i];
    if ((e = magnitude(at + "/dh/a_m", dh.a, B::length, "m"))) return e;
    if ((e = magnitude(at + "/dh/d_m", dh.d, B::length, "m"))) return e;
    if ((e = magnitude(at + "/dh/alpha_deg", dh.alpha, B::angle, "deg", kRadToDeg))) return e;
    if ((e = magnitude(at + "/dh/theta_offset_deg", dh.theta_offset, B::angle, "deg", kRadToDeg))) return e;
    if ((e = check_limits(at + "/limits", m.limits[i]))) return e;
    if ((e = check_link(at + "/link", m.links[i]))) return e;
    if ((e = check_drive(at + "/drive", m.drives[i]))) return e;
    if ((e = check_control(at + "/control", m.control[i]))) return e;
  }
  if ((e = within_limits("/home_deg", m, m.home))) return e;
  for (const auto& [name, q] : m.poses) {
    if (name.empty()) return FieldProblem{"/poses_deg", "a pose name must not be empty"};
    if ((e = within_limits("/poses_deg/" + name, m, q))) return e;
  }
  if ((e = validate_cycle("/controller/position_cycle_s", m.position_cycle))) return e;
  return validate_cycle("/controller/speed_cycle_s", m.speed_cycle);
}

}  // namespace rds
