// The modal services of a session: what SET_NEXT_TARGET(id, target) builds its motion from (motion and target
// type, speeds, planner, fly-by), and the point accuracy of exact stops. Each checks its arguments the way a
// program's fields are checked (sim/rcs/validate_motion) and changes nothing when they are wrong.
#include <algorithm>
#include <cmath>

#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/rcs/validate_motion.hpp"
#include "sim/session/session.hpp"

namespace rds {
namespace {

// "" when x is finite and in [lo, hi] (the ranges of a program's fields: SpeedRanges).
std::string in_range(const char* service, double x, double lo, double hi, const char* unit) {
  if (std::isfinite(x) && x >= lo && x <= hi) return {};
  return std::string(service) + ": must be in [" + format_text("%g", lo) + ", " + format_text("%g", hi) +
         "] " + unit + " (got " + format_text("%g", x) + ")";
}

}  // namespace

RrsStatus Session::set_in_range(const char* service, double x, double lo, double hi, const char* unit,
                                double& field) {
  if (auto bad = wrong_state(service, Needs::Session)) return *bad;
  if (const std::string bad = in_range(service, x, lo, hi, unit); !bad.empty())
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
  return set_in_range("SET_CARTESIAN_POSITION_SPEED", v, SpeedRanges::vel_cp_min, SpeedRanges::vel_cp_max,
                      "m/s", modal_.speeds.vel_cp);
}
RrsStatus Session::set_cartesian_position_acceleration(double a) {
  return set_in_range("SET_CARTESIAN_POSITION_ACCELERATION", a, SpeedRanges::acc_cp_min,
                      SpeedRanges::acc_cp_max, "m/s²", modal_.speeds.acc_cp);
}
RrsStatus Session::set_cartesian_orientation_speed(double w) {
  return set_in_range("SET_CARTESIAN_ORIENTATION_SPEED", w, SpeedRanges::vel_ori_min,
                      SpeedRanges::vel_ori_max, "rad/s", modal_.speeds.vel_ori);
}
RrsStatus Session::set_joint_speed_fraction(double f) {
  const RrsStatus st = set_in_range("SET_JOINT_SPEEDS", f, SpeedRanges::fraction_min, 1.0, "of the limit",
                                    modal_.speeds.vel_axis);
  if (st == RrsStatus::Ok) modal_.speeds.vel_axis_each.resize(0);  // one value for all axes again
  return st;
}
RrsStatus Session::set_joint_acceleration_fraction(double f) {
  const RrsStatus st = set_in_range("SET_JOINT_ACCELERATIONS", f, SpeedRanges::fraction_min, 1.0,
                                    "of the limit", modal_.speeds.acc_axis);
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
  const RrsStatus st = set_in_range("SET_OVERRIDE_SPEED", f, SpeedRanges::fraction_min, 1.0, "(fraction)",
                                    options_.planner.override_speed);
  if (st == RrsStatus::Ok && interpolator_) interpolator_->set_override_speed(f);
  return st;
}

RrsStatus Session::select_flyby_mode(bool on) {
  if (auto bad = wrong_state("SELECT_FLYBY_MODE", Needs::Session)) return *bad;
  flyby_on_ = on;
  return RrsStatus::Ok;
}

namespace {

bool known(FlybyCriterion c) {
  return static_cast<int>(c) >= 1 && static_cast<int>(c) <= 4;
}

Approx criterion_only(FlybyCriterion c, double v) {
  switch (c) {
    case FlybyCriterion::Distance:
      return Approx::distance(v);
    case FlybyCriterion::Velocity:
      return Approx::velocity(v);
    case FlybyCriterion::Orientation:
      return Approx::orientation(v);
    case FlybyCriterion::Ptp:
      break;
  }
  return Approx::ptp(v);
}

constexpr const char* kCriteria = "1 (C_DIS), 2 (C_VEL), 3 (C_ORI) or 4 (C_PTP)";

}  // namespace

Approx Session::selected_criteria() const {
  Approx a;
  if (cartesian_criterion_)
    a = criterion_only(*cartesian_criterion_, flyby_value_[static_cast<int>(*cartesian_criterion_)]);
  if (ptp_criterion_) a.ptp_fraction = flyby_value_[static_cast<int>(FlybyCriterion::Ptp)];
  return a;
}

RrsStatus Session::set_flyby_criteria_parameter(FlybyCriterion c, double value) {
  if (auto bad = wrong_state("SET_FLYBY_CRITERIA_PARAMETER", Needs::Session)) return *bad;
  if (!known(c))
    return fail(RrsStatus::InvalidArgument, std::string("SET_FLYBY_CRITERIA_PARAMETER: ") + kCriteria);
  MotionSpec probe = modal_;  // checked like a program's approx (its range)
  probe.type = c == FlybyCriterion::Ptp ? MotionType::Ptp : MotionType::Lin;
  probe.target.q = model_->home;
  probe.approx = criterion_only(c, value);
  if (auto bad = validate_motion(*model_, probe))
    return fail(RrsStatus::InvalidArgument, "SET_FLYBY_CRITERIA_PARAMETER: " + bad->text());
  flyby_value_[static_cast<int>(c)] = value;
  return RrsStatus::Ok;
}

RrsStatus Session::select_flyby_criteria(FlybyCriterion c) {
  if (auto bad = wrong_state("SELECT_FLYBY_CRITERIA", Needs::Session)) return *bad;
  if (!known(c)) return fail(RrsStatus::InvalidArgument, std::string("SELECT_FLYBY_CRITERIA: ") + kCriteria);
  if (c == FlybyCriterion::Ptp)
    ptp_criterion_ = true;
  else
    cartesian_criterion_ = c;
  return RrsStatus::Ok;
}

RrsStatus Session::cancel_flyby_criteria(FlybyCriterion c) {
  if (auto bad = wrong_state("CANCEL_FLYBY_CRITERIA", Needs::Session)) return *bad;
  if (!known(c)) return fail(RrsStatus::InvalidArgument, std::string("CANCEL_FLYBY_CRITERIA: ") + kCriteria);
  if (c == FlybyCriterion::Ptp)
    ptp_criterion_ = false;
  else if (cartesian_criterion_ == c)
    cartesian_criterion_.reset();
  return RrsStatus::Ok;
}

RrsStatus Session::cancel_flyby_criteria() {
  if (auto bad = wrong_state("CANCEL_FLYBY_CRITERIA", Needs::Session)) return *bad;
  cartesian_criterion_.reset();
  ptp_criterion_ = false;
  return RrsStatus::Ok;
}

RrsStatus Session::set_flyby_criterion(const Approx& c) {
  if (auto bad = wrong_state("SELECT_FLYBY_CRITERIA", Needs::Session)) return *bad;
  if (!c.any()) return fail(RrsStatus::InvalidArgument, "SELECT_FLYBY_CRITERIA: no criterion given");
  const std::pair<FlybyCriterion, std::optional<double>> given[] = {
      {FlybyCriterion::Distance, c.dis_m},
      {FlybyCriterion::Velocity, c.vel_fraction},
      {FlybyCriterion::Orientation, c.ori_rad},
      {FlybyCriterion::Ptp, c.ptp_fraction}};
  const double before[5] = {flyby_value_[0], flyby_value_[1], flyby_value_[2], flyby_value_[3],
                            flyby_value_[4]};
  for (const auto& [which, value] : given)
    if (value && set_flyby_criteria_parameter(which, *value) != RrsStatus::Ok) {
      std::copy(before, before + 5, flyby_value_);  // all or nothing
      return RrsStatus::InvalidArgument;
    }
  for (const auto& [which, value] : given)
    if (value) select_flyby_criteria(which);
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
  if (auto bad = wrong_state("SET_POINT_ACCURACY_PARAMETER", Needs::Session)) return *bad;
  if (a != PointAccuracy::Coarse && a != PointAccuracy::Fine)
    return fail(RrsStatus::InvalidArgument,
                "SET_POINT_ACCURACY_PARAMETER: a window for 1 (coarse) or 2 (fine)");
  return set_in_range("SET_POINT_ACCURACY_PARAMETER", window, 1e-12, 0.1, "rad",
                      window_[static_cast<int>(a)]);
}

RrsStatus Session::set_next_target(int target_id, const Target& given) {
  if (auto bad = wrong_state("SET_NEXT_TARGET", Needs::Position)) return *bad;
  Target target = given;
  if (target_type_ == TargetType::Joint) {
    if (!given.q)
      return fail(RrsStatus::InvalidArgument, "SET_NEXT_TARGET: the target type is joint: no joints");
    target.X_WT.reset();
  } else if (target_type_ == TargetType::Cartesian && given.X_WT) {
    target.q.reset();  // the pose counts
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
    const Approx selected = selected_criteria();
    if (m.type == MotionType::Ptp)
      m.approx.ptp_fraction = selected.ptp_fraction;
    else
      m.approx = Approx{selected.dis_m, selected.vel_fraction, selected.ori_rad, std::nullopt};
  }
  return set_next_target(m);
}

}  // namespace rds
