#include "idl/wire_convert.hpp"

#include <algorithm>

namespace rds::wire {
namespace {

// An enumeration's value from the wire: in [lo, hi], else the problem naming the field.
template <class E>
Problem read_enum(int32_t v, int32_t lo, int32_t hi, const char* field, E& out) {
  if (v < lo || v > hi)
    return FieldProblem{field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " +
                                   std::to_string(v) + ")"};
  out = static_cast<E>(v);
  return std::nullopt;
}

Problem read_speeds(const rds_wire_SpeedSpec& w, MotionSpeeds& s) {
  if (auto bad = read_enum(w.planner, 0, 1, "speeds.planner", s.planner)) return bad;
  if (auto bad = read_enum(w.ori, 0, 2, "speeds.ori", s.ori)) return bad;
  s.vel_axis = w.vel_axis, s.acc_axis = w.acc_axis, s.jerk_axis = w.jerk_axis;
  s.vel_axis_each = from_wire(w.vel_axis_each);
  s.acc_axis_each = from_wire(w.acc_axis_each);
  s.jerk_axis_each = from_wire(w.jerk_axis_each);
  s.vel_cp = w.vel_cp, s.acc_cp = w.acc_cp, s.jerk_cp = w.jerk_cp;
  s.vel_ori = w.vel_ori, s.acc_ori = w.acc_ori, s.jerk_ori = w.jerk_ori;
  return std::nullopt;
}

void write_speeds(const MotionSpeeds& s, rds_wire_SpeedSpec& w) {
  w.planner = static_cast<int32_t>(s.planner);
  w.ori = static_cast<int32_t>(s.ori);
  w.vel_axis = s.vel_axis, w.acc_axis = s.acc_axis, w.jerk_axis = s.jerk_axis;
  to_wire(s.vel_axis_each, w.vel_axis_each);
  to_wire(s.acc_axis_each, w.acc_axis_each);
  to_wire(s.jerk_axis_each, w.jerk_axis_each);
  w.vel_cp = s.vel_cp, w.acc_cp = s.acc_cp, w.jerk_cp = s.jerk_cp;
  w.vel_ori = s.vel_ori, w.acc_ori = s.acc_ori, w.jerk_ori = s.jerk_ori;
}

}  // namespace

void to_wire(const VecX& v, rds_wire_Joints& w) {
  w._maximum = w._length = static_cast<uint32_t>(v.size());
  w._buffer = const_cast<double*>(v.data());  // only read while the sample is written
  w._release = false;
}

VecX from_wire(const rds_wire_Joints& w) {
  VecX v(static_cast<Eigen::Index>(w._length));
  std::copy(w._buffer, w._buffer + w._length, v.data());
  return v;
}

void to_wire(const Iso3& X, rds_wire_Transform& w) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) w.rotation[3 * r + c] = X.linear()(r, c);
    w.translation[r] = X.translation()[r];
  }
}

Iso3 from_wire(const rds_wire_Transform& w) {
  Iso3 X = Iso3::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = w.rotation[3 * r + c];
    X.translation()[r] = w.translation[r];
  }
  return X;
}

void to_wire(const Target& t, rds_wire_TargetSpec& w) {
  w.has_q = t.q.has_value();
  if (t.q) to_wire(*t.q, w.q);
  w.has_pose = t.X_WT.has_value();
  if (t.X_WT) to_wire(*t.X_WT, w.pose);
  w.has_status = t.status.has_value();
  w.status = t.status.value_or(0);
  w.has_turn = t.turn.has_value();
  w.turn = t.turn.value_or(0);
}

Target from_wire(const rds_wire_TargetSpec& w) {
  Target t;
  if (w.has_q) t.q = from_wire(w.q);
  if (w.has_pose) t.X_WT = from_wire(w.pose);
  if (w.has_status) t.status = w.status;
  if (w.has_turn) t.turn = w.turn;
  return t;
}

void to_wire(const Approx& a, rds_wire_ApproxSpec& w) {
  w.has_dis = a.dis_m.has_value(), w.dis_m = a.dis_m.value_or(0);
  w.has_vel = a.vel_fraction.has_value(), w.vel_fraction = a.vel_fraction.value_or(0);
  w.has_ori = a.ori_rad.has_value(), w.ori_rad = a.ori_rad.value_or(0);
  w.has_ptp = a.ptp_fraction.has_value(), w.ptp_fraction = a.ptp_fraction.value_or(0);
}

Approx from_wire(const rds_wire_ApproxSpec& w) {
  Approx a;
  if (w.has_dis) a.dis_m = w.dis_m;
  if (w.has_vel) a.vel_fraction = w.vel_fraction;
  if (w.has_ori) a.ori_rad = w.ori_rad;
  if (w.has_ptp) a.ptp_fraction = w.ptp_fraction;
  return a;
}

void to_wire(const MotionSpec& m, rds_wire_MotionSpec& w) {
  w.type = static_cast<int32_t>(m.type);
  to_wire(m.target, w.target);
  to_wire(m.via, w.via);
  w.wait_s = m.wait_s;
  write_speeds(m.speeds, w.speeds);
  to_wire(m.approx, w.approx);
  w.id = m.id;
}

