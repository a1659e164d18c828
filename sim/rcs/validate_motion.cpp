#include "sim/rcs/validate_motion.hpp"

#include <cmath>
#include <sstream>

#include "sim/rcs/messages.hpp"

namespace rds {
namespace {

// Nothing when lo ≤ x ≤ hi (finite); shown in user units (x·scale).
Problem in_range(const char* field, double x, double lo, double hi, const char* unit, double scale = 1) {
  if (std::isfinite(x) && x >= lo && x <= hi) return std::nullopt;
  std::ostringstream s;
  s << "must be in [" << lo * scale << ", " << hi * scale << "] " << unit << " (got " << x * scale << ")";
  return FieldProblem{field, s.str()};
}

Problem check_target(const RobotModel& model, const Target& t, const std::string& where) {
  // A target is one of joints_deg / pose at the motion level ("" where) or inside "via".
  const std::string prefix = where.empty() ? "" : where + "/";
  if (!t.q && !t.X_WT)
    return FieldProblem{where.empty() ? "pose" : where, "missing: give joints_deg or pose"};
  if (t.q && (t.q->size() != model.nq || !t.q->allFinite()))
    return FieldProblem{prefix + "joints_deg", "needs " + std::to_string(model.nq) + " finite values"};
  if (t.X_WT) {
    const Mat3 R = t.X_WT->linear();
    if (!t.X_WT->matrix().allFinite() || (R.transpose() * R - Mat3::Identity()).norm() > 1e-6)
      return FieldProblem{prefix + "pose", "must be a finite rigid transform"};
    if (t.X_WT->translation().norm() > SpeedRanges::target_max)
      return FieldProblem{prefix + "pose/xyz_m",
                          format_text("must lie within %g m of the world origin (got %.4g m)",
                                      SpeedRanges::target_max, t.X_WT->translation().norm())};
  }
  if (t.status && (*t.status < 0 || *t.status > 7))
    return FieldProblem{prefix + "pose/status", "must be 0..7"};
  if (t.turn && (*t.turn < 0 || *t.turn > max_turn(model.nq)))
    return FieldProblem{prefix + "pose/turn", "must be 0.." + std::to_string(max_turn(model.nq))};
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
  using R = SpeedRanges;
  if (a.dis_m) return in_range("approx/dis_m", *a.dis_m, R::dis_min, R::dis_max, "m");
  if (a.vel_fraction) return in_range("approx/vel_pct", *a.vel_fraction, R::fraction_min, 1, "%", 100);
  if (a.ori_rad) return in_range("approx/ori_deg", *a.ori_rad, R::ori_min, kPi, "°", kRadToDeg);
  return in_range("approx/ptp_pct", *a.ptp_fraction, R::fraction_min, 1, "%", 100);
}

}  // namespace

Problem validate_speeds(const MotionSpeeds& s, MotionType type) {
  using R = SpeedRanges;
  Problem e;
  if (type == MotionType::Ptp) {
    if ((e = in_range("vel_axis_pct", s.vel_axis, R::fraction_min, 1, "%", 100))) return e;
    if ((e = in_range("acc_axis_pct", s.acc_axis, R::fraction_min, 1, "%", 100))) return e;
    if ((e = in_range("jerk_axis_pct", s.jerk_axis, R::fraction_min, 1, "%", 100))) return e;
    for (const auto& [each, field] :
         {std::pair{&s.vel_axis_each, "vel_axis_pct"}, std::pair{&s.acc_axis_each, "acc_axis_pct"},
          std::pair{&s.jerk_axis_each, "jerk_axis_pct"}})
      for (Eigen::Index k = 0; k < each->size(); ++k)
        if ((e = in_range(field, (*each)[k], R::fraction_min, 1, "%", 100))) {
          e->field += "/" + std::to_string(k);
          return e;
        }
    return e;
  }
  if ((e = in_range("vel_cp", s.vel_cp, R::vel_cp_min, R::vel_cp_max, "m/s"))) return e;
  if ((e = in_range("acc_cp", s.acc_cp, R::acc_cp_min, R::acc_cp_max, "m/s²"))) return e;
  if ((e = in_range("jerk_cp", s.jerk_cp, R::jerk_cp_min, R::jerk_cp_max, "m/s³"))) return e;
  if ((e = in_range("vel_ori_deg", s.vel_ori, R::vel_ori_min, R::vel_ori_max, "°/s", kRadToDeg))) return e;
  if ((e = in_range("acc_ori_deg", s.acc_ori, R::acc_ori_min, R::acc_ori_max, "°/s²", kRadToDeg))) return e;
  return in_range("jerk_ori_deg", s.jerk_ori, R::jerk_ori_min, R::jerk_ori_max, "°/s³", kRadToDeg);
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
  using R = SpeedRanges;
  Problem e;
  // Finer than 0.1 ms is no controller's IPO cycle.
  if ((e = in_range("ipo_cycle_s", s.ipo_cycle, R::ipo_min, R::ipo_max, "s"))) return e;
  if ((e = in_range("override_pct", s.override_speed, R::fraction_min, 1, "%", 100))) return e;
  if ((e = in_range("acc_override_pct", s.override_acc, R::fraction_min, 1, "%", 100))) return e;
  for (const auto& [field, v] : {std::pair{"max_motion_cycles", s.max_motion_cycles},
                                 std::pair{"max_queued_cycles", s.max_queued_cycles}})
    if (v < 1 || v > R::budget_max)
      return FieldProblem{
          field, "must be in [1, " + std::to_string(R::budget_max) + "] (got " + std::to_string(v) + ")"};
  if (s.lookahead_depth < 0 || s.lookahead_depth > PlannerSettings::kMaxLookaheadDepth)
    return FieldProblem{"lookahead_depth", "must be in [0, " +
                                               std::to_string(PlannerSettings::kMaxLookaheadDepth) +
                                               "] (got " + std::to_string(s.lookahead_depth) + ")"};
  if (s.max_queued_cycles < s.max_motion_cycles)
    return FieldProblem{"max_queued_cycles",
                        "must be ≥ max_motion_cycles (" + std::to_string(s.max_motion_cycles) + ")"};
  return e;
}

long long max_turn(int nq) {
  return nq >= 31 ? 0x7fffffffLL : (1LL << nq) - 1;
}

}  // namespace rds
