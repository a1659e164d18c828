#pragma once
// What a run's GET_NEXT_STEP outputs say about how the simulated robot really moved: the trace of the TCP
// (command and simulated), following errors and motor torques per IPO step, and the summary figures `rds
// simulate` prints (largest following error, TCP and path deviation, motor torques, saturated axes). The
// same figures come from a run in this process or from the steps streamed by rds-server.
#include <cstdint>
#include <ostream>
#include <vector>

#include "sim/model/robot_model.hpp"
#include "sim/session/session_types.hpp"

namespace rds {

// [s] how far along the command path, before and after the same instant, the nearest point is searched.
constexpr double kPathWindowS = 2.0;

class RunTrace {
 public:
  explicit RunTrace(int nq) : nq_(nq) {}
  void add(const StepOutput& o);

  // Per step: the distance from the simulated TCP to the command path (the polyline through the command
  // positions, searched within ±window_s of the same instant: the part of the path the robot is on, even
  // where the path comes back near itself). A robot that only lags along its path scores 0. [m]
  std::vector<double> path_deviation(double window_s = kPathWindowS) const;
  double max_tcp_deviation() const;                  // to the command at the same instant [m]
  VecX max_following_error() const;                  // per axis, |q_cmd − q_act| [rad]
  VecX max_motor_torque() const;                     // per axis, |τ|, motor side [N·m]
  uint64_t saturated() const { return saturated_; }  // axis bits: torque-saturated in some step
  uint64_t at_limit() const { return at_limit_; }    // axis bits: at a position limit in some step

  int nq() const { return nq_; }
  size_t size() const { return t_.size(); }
  const std::vector<double>& t() const { return t_; }
  const std::vector<Vec3>& tcp_cmd() const { return tcp_cmd_; }
  const std::vector<Vec3>& tcp_act() const { return tcp_act_; }
  const std::vector<VecX>& following_error() const { return following_error_; }
  const std::vector<VecX>& motor_torque() const { return tau_motor_; }

 private:
  int nq_;
  std::vector<double> t_;
  std::vector<Vec3> tcp_cmd_, tcp_act_;
  std::vector<VecX> following_error_, tau_motor_;
  uint64_t saturated_ = 0, at_limit_ = 0;
};

// The CSV trace of `rds simulate --out` and of the ISO 9283 runs: a header for n axes, a row per IPO step
// (its columns: docs/rrs-services.md).
void csv_header(std::ostream& csv, int n);
void csv_row(std::ostream& csv, const StepOutput& o);

}  // namespace rds
