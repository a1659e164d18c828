#include "sim/rcs/validate_motion.hpp"

#include <cmath>
#include <sstream>

namespace rds {
namespace {

using Problem = std::optional<FieldProblem>;

// Nothing when lo < x ≤ hi (finite); shown in user units (x·scale).
Problem in_range(const char* field, double x, double lo, double hi, const char* unit, double scale = 1) {
  if (std::isfinite(x) && x > lo && x <= hi) return std::nullopt;
  std::ostringstream s;
  s << "must be in (" << lo * scale << ", " << hi * scale << "] " << unit << " (got " << x * scale << ")";
  return FieldProblem{field, s.str()};
}

Problem check_target(const RobotModel& model, const Target& t, const std::string& where) {
  // A target is one of joints_deg / pose at the motion level ("" where) or inside "via".
  const std::string prefix = where.empty() ? "" : where + "/";
  if (!t.q && !t.X_WT)
    return FieldProblem{where.empty() ? "pose" : where, "missing: give joints_deg or pose"};
  if (t.q && (t.q->size() != model.nq || !t.q->allFinite()))
    return FieldProblem{prefix + "joints_deg", "needs " + std::to_string(model.nq) + " finite values"};
  if (t.X_WT && !t.X_WT->matrix().allFinite()) return FieldProblem{prefix + "pose", "not finite"};
  if (t.status && (*t.status < 0 || *t.status > 7))
    return FieldProblem{prefix + "pose/status", "must be 0..7"};
  if (t.turn && (*t.turn < 0 || *t.turn >= (1 << model.nq)))
    return FieldProblem{prefix + "pose/turn", "must be 0.." + std::to_string((1 << model.nq) - 1)};
  return std::nullopt;
}

Problem check_approx(const Approx& a, MotionType type) {
  const int given = !!a.dis_m + !!a.vel_fraction + !!a.ori_rad + !!a.ptp_fraction;
  if (given == 0) return std::nullopt;
  if (given > 1) return FieldProblem{"approx", "give one criterion: dis_m, vel_pct, ori_deg or ptp_pct"};
  if (type == MotionType::Wait) return FieldProblem{"approx", "a WAIT has no fly-by"};
  if (type == MotionType::Ptp && !a.ptp_fraction)
    return FieldProblem{"approx", "a PTP flies by with ptp_pct (C_PTP)"};
  if (type != MotionType::Ptp && a.ptp_fraction)
    return FieldProblem{"approx/ptp_pct", "is for PTP; LIN/CIRC take dis_m, vel_pct or ori_deg"};
  if (a.dis_m) return in_range("approx/dis_m", *a.dis_m, 0, SpeedRanges::dis_max, "m");
  if (a.vel_fraction) return in_range("approx/vel_pct", *a.vel_fraction, 0, 1, "%", 100);
  if (a.ori_rad) return in_range("approx/ori_deg", *a.ori_rad, 0, kPi, "°", kRadToDeg);
  return in_range("approx/ptp_pct", *a.ptp_fraction, 0, 1, "%", 100);
}

}  // namespace

Problem validate_speeds(const MotionSpeeds& s, MotionType type) {
  using R = SpeedRanges;
  Problem e;
  if (type == MotionType::Ptp) {
    if ((e = in_range("vel_axis_pct", s.vel_axis, 0, 1, "%", 100))) return e;
    if ((e = in_range("acc_axis_pct", s.acc_axis, 0, 1, "%", 100))) return e;
    if ((e = in_range("jerk_axis_pct", s.jerk_axis, 0, 1, "%", 100))) return e;
    for (const auto& [each, field] :
         {std::pair{&s.vel_axis_each, "vel_axis_pct"}, std::pair{&s.acc_axis_each, "acc_axis_pct"},
          std::pair{&s.jerk_axis_each, "jerk_axis_pct"}})
      for (Eigen::Index k = 0; k < each->size(); ++k)
        if ((e = in_range(field, (*each)[k], 0, 1, "%", 100))) {
          e->field += "/" + std::to_string(k);
          return e;
        }
    return e;
  }
  if ((e = in_range("vel_cp", s.vel_cp, 0, R::vel_cp_max, "m/s"))) return e;
  if ((e = in_range("acc_cp", s.acc_cp, 0, R::acc_cp_max, "m/s²"))) return e;
  if ((e = in_range("jerk_cp", s.jerk_cp, 0, R::jerk_cp_max, "m/s³"))) return e;
  if ((e = in_range("vel_ori_deg", s.vel_ori, 0, R::vel_ori_max, "°/s", kRadToDeg))) return e;
  if ((e = in_range("acc_ori_deg", s.acc_ori, 0, R::acc_ori_max, "°/s²", kRadToDeg))) return e;
  return in_range("jerk_ori_deg", s.jerk_ori, 0, R::jerk_ori_max, "°/s³", kRadToDeg);
}

Problem validate_motion(const RobotModel& model, const MotionSpec& spec) {
  Problem e;
  if (spec.type == MotionType::Wait) {
    if (std::isfinite(spec.wait_s) && spec.wait_s >= 0 && spec.wait_s <= SpeedRanges::wait_max) return e;
    std::ostringstream s;
    s << "must be in [0, " << SpeedRanges::wait_max << "] s (got " << spec.wait_s << ")";
    return FieldProblem{"s", s.str()};
  }
  if ((e = check_target(model, spec.target, ""))) return e;
  if (spec.type == MotionType::Circ && (e = check_target(model, spec.via, "via"))) return e;
  for (const auto& [each, field] : {std::pair{&spec.speeds.vel_axis_each, "vel_axis_pct"},
                                    std::pair{&spec.speeds.acc_axis_each, "acc_axis_pct"},
                                    std::pair{&spec.speeds.jerk_axis_each, "jerk_axis_pct"}})
    if (each->size() != 0 && each->size() != model.nq)
      return FieldProblem{field, "needs one value or " + std::to_string(model.nq) + " (one per axis)"};
  if ((e = validate_speeds(spec.speeds, spec.type))) return e;
  return check_approx(spec.approx, spec.type);
}

Problem validate_settings(const PlannerSettings& s) {
  Problem e;
  if (!(s.ipo_cycle >= 1e-4 && s.ipo_cycle <= 1.0))  // finer than 0.1 ms is no controller's IPO cycle
    return FieldProblem{"ipo_cycle_s", "must be in [0.0001, 1] s (got " + std::to_string(s.ipo_cycle) + ")"};
  if ((e = in_range("override_pct", s.override_speed, 0, 1, "%", 100))) return e;
  return in_range("acc_override_pct", s.override_acc, 0, 1, "%", 100);
}

}  // namespace rds
