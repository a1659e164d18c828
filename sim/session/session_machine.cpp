// The machine-side services of a session: dynamics and work frames, RCS data (machine data and controller
// gains by parameter id), payload and tool wrench, identification, kinematics and the IPO cycle.
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "sim/control/design.hpp"
#include "sim/core/input_text.hpp"
#include "sim/dynamics/dynamics_data.hpp"
#include "sim/dynamics/state_check.hpp"
#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/model/validate_model.hpp"
#include "sim/rcs/validate_motion.hpp"
#include "sim/session/session.hpp"

namespace rds {

RrsStatus Session::select_dynamics(DynamicsBackend dynamics) {
  if (auto bad = wrong_state("SELECT_DYNAMICS", Needs::Idle)) return *bad;
  if (to_string(dynamics) == "?")
    return fail(RrsStatus::InvalidArgument, "SELECT_DYNAMICS: " + choices_in(kDynamicsBackendNames) +
                                                format_text(" (got %g)", static_cast<int>(dynamics)));
  const DynamicsBackend before = options_.dynamics;
  options_.dynamics = dynamics;
  if (const std::string bad = remake_world([&] { options_.dynamics = before; }); !bad.empty())
    return fail(RrsStatus::InvalidArgument, "SELECT_DYNAMICS: " + bad);
  return RrsStatus::Ok;
}

RrsStatus Session::select_work_frames(const Iso3& X_WB, const Iso3& X_FT) {
  if (auto bad = wrong_state("SELECT_WORK_FRAMES", Needs::Idle)) return *bad;
  auto changed = std::make_shared<RobotModel>(*model_);
  changed->base = X_WB;
  changed->tool = X_FT;
  if (auto bad = validate_model(*changed))  // the model file's bounds on base and tool
    return fail(RrsStatus::InvalidArgument, "SELECT_WORK_FRAMES: " + bad->text());
  RobotModelPtr before = model_;
  model_ = std::move(changed);
  if (const std::string bad = remake_world([&] { model_ = before; }); !bad.empty())
    return fail(RrsStatus::InvalidArgument, "SELECT_WORK_FRAMES: " + bad);
  ik_ = InverseKinematics(model_);
  if (interpolator_) restart_at(last_.q);  // targets from now on are in the new frames
  return RrsStatus::Ok;
}

std::vector<std::string> Session::rcs_parameter_ids() const {
  std::vector<std::string> ids = {"robot",
                                  "dynamics",
                                  "ipo_cycle_s",
                                  "substep_s",
                                  "substeps_per_cycle",
                                  "control_step_s",
                                  "override_speed",
                                  "position_cycle_s",
                                  "speed_cycle_s",
                                  "max_motion_cycles",
                                  "max_queued_cycles",
                                  "lookahead_depth"};
  for (const std::string& axis : model_->joint_names)
    for (const char* p : {".K_PP", ".K_P", ".K_I", ".q_min_rad", ".q_max_rad", ".qd_max_rad_s",
                          ".qdd_max_rad_s2", ".gear_ratio", ".motor_torque_max_Nm"})
      ids.push_back(axis + p);
  return ids;
}

bool Session::read_rcs_data(const std::string& id, RcsParameter& out) const {
  auto num = [](double v) { return format_text("%.17g", v); };
  out = {id, {}, false};
  const RobotModel& m = *model_;
  if (id == "robot")
    out.contents = m.name;
  else if (id == "dynamics")
    out.contents = to_string(options_.dynamics);
  else if (id == "ipo_cycle_s")
    out.contents = num(options_.planner.ipo_cycle), out.writable = true;
  else if (id == "substep_s")
    out.contents = num(timing_.substep_max), out.writable = true;
  else if (id == "substeps_per_cycle")
    out.contents = std::to_string(timing_.substeps);
  else if (id == "control_step_s")
    out.contents = num(timing_.substep);
  else if (id == "position_cycle_s")
    out.contents = num(m.position_cycle), out.writable = true;
  else if (id == "speed_cycle_s")
    out.contents = num(m.speed_cycle), out.writable = true;
  else if (id == "override_speed")
    out.contents = num(options_.planner.override_speed), out.writable = true;
  else if (id == "max_motion_cycles")
    out.contents = std::to_string(options_.planner.max_motion_cycles), out.writable = true;
  else if (id == "max_queued_cycles")
    out.contents = std::to_string(options_.planner.max_queued_cycles), out.writable = true;
  else if (id == "lookahead_depth")
    out.contents = std::to_string(options_.planner.lookahead_depth), out.writable = true;
  else {
    const size_t dot = id.find('.');
    const auto axis = std::find(m.joint_names.begin(), m.joint_names.end(), id.substr(0, dot));
    if (dot == std::string::npos || axis == m.joint_names.end()) return false;
    const int k = static_cast<int>(axis - m.joint_names.begin());
    const std::string p = id.substr(dot + 1);
    const bool gains = !gains_.empty();
    if (p == "K_PP" && gains)
      out.contents = num(gains_[k].K_PP), out.writable = true;
    else if (p == "K_P" && gains)
      out.contents = num(gains_[k].K_P), out.writable = true;
    else if (p == "K_I" && gains)
      out.contents = num(gains_[k].K_I), out.writable = true;
    else if (p == "q_min_rad")
      out.contents = num(m.limits[k].q_min);
    else if (p == "q_max_rad")
      out.contents = num(m.limits[k].q_max);
    else if (p == "qd_max_rad_s")
      out.contents = num(m.limits[k].qd_max);
    else if (p == "qdd_max_rad_s2")
      out.contents = num(m.limits[k].qdd_max);
    else if (p == "gear_ratio")
      out.contents = num(m.drives[k].gear_ratio);
    else if (p == "motor_torque_max_Nm")
      out.contents = num(m.drives[k].motor_torque_max);
    else
      return false;
  }
  return true;
}

RrsStatus Session::get_rcs_data(const std::string& id, RcsParameter& out) {
  if (auto bad = wrong_state("GET_RCS_DATA", Needs::Session)) return *bad;
  if (!read_rcs_data(id, out))
    return fail(RrsStatus::InvalidArgument, "GET_RCS_DATA: no parameter " + quoted_value(id));
  return RrsStatus::Ok;
}

// The substep (the largest: SessionOptions::substep_max) and the controller's loop cycles (0 = continuous),
// while no motion is queued; the arm goes on from its state, payload and wrench kept.
RrsStatus Session::modify_cycle(const std::string& id, double v) {
  const bool substep = id == "substep_s";
  if (substep) {
    if (const std::string bad = check_substep(options_.planner.ipo_cycle, v); !bad.empty())
      return fail(RrsStatus::InvalidArgument, "MODIFY_RCS_DATA: substep_s: " + bad);
    const CycleTiming before = timing_;
    options_.substep_max = v;
    timing_ = cycle_timing(options_.planner.ipo_cycle, v);
    if (const std::string bad =
            remake_world([&] { options_.substep_max = before.substep_max, timing_ = before; });
        !bad.empty())
      return fail(RrsStatus::InvalidArgument, "MODIFY_RCS_DATA: " + bad);
    return RrsStatus::Ok;
  }
  if (auto bad = validate_cycle(id.c_str(), v))
    return fail(RrsStatus::InvalidArgument, "MODIFY_RCS_DATA: " + bad->text());
  auto changed = std::make_shared<RobotModel>(*model_);  // the cascade takes its loop cycles from the model
  (id == "position_cycle_s" ? changed->position_cycle : changed->speed_cycle) = v;
  model_ = std::move(changed);
  ik_ = InverseKinematics(model_);
  if (loop_) rebuild_loop(loop_->state());
  return RrsStatus::Ok;
}

// The planner's whole-number settings (PlannerSettings): the budgets and the look-ahead depth, checked as a
// program's settings are.
RrsStatus Session::modify_planner_count(const std::string& id, double v) {
  PlannerSettings next = options_.planner;
  const bool depth = id == "lookahead_depth";
  const long lo = depth ? 0 : 1;
  const long hi = depth ? PlannerSettings::kMaxLookaheadDepth : static_cast<long>(SpeedRanges::budget_max);
  if (!(v >= static_cast<double>(lo) && v <= static_cast<double>(hi) && v == std::floor(v)))
    return fail(RrsStatus::InvalidArgument, "MODIFY_RCS_DATA: \"" + id + "\" must be a whole number in [" +
                                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  if (depth)
    next.lookahead_depth = static_cast<int>(v);
  else
    (id == "max_motion_cycles" ? next.max_motion_cycles : next.max_queued_cycles) = static_cast<long>(v);
  if (auto bad = validate_settings(next))
    return fail(RrsStatus::InvalidArgument, "MODIFY_RCS_DATA: " + bad->text());
  options_.planner = next;
  if (interpolator_) restart_at(last_.q);
  return RrsStatus::Ok;
}

RrsStatus Session::modify_rcs_data(const std::string& id, const std::string& contents) {
  if (auto bad = wrong_state("MODIFY_RCS_DATA", Needs::Session)) return *bad;
  RcsParameter current;
  if (!read_rcs_data(id, current))
    return fail(RrsStatus::InvalidArgument, "MODIFY_RCS_DATA: no parameter " + quoted_value(id));
  if (!current.writable)
    return fail(RrsStatus::InvalidArgument, "MODIFY_RCS_DATA: \"" + id + "\" is read-only");
  const std::optional<double> parsed = parse_decimal(contents);
  if (!parsed)
    return fail(RrsStatus::InvalidArgument,
                "MODIFY_RCS_DATA: \"" + id + "\" needs a decimal number, got " + quoted_value(contents));
  const double v = *parsed;
  if (id == "ipo_cycle_s") return set_interpolation_time(v);
  if (id == "override_speed") return set_override_speed(v);
  if (auto bad = wrong_state("MODIFY_RCS_DATA", Needs::Idle)) return *bad;
  if (id == "max_motion_cycles" || id == "max_queued_cycles" || id == "lookahead_depth")
    return modify_planner_count(id, v);
  if (id == "substep_s" || id == "position_cycle_s" || id == "speed_cycle_s") return modify_cycle(id, v);
  if (!(v > 0 && v <= MachineBounds::gain))
    return fail(RrsStatus::InvalidArgument, "MODIFY_RCS_DATA: \"" + id + "\" must be in (0, " +
                                                format_text("%g", MachineBounds::gain) + "]");
  const int k = static_cast<int>(
      std::find(model_->joint_names.begin(), model_->joint_names.end(), id.substr(0, id.find('.'))) -
      model_->joint_names.begin());
  const std::string p = id.substr(id.find('.') + 1);
  CascadeGains g = gains_[k];
  (p == "K_PP" ? g.K_PP : p == "K_P" ? g.K_P : g.K_I) = v;
  if (auto d = analyse_gains(axis_plant(*model_, k, true, model_->home), g); !d)
    return fail(RrsStatus::InvalidArgument, "MODIFY_RCS_DATA: " + id + " = " + contents + ": " + d.error());
  gains_[k] = g;
  if (loop_) rebuild_loop(loop_->state());  // standing still: the integrators start afresh
  return RrsStatus::Ok;
}

RrsStatus Session::set_payload(const Payload& payload) {
  if (auto bad = wrong_state("SET_PAYLOAD_PARAMETER", Needs::Session)) return *bad;
  if (auto bad = validate_payload(payload))
    return fail(RrsStatus::InvalidArgument, "SET_PAYLOAD_PARAMETER: " + *bad);
  payload_ = payload;
  if (dynamics_ && dynamics_->set_payload(payload) != Status::Ok)
    return fail(RrsStatus::InvalidArgument, "SET_PAYLOAD_PARAMETER: " + dynamics_->error_message());
  return RrsStatus::Ok;
}

Session::RobotStamp Session::robot_stamp() const {
  return {
      model_->name, "RDS virtual controller (RCS interpolator, P-PI-PT1 cascade)",
      "rds 0.3 (RRS-I, rds-program/1, rds-model/1), dynamics " + std::string(to_string(options_.dynamics))};
}

RrsStatus Session::forward_kinematic(const VecX& q, Iso3& X_WT, int& status, int& turn) {
  if (auto bad = wrong_state("GET_FORWARD_KINEMATIC", Needs::Session)) return *bad;
  if (q.size() != model_->nq || !q.allFinite())
    return fail(RrsStatus::InvalidArgument,
                "GET_FORWARD_KINEMATIC: needs " + std::to_string(model_->nq) + " finite joint values");
  X_WT = tcp_in_world(*model_, q);
  status = ik_.status_bits(q).value_or(0);
  turn = ik_.turn_bits(q);
  return RrsStatus::Ok;
}

RrsStatus Session::inverse_kinematic(const Target& pose, const VecX& seed, VecX& q) {
  if (auto bad = wrong_state("GET_INVERSE_KINEMATIC", Needs::Session)) return *bad;
  MotionSpec probe;  // the pose checked as a target is
  probe.type = MotionType::Lin;
  probe.target = pose;
  probe.target.q.reset();
  if (!pose.X_WT) return fail(RrsStatus::InvalidArgument, "GET_INVERSE_KINEMATIC: needs a pose");
  if (auto bad = validate_motion(*model_, probe))
    return fail(RrsStatus::InvalidArgument, "GET_INVERSE_KINEMATIC: " + bad->text());
  if (seed.size() != 0 && (seed.size() != model_->nq || !seed.allFinite()))
    return fail(RrsStatus::InvalidArgument, "GET_INVERSE_KINEMATIC: the seed needs " +
                                                std::to_string(model_->nq) + " finite joint values");
  IkRequest req;
  req.X_WT = *pose.X_WT;
  req.seed = seed.size() ? seed : last_.q.size() ? last_.q : model_->home;
  req.status = pose.status;
  req.turn = pose.turn;
  const IkResult r = ik_.solve(req);
  if (r.solutions.empty()) return fail(RrsStatus::MotionRefused, "GET_INVERSE_KINEMATIC: " + r.error);
  q = r.solutions.front().q;
  return RrsStatus::Ok;
}

RrsStatus Session::set_interpolation_time(double ipo) {
  if (auto bad = wrong_state("SET_INTERPOLATION_TIME", Needs::Idle)) return *bad;
  PlannerSettings next = options_.planner;
  next.ipo_cycle = ipo;
  if (auto bad = validate_settings(next))
    return fail(RrsStatus::InvalidArgument, "SET_INTERPOLATION_TIME: " + bad->text());
  if (const std::string bad = check_substep(ipo, options_.substep_max); !bad.empty())
    return fail(RrsStatus::InvalidArgument, "SET_INTERPOLATION_TIME: " + bad);
  timing_ = cycle_timing(ipo, options_.substep_max);
  options_.planner = next;
  if (interpolator_) restart_at(last_.q);
  return RrsStatus::Ok;
}

RrsStatus Session::set_tcp_wrench(const Vec6& w) {
  if (auto bad = wrong_state("SET_TCP_WRENCH", Needs::Session)) return *bad;
  if (const std::string bad = check_wrench(w); !bad.empty())
    return fail(RrsStatus::InvalidArgument, "SET_TCP_WRENCH: " + bad);
  tcp_wrench_ = w;
  if (dynamics_) dynamics_->options().tool_wrench = flange_wrench_from_tcp(*model_, w);
  return RrsStatus::Ok;
}

}  // namespace rds
