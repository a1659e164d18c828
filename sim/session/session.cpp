#include "sim/session/session.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "sim/control/design.hpp"
#include "sim/dynamics/backend.hpp"
#include "sim/dynamics/dynamics_data.hpp"
#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/rcs/fine_interpolation.hpp"
#include "sim/rcs/validate_motion.hpp"

namespace rds {
namespace {

// Equal substeps of at most `substep_max` per IPO cycle.
int substeps_per_cycle(double ipo_cycle, double substep_max) {
  return std::max(1, static_cast<int>(std::ceil(ipo_cycle / substep_max - 1e-9)));
}

}  // namespace

const char* rrs_status_name(RrsStatus s) {
  switch (s) {
    case RrsStatus::Ok:
      return "ok";
    case RrsStatus::FinalStep:
      return "final step";
    case RrsStatus::NeedMoreData:
      return "need more data";
    case RrsStatus::WrongState:
      return "wrong state";
    case RrsStatus::InvalidArgument:
      return "invalid argument";
    case RrsStatus::MotionRefused:
      return "motion refused";
    case RrsStatus::Diverged:
      return "diverged";
  }
  return "?";
}

Expected<std::unique_ptr<Session>> Session::initialize(RobotModelPtr model, const SessionOptions& o) {
  if (!model) return Error{"INITIALIZE: no robot model"};
  if (o.dynamics != "ode" && o.dynamics != "reference" && o.dynamics != "none")
    return Error{"INITIALIZE: dynamics must be \"ode\", \"reference\" or \"none\" (got \"" + o.dynamics +
                 "\")"};
  if (auto bad = validate_settings(o.planner)) return Error{"INITIALIZE: " + bad->text()};
  if (!(o.substep_max > 0) || o.substep_max > 0.1)
    return Error{"INITIALIZE: substep_max must be in (0, 0.1] s (got " + format_text("%g", o.substep_max) +
                 ")"};
  if (!(o.following_error_max >= 0) || !std::isfinite(o.following_error_max))
    return Error{"INITIALIZE: following_error_max must be ≥ 0 rad (0: from the machine data)"};
  std::vector<CascadeGains> gains;
  if (o.dynamics != "none") {  // a kinematic-only RCS module has no controller
    auto g = model_gains(*model);
    if (!g) return Error{"INITIALIZE: " + g.error()};
    gains = std::move(g).value();
  }
  std::unique_ptr<Session> s(new Session(std::move(model), o, std::move(gains)));
  s->substeps_ = substeps_per_cycle(o.planner.ipo_cycle, o.substep_max);
  if (const std::string bad = s->make_world(); !bad.empty()) return Error{"INITIALIZE: " + bad};
  return s;
}

std::string Session::make_world() {
  dynamics_.reset();
  loop_.reset();
  if (options_.dynamics == "none") return {};
  if (gains_.empty()) {
    auto g = model_gains(*model_);
    if (!g) return g.error();
    gains_ = std::move(g).value();
  }
  OdeOptions ode;
  ode.max_step = options_.substep_max;  // ≥ the substep: one ODE step per control step
  auto d = make_dynamics(options_.dynamics, model_, ode);
  if (!d) return d.error();
  dynamics_ = std::move(d).value();
  if (payload_.mass > 0 && dynamics_->set_payload(payload_) != Status::Ok) return dynamics_->error_message();
  dynamics_->options().tool_wrench = flange_wrench_from_tcp(*model_, tcp_wrench_);
  return {};
}

RrsStatus Session::select_dynamics(const std::string& dynamics) {
  if (busy())
    return fail(RrsStatus::WrongState, "SELECT_DYNAMICS: motions are queued; wait for the final step");
  if (dynamics != "ode" && dynamics != "reference" && dynamics != "none")
    return fail(RrsStatus::InvalidArgument, "SELECT_DYNAMICS: \"ode\", \"reference\" or \"none\"");
  RobotState state;  // continue from where the arm stands (at rest on the last command without dynamics)
  state.q = loop_ ? loop_->state().q : last_.q;
  state.qd = loop_ ? loop_->state().qd : VecX::Zero(model_->nq);
  state.time = last_.t;
  const std::string before = options_.dynamics;
  options_.dynamics = dynamics;
  if (const std::string bad = make_world(); !bad.empty()) {
    options_.dynamics = before;
    make_world();
    return fail(RrsStatus::InvalidArgument, "SELECT_DYNAMICS: " + bad);
  }
  if (interpolator_ && state.q.size()) rebuild_loop(state);
  return RrsStatus::Ok;
}

RrsStatus Session::select_work_frames(const Iso3& X_WB, const Iso3& X_FT) {
  if (busy())
    return fail(RrsStatus::WrongState, "SELECT_WORK_FRAMES: motions are queued; wait for the final step");
  for (const Iso3* X : {&X_WB, &X_FT})
    if (!X->matrix().allFinite() || (X->linear().transpose() * X->linear() - Mat3::Identity()).norm() > 1e-9)
      return fail(RrsStatus::InvalidArgument, "SELECT_WORK_FRAMES: frames must be finite rigid transforms");
  auto changed = std::make_shared<RobotModel>(*model_);
  changed->base = X_WB;
  changed->tool = X_FT;
  RobotState state;
  if (loop_) state = loop_->state();
  model_ = std::move(changed);
  ik_ = InverseKinematics(model_);
  if (const std::string bad = make_world(); !bad.empty()) return fail(RrsStatus::InvalidArgument, bad);
  if (interpolator_) {
    restart_at(last_.q);
    if (state.q.size()) rebuild_loop(state);
  }
  return RrsStatus::Ok;
}

Session::Session(RobotModelPtr model, const SessionOptions& options, std::vector<CascadeGains> gains)
    : model_(std::move(model)), ik_(model_), options_(options), gains_(std::move(gains)) {}

RrsStatus Session::fail(RrsStatus s, const std::string& text) {
  messages_.push_back({Severity::Error, RcsCode::InvalidRequest, text, 0});
  return s;
}

void Session::collect_messages() {
  const auto& all = interpolator_->messages();
  for (; seen_ < all.size(); ++seen_) messages_.push_back(all[seen_]);
}

RrsStatus Session::set_initial_position(const VecX& q) {
  if (terminated_) return fail(RrsStatus::WrongState, "SET_INITIAL_POSITION after TERMINATE");
  const RobotModel& m = *model_;
  if (q.size() != m.nq || !q.allFinite())
    return fail(RrsStatus::InvalidArgument,
                "SET_INITIAL_POSITION: needs " + std::to_string(m.nq) + " finite joint values");
  for (int k = 0; k < m.nq; ++k)
    if (q[k] < m.limits[k].q_min || q[k] > m.limits[k].q_max)
      return fail(RrsStatus::InvalidArgument,
                  "SET_INITIAL_POSITION: " + m.joint_names[k] + " is outside its position limits");
  interpolator_ = std::make_unique<Interpolator>(model_, options_.planner, q);
  seen_ = 0;
  last_ = {0.0, q, VecX::Zero(m.nq), VecX::Zero(m.nq), tcp_in_world(m, q), 0};
  player_ = std::make_unique<PathPlayer>(model_, options_.planner.ipo_cycle);
  player_->reset(last_);
  cancel_when_stopped_ = false;
  clock_base_ = 0;
  cycles_ = 0;
  diverged_ = false;
  circ_via_.reset();  // a half-given CIRC does not survive a restart
  RobotState start;
  start.q = q;
  start.qd = VecX::Zero(m.nq);
  rebuild_loop(start);
  return RrsStatus::Ok;
}

void Session::rebuild_loop(const RobotState& state) {
  if (!dynamics_) return;
  const RobotModel& m = *model_;
  VecX limit = VecX::Constant(m.nq, options_.following_error_max);
  for (int k = 0; k < m.nq && options_.following_error_max == 0; ++k)
    limit[k] = 2 * m.limits[k].qd_max / gains_[k].K_PP;
  CascadeParams params = cascade_params(m, gains_);
  params.velocity_feedforward = options_.velocity_feedforward;
  loop_ = std::make_unique<ClosedLoop>(model_, *dynamics_, params, state, limit);
}

std::vector<std::string> Session::rcs_parameter_ids() const {
  std::vector<std::string> ids = {"robot", "dynamics", "ipo_cycle_s", "substep_s", "override_speed"};
  for (const std::string& axis : model_->joint_names)
    for (const char* p : {".K_PP", ".K_P", ".K_I", ".q_min_rad", ".q_max_rad", ".qd_max_rad_s",
                          ".qdd_max_rad_s2", ".gear_ratio", ".motor_torque_max_Nm"})
      ids.push_back(axis + p);
  return ids;
}

RrsStatus Session::get_rcs_data(const std::string& id, RcsParameter& out) {
  auto num = [](double v) { return format_text("%.17g", v); };
  out = {id, {}, false};
  const RobotModel& m = *model_;
  if (id == "robot")
    out.contents = m.name;
  else if (id == "dynamics")
    out.contents = options_.dynamics;
  else if (id == "ipo_cycle_s")
    out.contents = num(options_.planner.ipo_cycle), out.writable = true;
  else if (id == "substep_s")
    out.contents = num(options_.planner.ipo_cycle / substeps_);
  else if (id == "override_speed")
    out.contents = num(options_.planner.override_speed), out.writable = true;
  else {
    const size_t dot = id.find('.');
    const auto axis = std::find(m.joint_names.begin(), m.joint_names.end(), id.substr(0, dot));
    if (dot == std::string::npos || axis == m.joint_names.end())
      return fail(RrsStatus::InvalidArgument, "GET_RCS_DATA: no parameter \"" + id + "\"");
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
      return fail(RrsStatus::InvalidArgument, "GET_RCS_DATA: no parameter \"" + id + "\"");
  }
  return RrsStatus::Ok;
}

RrsStatus Session::modify_rcs_data(const std::string& id, const std::string& contents) {
  RcsParameter current;
  if (get_rcs_data(id, current) != RrsStatus::Ok) return RrsStatus::InvalidArgument;
  if (!current.writable)
    return fail(RrsStatus::InvalidArgument, "MODIFY_RCS_DATA: \"" + id + "\" is read-only");
  char* end = nullptr;
  const double v = std::strtod(contents.c_str(), &end);
  if (contents.empty() || *end != '\0' || !std::isfinite(v))
    return fail(RrsStatus::InvalidArgument,
                "MODIFY_RCS_DATA: \"" + id + "\" needs a number, got \"" + contents + "\"");
  if (id == "ipo_cycle_s") return set_interpolation_time(v);
  if (id == "override_speed") return set_override_speed(v);
  if (busy())
    return fail(RrsStatus::WrongState, "MODIFY_RCS_DATA: motions are queued; wait for the final step");
  if (!(v > 0)) return fail(RrsStatus::InvalidArgument, "MODIFY_RCS_DATA: \"" + id + "\" must be > 0");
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

double Session::stop_ramp() const {
  double t = 0.05;
  const VecX& v = player_->path_velocity();
  for (int k = 0; k < model_->nq && v.size() == model_->nq; ++k)
    t = std::max(t, 2 * std::fabs(v[k]) / model_->limits[k].qdd_max);
  return t;
}

RrsStatus Session::stop_motion() {
  if (!player_ || terminated_) return fail(RrsStatus::WrongState, "STOP_MOTION before SET_INITIAL_POSITION");
  player_->set_rate(0, stop_ramp());
  return RrsStatus::Ok;
}

RrsStatus Session::continue_motion() {
  if (!player_ || terminated_)
    return fail(RrsStatus::WrongState, "CONTINUE_MOTION before SET_INITIAL_POSITION");
  if (cancel_when_stopped_)
    return fail(RrsStatus::WrongState, "CONTINUE_MOTION: the motion is being cancelled");
  player_->set_rate(1, stop_ramp());
  return RrsStatus::Ok;
}

RrsStatus Session::cancel_motion() {
  if (!player_ || terminated_)
    return fail(RrsStatus::WrongState, "CANCEL_MOTION before SET_INITIAL_POSITION");
  player_->set_rate(0, stop_ramp());
  cancel_when_stopped_ = true;
  return RrsStatus::Ok;
}

void Session::restart_at(const VecX& q) {
  const double t = last_.t;
  interpolator_ = std::make_unique<Interpolator>(model_, options_.planner, q);
  seen_ = 0;
  player_ = std::make_unique<PathPlayer>(model_, options_.planner.ipo_cycle);
  IpoSample rest = last_;
  rest.q = q;
  rest.qd.setZero();
  rest.qdd.setZero();
  rest.X_WT = tcp_in_world(*model_, q);
  player_->reset(rest);
  last_ = rest;
  last_.t = t;
  clock_base_ = t;  // the real-time clock runs on across the restart
  cycles_ = 0;
}

RrsStatus Session::reset() {
  if (terminated_) return RrsStatus::WrongState;
  messages_.clear();
  if (!interpolator_) return RrsStatus::Ok;
  return set_initial_position(last_.q);
}

void Session::terminate() {
  terminated_ = true;
  loop_.reset();
  dynamics_.reset();
  interpolator_.reset();
}

RrsStatus Session::set_next_target(const MotionSpec& motion) {
  if (terminated_) return fail(RrsStatus::WrongState, "SET_NEXT_TARGET after TERMINATE");
  if (!interpolator_) return fail(RrsStatus::WrongState, "SET_NEXT_TARGET before SET_INITIAL_POSITION");
  if (diverged_)
    return fail(RrsStatus::WrongState,
                "SET_NEXT_TARGET: the simulation diverged; set the initial position again");
  const bool ok = interpolator_->add(motion);
  collect_messages();
  return ok ? RrsStatus::Ok : RrsStatus::MotionRefused;
}

void Session::finish_program() {
  if (!interpolator_) return;
  interpolator_->finish();
  collect_messages();
}

RrsStatus Session::set_payload(const Payload& payload) {
  if (auto bad = validate_payload(payload))
    return fail(RrsStatus::InvalidArgument, "SET_PAYLOAD_PARAMETER: " + *bad);
  payload_ = payload;
  if (dynamics_ && dynamics_->set_payload(payload) != Status::Ok)
    return fail(RrsStatus::InvalidArgument, "SET_PAYLOAD_PARAMETER: " + dynamics_->error_message());
  return RrsStatus::Ok;
}

namespace {

// "" when x is finite and in (0, hi].
std::string positive_up_to(const char* service, double x, double hi, const char* unit) {
  if (std::isfinite(x) && x > 0 && x <= hi) return {};
  return std::string(service) + ": must be in (0, " + format_text("%g", hi) + "] " + unit + " (got " +
         format_text("%g", x) + ")";
}

}  // namespace

RrsStatus Session::set_positive(const char* service, double x, double hi, const char* unit, double& field) {
  if (const std::string bad = positive_up_to(service, x, hi, unit); !bad.empty())
    return fail(RrsStatus::InvalidArgument, bad);
  field = x;
  return RrsStatus::Ok;
}

RrsStatus Session::select_motion_type(MotionType type) {
  if (type == MotionType::Wait)
    return fail(RrsStatus::InvalidArgument, "SELECT_MOTION_TYPE: PTP, LIN or CIRC");
  modal_.type = type;
  circ_via_.reset();
  return RrsStatus::Ok;
}

RrsStatus Session::select_planner(ProfileKind planner) {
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
  modal_.speeds.vel_axis_each.resize(0);  // one value for all axes again
  return set_positive("SET_JOINT_SPEEDS", f, 1.0, "of the limit", modal_.speeds.vel_axis);
}
RrsStatus Session::set_joint_acceleration_fraction(double f) {
  modal_.speeds.acc_axis_each.resize(0);
  return set_positive("SET_JOINT_ACCELERATIONS", f, 1.0, "of the limit", modal_.speeds.acc_axis);
}

RrsStatus Session::set_joint_fractions(const char* service, const VecX& f, bool velocity) {
  MotionSpec probe = modal_;  // checked as a program's per-axis vel_axis_pct / acc_axis_pct
  probe.type = MotionType::Ptp;
  probe.target.q = model_->home;
  (velocity ? probe.speeds.vel_axis_each : probe.speeds.acc_axis_each) = f;
  if (auto bad = validate_motion(*model_, probe))
    return fail(RrsStatus::InvalidArgument, std::string(service) + ": " + bad->text());
  modal_.speeds = probe.speeds;
  return RrsStatus::Ok;
}

RrsStatus Session::set_joint_speeds(const VecX& f) {
  return set_joint_fractions("SET_JOINT_SPEEDS", f, true);
}
RrsStatus Session::set_joint_accelerations(const VecX& f) {
  return set_joint_fractions("SET_JOINT_ACCELERATIONS", f, false);
}

RrsStatus Session::set_override_speed(double f) {
  const RrsStatus st =
      set_positive("SET_OVERRIDE_SPEED", f, 1.0, "(fraction)", options_.planner.override_speed);
  if (st == RrsStatus::Ok && interpolator_) interpolator_->set_override_speed(f);
  return st;
}

RrsStatus Session::select_flyby_mode(bool on) {
  flyby_on_ = on;
  return RrsStatus::Ok;
}

RrsStatus Session::set_flyby_criterion(const Approx& c) {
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
  criterion_ = {};
  return RrsStatus::Ok;
}

RrsStatus Session::set_next_target(int target_id, const Target& target) {
  if (modal_.type == MotionType::Circ && !circ_via_) {  // the auxiliary point comes first
    if (!target.q && !target.X_WT) return fail(RrsStatus::InvalidArgument, "SET_NEXT_TARGET: no target");
    circ_via_ = target;
    return RrsStatus::Ok;
  }
  MotionSpec m = modal_;
  m.id = target_id;
  m.target = target;
  if (circ_via_) m.via = *circ_via_;
  circ_via_.reset();
  m.approx = {};
  if (flyby_on_) {  // the criterion that fits the motion type: C_PTP for PTP, the Cartesian one otherwise
    if (m.type == MotionType::Ptp)
      m.approx.ptp_fraction = criterion_.ptp_fraction;
    else
      m.approx = Approx{criterion_.dis_m, criterion_.vel_fraction, criterion_.ori_rad, std::nullopt};
  }
  return set_next_target(m);
}

Session::RobotStamp Session::robot_stamp() const {
  return {model_->name, "RDS virtual controller (RCS interpolator, P-PI-PT1 cascade)",
          "rds 0.2 (rds-program/1, rds-model/1), dynamics " + options_.dynamics};
}

RrsStatus Session::forward_kinematic(const VecX& q, Iso3& X_WT, int& status, int& turn) {
  if (q.size() != model_->nq || !q.allFinite())
    return fail(RrsStatus::InvalidArgument,
                "GET_FORWARD_KINEMATIC: needs " + std::to_string(model_->nq) + " finite joint values");
  X_WT = tcp_in_world(*model_, q);
  status = ik_.status_bits(q).value_or(0);
  turn = ik_.turn_bits(q);
  return RrsStatus::Ok;
}

RrsStatus Session::inverse_kinematic(const Target& pose, const VecX& seed, VecX& q) {
  if (!pose.X_WT || !pose.X_WT->matrix().allFinite())
    return fail(RrsStatus::InvalidArgument, "GET_INVERSE_KINEMATIC: needs a finite pose");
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
  if (interpolator_ && interpolator_->busy())
    return fail(RrsStatus::WrongState, "SET_INTERPOLATION_TIME: motions are queued; wait for the final step");
  PlannerSettings next = options_.planner;
  next.ipo_cycle = ipo;
  if (auto bad = validate_settings(next))
    return fail(RrsStatus::InvalidArgument, "SET_INTERPOLATION_TIME: " + bad->text());
  options_.planner = next;
  substeps_ = substeps_per_cycle(ipo, options_.substep_max);
  if (interpolator_) restart_at(last_.q);
  return RrsStatus::Ok;
}

RrsStatus Session::set_tcp_wrench(const Vec6& w) {
  if (!w.allFinite()) return fail(RrsStatus::InvalidArgument, "SET_TCP_WRENCH: needs 6 finite values");
  tcp_wrench_ = w;
  if (dynamics_) dynamics_->options().tool_wrench = flange_wrench_from_tcp(*model_, w);
  return RrsStatus::Ok;
}

std::optional<RcsMessage> Session::get_message() {
  if (messages_.empty()) return std::nullopt;
  RcsMessage m = std::move(messages_.front());
  messages_.pop_front();
  return m;
}

RrsStatus Session::get_next_step(StepOutput& out) {
  if (terminated_) return fail(RrsStatus::WrongState, "GET_NEXT_STEP after TERMINATE");
  if (!interpolator_) return fail(RrsStatus::WrongState, "GET_NEXT_STEP before SET_INITIAL_POSITION");
  if (diverged_)
    return fail(RrsStatus::WrongState,
                "GET_NEXT_STEP: the simulation diverged; set the initial position again");
  IpoSample next;
  const IpoStatus st = player_->next(*interpolator_, next);
  collect_messages();
  RrsStatus status = st == IpoStatus::NeedMoreData ? RrsStatus::NeedMoreData
                     : st == IpoStatus::Final      ? RrsStatus::FinalStep
                                                   : RrsStatus::Ok;
  if (status != RrsStatus::NeedMoreData) {  // (need more data: no step, report where things are)
    next.t = clock_base_ + static_cast<double>(++cycles_) * options_.planner.ipo_cycle;  // no drift
    if (const RrsStatus s = advance(next, out); s != RrsStatus::Ok) return s;
    last_ = next;
    if (cancel_when_stopped_ && player_->at_rest()) {  // CANCEL_MOTION: stopped on the path, drop the rest
      cancel_when_stopped_ = false;
      restart_at(last_.q);
      status = RrsStatus::FinalStep;
    }
  }
  out.status = status;
  out.elapsed_s = last_.t;
  out.target_id = last_.motion;
  out.q_cmd = last_.q;
  out.X_cmd = last_.X_WT;
  if (!loop_) {  // kinematic only: the robot is where it is told to be
    out.q_act = last_.q;
    out.qd_act = last_.qd;
    out.tau_motor = VecX::Zero(model_->nq);
  } else {
    out.q_act = loop_->state().q;
    out.qd_act = loop_->state().qd;
    out.tau_motor = loop_->output().motor_torque;
  }
  out.X_act = loop_ ? tcp_in_world(*model_, out.q_act) : out.X_cmd;
  out.following_error = out.q_cmd - out.q_act;
  out.messages = message_count();
  return status;
}

RrsStatus Session::advance(const IpoSample& target, StepOutput& out) {
  out.torque_saturated = out.at_limit = 0;
  if (!loop_) return RrsStatus::Ok;
  const double dt = options_.planner.ipo_cycle / substeps_;
  if (fine_.q.size() != model_->nq) fine_ = {VecX(model_->nq), VecX(model_->nq), VecX(model_->nq)};
  for (int k = 0; k < substeps_; ++k) {  // the position loop runs on the fine interpolator's set-points
    fine_interpolate(last_, target, last_.t + k * dt, fine_);  // sampled with q at the step start
    if (loop_->step(fine_.q, fine_.qd, dt) != Status::Ok) {
      diverged_ = true;
      messages_.push_back({Severity::Error, RcsCode::InvalidRequest,
                           "GET_NEXT_STEP: " + loop_->error_message(), target.motion});
      return RrsStatus::Diverged;
    }
    out.torque_saturated |= loop_->output().saturated;
    out.at_limit |= loop_->state().at_limit;
  }
  return RrsStatus::Ok;
}

}  // namespace rds
