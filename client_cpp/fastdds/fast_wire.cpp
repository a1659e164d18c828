#include "client_cpp/fastdds/fast_wire.hpp"

namespace rds::fastdds {
namespace {

fw::ApproxSpec approx_to_fast(const Approx& a) {
  fw::ApproxSpec w;
  w.has_dis(a.dis_m.has_value()), w.dis_m(a.dis_m.value_or(0));
  w.has_vel(a.vel_fraction.has_value()), w.vel_fraction(a.vel_fraction.value_or(0));
  w.has_ori(a.ori_rad.has_value()), w.ori_rad(a.ori_rad.value_or(0));
  w.has_ptp(a.ptp_fraction.has_value()), w.ptp_fraction(a.ptp_fraction.value_or(0));
  return w;
}

fw::SpeedSpec speeds_to_fast(const MotionSpeeds& s) {
  fw::SpeedSpec w;
  w.planner(static_cast<int32_t>(s.planner));
  w.ori(static_cast<int32_t>(s.ori));
  w.vel_axis(s.vel_axis), w.acc_axis(s.acc_axis), w.jerk_axis(s.jerk_axis);
  w.vel_axis_each(to_fast(s.vel_axis_each));
  w.acc_axis_each(to_fast(s.acc_axis_each));
  w.jerk_axis_each(to_fast(s.jerk_axis_each));
  w.vel_cp(s.vel_cp), w.acc_cp(s.acc_cp), w.jerk_cp(s.jerk_cp);
  w.vel_ori(s.vel_ori), w.acc_ori(s.acc_ori), w.jerk_ori(s.jerk_ori);
  return w;
}

}  // namespace

std::vector<double> to_fast(const VecX& v) {
  return {v.data(), v.data() + v.size()};
}

VecX from_fast(const std::vector<double>& v) {
  return Eigen::Map<const VecX>(v.data(), static_cast<Eigen::Index>(v.size()));
}

fw::Transform to_fast(const Iso3& X) {
  fw::Transform w;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) w.rotation()[3 * r + c] = X.linear()(r, c);
    w.translation()[r] = X.translation()[r];
  }
  return w;
}

Iso3 from_fast(const fw::Transform& w) {
  Iso3 X = Iso3::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = w.rotation()[3 * r + c];
    X.translation()[r] = w.translation()[r];
  }
  return X;
}

fw::TargetSpec to_fast(const Target& t) {
  fw::TargetSpec w;
  w.has_q(t.q.has_value());
  if (t.q) w.q(to_fast(*t.q));
  w.has_pose(t.X_WT.has_value());
  if (t.X_WT) w.pose(to_fast(*t.X_WT));
  w.has_status(t.status.has_value()), w.status(t.status.value_or(0));
  w.has_turn(t.turn.has_value()), w.turn(t.turn.value_or(0));
  return w;
}

fw::MotionSpec to_fast(const MotionSpec& m) {
  fw::MotionSpec w;
  w.type(static_cast<int32_t>(m.type));
  w.target(to_fast(m.target));
  w.via(to_fast(m.via));
  w.wait_s(m.wait_s);
  w.speeds(speeds_to_fast(m.speeds));
  w.approx(approx_to_fast(m.approx));
  w.id(m.id);
  return w;
}

fw::SessionOptions to_fast(const SessionOptions& o) {
  fw::SessionOptions w;
  w.dynamics(static_cast<int32_t>(o.dynamics));
  fw::PlannerSettings& p = w.planner();
  p.ipo_cycle(o.planner.ipo_cycle);
  p.override_speed(o.planner.override_speed), p.override_acc(o.planner.override_acc);
  p.strict(o.planner.strict);
  p.max_motion_cycles(o.planner.max_motion_cycles), p.max_queued_cycles(o.planner.max_queued_cycles);
  p.lookahead_depth(o.planner.lookahead_depth);
  w.substep_max(o.substep_max);
  w.following_error_max(o.following_error_max);
  w.velocity_feedforward(o.velocity_feedforward);
  return w;
}

fw::PayloadSpec to_fast(const Payload& p) {
  fw::PayloadSpec w;
  w.mass_kg(p.mass);
  for (int r = 0; r < 3; ++r) {
    w.com()[r] = p.com[r];
    for (int c = 0; c < 3; ++c) w.inertia()[3 * r + c] = p.inertia(r, c);
  }
  return w;
}

fw::RunSetup to_fast(const RunSetup& s) {
  fw::RunSetup w;
  w.planner(s.planner ? static_cast<int32_t>(*s.planner) : -1);
  w.accuracy(static_cast<int32_t>(s.accuracy));
  w.payload_kg(s.payload_kg);
  w.settle_s(s.settle_s);
  w.max_time_s(s.max_time_s);
  return w;
}

fw::StreamArgs stream_args(const Program& program, const RunSetup& setup, double pace) {
  fw::StreamArgs w;
  w.q_start(to_fast(program.q_start));
  for (const MotionSpec& m : program.motions) w.motions().push_back(to_fast(m));
  w.setup(to_fast(setup));
  w.pace(pace);
  return w;
}

StepOutput from_fast(const fw::StepOutput& w) {
  StepOutput o;
  o.status = static_cast<RrsStatus>(w.status());
  o.elapsed_s = w.elapsed_s();
  o.target_id = w.target_id();
  o.q_cmd = from_fast(w.q_cmd());
  o.X_cmd = from_fast(w.x_cmd());
  o.q_act = from_fast(w.q_act());
  o.qd_act = from_fast(w.qd_act());
  o.X_act = from_fast(w.x_act());
  o.tau_motor = from_fast(w.tau_motor());
  o.following_error = from_fast(w.following_error());
  o.torque_saturated = w.torque_saturated();
  o.at_limit = w.at_limit();
  o.messages = w.messages();
  return o;
}

RcsMessage from_fast(const fw::RcsMessage& w) {
  return {static_cast<Severity>(w.severity()), static_cast<RcsCode>(w.code()), w.text().c_str(), w.motion()};
}

}  // namespace rds::fastdds