Problem from_wire(const rds_wire_MotionSpec& w, MotionSpec& m) {
  if (auto bad = read_enum(w.type, 0, 3, "motion.type", m.type)) return bad;
  m.target = from_wire(w.target);
  m.via = from_wire(w.via);
  m.wait_s = w.wait_s;
  if (auto bad = read_speeds(w.speeds, m.speeds)) return FieldProblem{"motion." + bad->field, bad->what};
  m.approx = from_wire(w.approx);
  m.id = w.id;
  return std::nullopt;
}

void to_wire(const SessionOptions& o, rds_wire_SessionOptions& w) {
  w.dynamics = static_cast<int32_t>(o.dynamics);
  w.planner = {o.planner.ipo_cycle,      o.planner.override_speed,    o.planner.override_acc,
               o.planner.strict,         o.planner.max_motion_cycles, o.planner.max_queued_cycles,
               o.planner.lookahead_depth};
  w.substep_max = o.substep_max;
  w.following_error_max = o.following_error_max;
  w.velocity_feedforward = o.velocity_feedforward;
}

Problem from_wire(const rds_wire_SessionOptions& w, SessionOptions& o) {
  if (auto bad = read_enum(w.dynamics, 0, 2, "options.dynamics", o.dynamics)) return bad;
  o.planner.ipo_cycle = w.planner.ipo_cycle;
  o.planner.override_speed = w.planner.override_speed;
  o.planner.override_acc = w.planner.override_acc;
  o.planner.strict = w.planner.strict;
  o.planner.max_motion_cycles = static_cast<long>(w.planner.max_motion_cycles);
  o.planner.max_queued_cycles = static_cast<long>(w.planner.max_queued_cycles);
  o.planner.lookahead_depth = w.planner.lookahead_depth;  // (the session checks its range)
  o.substep_max = w.substep_max;
  o.following_error_max = w.following_error_max;
  o.velocity_feedforward = w.velocity_feedforward;
  return std::nullopt;
}

void to_wire(const Payload& p, rds_wire_PayloadSpec& w) {
  w.mass_kg = p.mass;
  for (int r = 0; r < 3; ++r) {
    w.com[r] = p.com[r];
    for (int c = 0; c < 3; ++c) w.inertia[3 * r + c] = p.inertia(r, c);
  }
}

Payload from_wire(const rds_wire_PayloadSpec& w) {
  Payload p;
  p.mass = w.mass_kg;
  for (int r = 0; r < 3; ++r) {
    p.com[r] = w.com[r];
    for (int c = 0; c < 3; ++c) p.inertia(r, c) = w.inertia[3 * r + c];
  }
  return p;
}

void to_wire(const RunSetup& s, rds_wire_RunSetup& w) {
  w.planner = s.planner ? static_cast<int32_t>(*s.planner) : -1;
  w.accuracy = static_cast<int32_t>(s.accuracy);
  w.payload_kg = s.payload_kg;
  w.settle_s = s.settle_s;
  w.max_time_s = s.max_time_s;
}

Problem from_wire(const rds_wire_RunSetup& w, RunSetup& s) {
  s.planner.reset();
  if (w.planner != -1) {
    ProfileKind k{};
    if (auto bad = read_enum(w.planner, 0, 1, "setup.planner", k)) return bad;
    s.planner = k;
  }
  if (auto bad = read_enum(w.accuracy, 0, 2, "setup.accuracy", s.accuracy)) return bad;
  s.payload_kg = w.payload_kg;
  s.settle_s = w.settle_s;
  s.max_time_s = w.max_time_s;
  return std::nullopt;
}

void to_wire(const StepOutput& o, rds_wire_StepOutput& w) {
  w.status = static_cast<int32_t>(o.status);
  w.elapsed_s = o.elapsed_s;
  w.target_id = o.target_id;
  to_wire(o.q_cmd, w.q_cmd);
  to_wire(o.X_cmd, w.x_cmd);
  to_wire(o.q_act, w.q_act);
  to_wire(o.qd_act, w.qd_act);
  to_wire(o.X_act, w.x_act);
  to_wire(o.tau_motor, w.tau_motor);
  to_wire(o.following_error, w.following_error);
  w.torque_saturated = o.torque_saturated;
  w.at_limit = o.at_limit;
  w.messages = o.messages;
}

StepOutput from_wire(const rds_wire_StepOutput& w) {
  StepOutput o;
  o.status = static_cast<RrsStatus>(w.status);
  o.elapsed_s = w.elapsed_s;
  o.target_id = w.target_id;
  o.q_cmd = from_wire(w.q_cmd);
  o.X_cmd = from_wire(w.x_cmd);
  o.q_act = from_wire(w.q_act);
  o.qd_act = from_wire(w.qd_act);
  o.X_act = from_wire(w.x_act);
  o.tau_motor = from_wire(w.tau_motor);
  o.following_error = from_wire(w.following_error);
  o.torque_saturated = w.torque_saturated;
  o.at_limit = w.at_limit;
  o.messages = w.messages;
  return o;
}

void to_wire(const RcsMessage& m, rds_wire_RcsMessage& w) {
  w.severity = static_cast<int32_t>(m.severity);
  w.code = static_cast<int32_t>(m.code);
  copy_text(w.text, m.text);
  w.motion = m.motion;
}

RcsMessage from_wire(const rds_wire_RcsMessage& w) {
  return {static_cast<Severity>(w.severity), static_cast<RcsCode>(w.code), w.text, w.motion};
}

}  // namespace rds::wire
