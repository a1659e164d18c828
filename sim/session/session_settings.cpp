// The modal services of a session: what SET_NEXT_TARGET(id, target) builds its motion from (motion and target
// type, speeds, planner, fly-by), and the point accuracy of exact stops. Each checks its arguments the way a
// program's fields are checked (sim/rcs/validate_motion) and changes nothing when they are wrong.
#include <cmath>

#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/rcs/validate_motion.hpp"
#include "sim/session/session.hpp"

namespace rds {
namespace {

// "" when x is finite and in (0, hi].
std::string positive_up_to(const char* service, double x, double hi, const char* unit) {
  if (std::isfinite(x) && x > 0 && x <= hi) return {};
  return std::string(service) + ": must be in (0, " + format_text("%g", hi) + "] " + unit + " (got " +
         format_text("%g", x) + ")";
}

}  // namespace

RrsStatus Session::set_positive(const char* service, double x, double hi, const char* unit, double& field) {
  if (auto bad = wrong_state(service, Needs::Session)) return *bad;
  if (const std::string bad = positive_up_to(service, x, hi, unit); !bad.empty())
    return fail(RrsStatus::InvalidArgument, bad);
  field = x;
  return RrsStatus::Ok;
}

RrsStatus Session::select_motion_type(MotionType type) {
  if (auto bad = wrong_state("SELECT_MOTION_TYPE", Needs::Session)) return *bad;
  if (type != MotionType::Ptp && type != MotionType::Lin && type != MotionType::Circ)
    return fail(RrsStatus::InvalidArgument, "SELECT_MOTION_TYPE: PTP, LIN or CIRC");
  modal_.type = type;
  circ_via_.reset();
  return RrsStatus::Ok;
}

RrsStatus Session::select_planner(ProfileKind planner) {
  if (auto bad = wrong_state("SELECT_PLANNER", Needs::Session)) return *bad;
  if (planner != ProfileKind::Smooth && planner != ProfileKind::Ramp)
    return fail(RrsStatus::InvalidArgument, "SELECT_PLANNER: smooth or ramp");
  modal_.speeds.planner = planner;
  return RrsStatus::Ok;
}

RrsStatus Session::set_cartesian_position_speed(double v) {
  return set_positive("SET_CARTESIAN_POSITION_SPEED", v, SpeedRanges::vel_cp_max, "m/s",
                      modal_.speeds.vel_cp);
}
RrsStatus Session::set_cartesian_position_acceleration(double a) {
  return set_positive("SET_CARTESIAN_POSITION_ACCELERATION", a, SpeedRanges::acc_cp_max, "m/s²",
                      modal_.speeds.acc_cp);
}
RrsStatus Session::set_cartesian_orientation_speed(double w) {
  return set_positive("SET_CARTESIAN_ORIENTATION_SPEED", w, SpeedRanges::vel_ori_max, "rad/s",
                      modal_.speeds.vel_ori);
}
RrsStatus Session::set_joint_speed_fraction(double f) {
  const RrsStatus st = set_positive("SET_JOINT_SPEEDS", f, 1.0, "of the limit", modal_.speeds.vel_axis);
  if (st == RrsStatus::Ok) modal_.speeds.vel_axis_each.resize(0);  // one value for all axes again
  return st;
}
RrsStatus Session::set_joint_acceleration_fraction(double f) {
  const RrsStatus st =
      set_positive("SET_JOINT_ACCELERATIONS", f, 1.0, "of the limit", modal_.speeds.acc_axis);
  if (st == RrsStatus::Ok) modal_.speeds.acc_axis_each.resize(0);
  return st;
}

RrsStatus Session::set_joint_fractions(const char* service, const VecX& f, VecX MotionSpeeds::*each) {
  if (auto bad = wrong_state(service, Needs::Session)) return *bad;
  MotionSpec probe = modal_;  // checked as a program's per-axis vel/acc/jerk_axis_pct
  probe.type = MotionType::Ptp;
  probe.target.q = model_->home;
  probe.speeds.*each = f;
  if (auto bad = validate_motion(*model_, probe))
    return fail(RrsStatus::InvalidArgument, std::string(service) + ": " + bad->text());
  modal_.speeds = probe.speeds;
  return RrsStatus::Ok;
}

RrsStatus Session::set_joint_speeds(const VecX& f) {
  return set_joint_fractions("SET_JOINT_SPEEDS", f, &MotionSpeeds::vel_axis_each);
}
RrsStatus Session::set_joint_accelerations(const VecX& f) {
  return set_joint_fractions("SET_JOINT_ACCELERATIONS", f, &MotionSpeeds::acc_axis_each);
}
RrsStatus Session::set_joint_jerks(const VecX& f) {
  return set_joint_fractions("SET_JOINT_JERKS", f, &MotionSpeeds::jerk_axis_each);
}

RrsStatus Session::set_override_speed(double f) {
  const RrsStatus st =
      set_positive("SET_OVERRIDE_SPEED", f, 1.0, "(fraction)", options_.planner.override_speed);
  if (st == RrsStatus::Ok && interpolator_) interpolator_->set_override_speed(f);
  return st;
}

RrsStatus Session::select_flyby_mode(bool on) {
  if (auto bad = wrong_state("SELECT_FLYBY_MODE", Needs::Session)) return *bad;
  flyby_on_ = on;
  return RrsStatus::Ok;
}

RrsStatus Session::set_flyby_criterion(const Approx& c) {
  if (auto bad = wrong_state("SELECT_FLYBY_CRITERIA", Needs::Session)) return *bad;
  MotionSpec probe = modal_;  // checked like a program's approx (one criterion, its range)
  probe.type = c.ptp_fraction ? MotionType::Ptp : MotionType::Lin;
  probe.target.q = model_->home;
  probe.approx = c;
  if (!c.any()) return fail(RrsStatus::InvalidArgument, "SELECT_FLYBY_CRITERIA: no criterion given");
  if (auto bad = validate_motion(*model_, probe))
    return fail(RrsStatus::InvalidArgument, "SELECT_FLYBY_CRITERIA: " + bad->text());
  if (c.ptp_fraction)
    criterion_.ptp_fraction = c.ptp_fraction;
  else
    criterion_ = Approx{c.dis_m, c.vel_fraction, c.ori_rad, criterion_.ptp_fraction};
  return RrsStatus::Ok;
}

RrsStatus Session::cancel_flyby_criteria() {
  if (auto bad = wrong_state("CANCEL_FLYBY_CRITERIA", Needs::Session)) return *bad;
  criterion_ = {};
  return RrsStatus::Ok;
}

RrsStatus Session::select_target_type(TargetType type, const Target& position) {
  if (auto bad = wrong_state("SELECT_TARGET_TYPE", Needs::Session)) return *bad;
  switch (type) {
    case TargetType::AsGiven:
    case TargetType::Joint:
    case TargetType::Cartesian:
      target_type_ = type;
      return RrsStatus::Ok;
    case TargetType::CircVia: {
      MotionSpec probe = modal_;  // the auxiliary point is checked as a program's CIRC via
      probe.type = MotionType::Circ;
      probe.target.q = model_->home;
      probe.via = position;
      if (!position.q && !position.X_WT)
        return fail(RrsStatus::InvalidArgument,
                    "SELECT_TARGET_TYPE: the CIRC auxiliary point needs a position");
      if (auto bad = validate_motion(*model_, probe))
        return fail(RrsStatus::InvalidArgument, "SELECT_TARGET_TYPE: " + bad->text());
      circ_via_ = position;
      return RrsStatus::Ok;
    }
  }
  return fail(RrsStatus::InvalidArgument,
              "SELECT_TARGET_TYPE: 0 (as given), 1 (joint), 2 (Cartesian) or 3 (CIRC auxiliary point)");
}

RrsStatus Session::select_point_accuracy(PointAccuracy a) {
  if (auto bad = wrong_state("SELECT_POINT_ACCURACY", Needs::Session)) return *bad;
  if (a != PointAccuracy::Ipo && a != PointAccuracy::Coarse && a != PointAccuracy::Fine)
    return fail(RrsStatus::InvalidArgument, "SELECT_POINT_ACCURACY: 0 (IPO end), 1 (coarse) or 2 (fine)");
  accuracy_ = a;
  return RrsStatus::Ok;
}

RrsStatus Session::set_point_accuracy_parameter(PointAccuracy a, double window) {
  if (a != PointAccuracy::Coarse && a != PointAccuracy::Fine)
    return fail(RrsStatus::InvalidArgument,
                "SET_POINT_ACCURACY_PARAMETER: a window for 1 (coarse) or 2 (fine)");
  return set_positive("SET_POINT_ACCURACY_PARAMETER", window, 0.1, "rad", window_[static_cast<int>(a)]);
}

RrsStatus Session::set_next_target(int target_id, const Target& given) {
  if (auto bad = wrong_state("SET_NEXT_TARGET", Needs::Position)) return *bad;
  Target target = given;
  if (target_type_ == TargetType::Joint) {
    if (!given.q)
      return fail(RrsStatus::InvalidArgument, "SET_NEXT_TARGET: the target type is joint: no joints");
    target.X_WT.reset();
  } else if (target_type_ == TargetType::Cartesian && given.q) {
    if (given.q->size() != model_->nq || !given.q->allFinite())
      return fail(RrsStatus::InvalidArgument,
                  "SET_NEXT_TARGET: joints: needs " + std::to_string(model_->nq) + " finite values");
    target.X_WT = tcp_in_world(*model_, *given.q);  // the pose, reached in the joints' configuration
    target.status = ik_.status_bits(*given.q);
    target.turn = ik_.turn_bits(*given.q);
    target.q.reset();
  }
  if (modal_.type == MotionType::Circ && !circ_via_) {  // the auxiliary point comes first
    if (!target.q && !target.X_WT) return fail(RrsStatus::InvalidArgument, "SET_NEXT_TARGET: no target");
    circ_via_ = target;
    return RrsStatus::Ok;
  }
  MotionSpec m = modal_;
  m.id = target_id;
  m.target = target;
  if (circ_via_) m.via = *circ_via_;
  circ_via_.reset();  // refused or not, the next CIRC starts with its auxiliary point again
  m.approx = {};
  if (flyby_on_) {  // the criterion that fits the motion type: C_PTP for PTP, the Cartesian one otherwise
    if (m.type == MotionType::Ptp)
      m.approx.ptp_fraction = criterion_.ptp_fraction;
    else
      m.approx = Approx{criterion_.dis_m, criterion_.vel_fraction, criterion_.ori_rad, std::nullopt};
  }
  return set_next_target(m);
}

}  // namespace rds
