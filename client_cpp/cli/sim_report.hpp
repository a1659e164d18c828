#pragma once
// What `rds simulate` makes of a run's GET_NEXT_STEP outputs: the summary figures (largest following error,
// TCP and path deviation, motor torques, saturated axes) and the plot of how the simulated robot moved
// against its command.
#include <string>
#include <vector>

#include "sim/session/session.hpp"

namespace rds::cli {

class SimTrace {
 public:
  explicit SimTrace(const RobotModel& model) : model_(model) {}
  void add(const StepOutput& o);

  // Per step: the distance from the simulated TCP to the command path (the polyline through the command
  // positions, searched within ±window_s of the same instant: the part of the path the robot is on, even
  // where the path comes back near itself). A robot that only lags along its path scores 0. [m]
  std::vector<double> path_deviation(double window_s) const;
  double max_tcp_deviation() const;  // to the command at the same instant [m]
  VecX max_following_error() const;  // per axis [rad]
  VecX max_motor_torque() const;     // per axis, motor side [N·m]
  uint64_t saturated() const { return saturated_; }
  uint64_t at_limit() const { return at_limit_; }

  // TCP path top and side view (command dashed, simulated solid), path deviation, following error per axis,
  // motor torque over its limit per axis.
  std::string svg(const std::string& title, double window_s) const;
  // Two runs of the same program side by side (e.g. smooth and ramp planner): their TCP paths against the
  // command, distance from the path, and the largest following error over all axes, over time.
  static std::string svg_compare(const std::string& title, const SimTrace& a, const std::string& label_a,
                                 const SimTrace& b, const std::string& label_b, double window_s);

 private:
  const RobotModel& model_;
  std::vector<double> t_;
  std::vector<Vec3> tcp_cmd_, tcp_act_;
  std::vector<VecX> following_error_, tau_motor_;
  uint64_t saturated_ = 0, at_limit_ = 0;
};

}  // namespace rds::cli
