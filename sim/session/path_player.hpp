#pragma once
// Plays the interpolator's IPO samples at a run-time rate r ∈ [0, 1] — KUKA's program override changed while
// the robot moves: STOP_MOTION ramps r to 0 and the robot stops *on its path*, CONTINUE_MOTION ramps it back
// to 1. The path is kept, only its timing changes: with s(t) the program time, q(t) = q_p(s(t)), q̇ = r·q_p',
// q̈ = r²·q_p'' + ṙ·q_p'. At r = 1 the samples come out unchanged (program time = real time).
#include <deque>

#include "sim/rcs/interpolator.hpp"
#include "sim/rcs/ptp.hpp"

namespace rds {

class PathPlayer {
 public:
  PathPlayer(RobotModelPtr model, double ipo_cycle) : model_(std::move(model)), ipo_(ipo_cycle) {}

  // At rest on `start` (program and real time 0), full rate.
  void reset(const IpoSample& start);
  // The command one IPO cycle later (out.t in real time): Ok, Final (the end of everything queued is
  // reached; afterwards it keeps holding it), or NeedMoreData (no step; the interpolator waits for a target).
  IpoStatus next(Interpolator& ip, IpoSample& out);
  // Ramp the rate linearly to `rate` over `ramp_s` seconds (0: at once).
  void set_rate(double rate, double ramp_s);
  double rate() const { return rate_; }
  bool at_rest() const { return rate_ == 0 && target_ == 0; }
  // The program-time velocity of the current command (q_p', for choosing a stop ramp) [rad/s].
  const VecX& path_velocity() const { return path_qd_; }

 private:
  RobotModelPtr model_;
  double ipo_;
  std::deque<IpoSample> buf_;  // program-time samples; buf_.front().t ≤ tau_
  double tau_ = 0, rate_ = 1, target_ = 1, slope_ = 0;
  long cycle_ = 0;
  bool ended_ = false;  // the last sample in buf_ ends everything queued so far
  VecX path_qd_;
  JointCommand between_;  // the quintic between two samples (a member: no allocation per cycle)
};

}  // namespace rds
