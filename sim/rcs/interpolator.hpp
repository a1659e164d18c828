#pragma once
// The RCS interpolator as a controller runs it: motions come in one at a time (the advance run), each is
// planned on arrival, and the IPO samples go out one cycle at a time (the main run). A motion with a fly-by
// criterion cannot be finished before the next one is known: once the output reaches the earliest point
// where its blend could start, next() answers NeedMoreData until add() or finish() is called (RRS
// GET_NEXT_STEP's "need more data"). finish() ends the program: a pending fly-by becomes an exact stop.
#include <deque>
#include <optional>
#include <vector>

#include "sim/rcs/interpolator_types.hpp"
#include "sim/rcs/lookahead_chain.hpp"
#include "sim/rcs/planned_motion.hpp"

namespace rds {

class Interpolator {
 public:
  Interpolator(RobotModelPtr model, const PlannerSettings& settings, const VecX& q_start);

  // Plans the next motion from where the previous one ends. false: refused (the error is in messages(), the
  // queue is as before and the interpolator usable).
  bool add(const MotionSpec& spec);
  void finish();
  IpoStatus next(IpoSample& out);

  const std::vector<RcsMessage>& messages() const { return messages_; }
  const std::vector<MotionTiming>& timing() const { return timing_; }
  const VecX& q_end() const { return q_end_; }  // where the next motion will start [rad]
  const PlannerSettings& settings() const { return settings_; }
  void set_override_speed(double fraction) { settings_.override_speed = fraction; }  // motions added next
  int motions_added() const { return count_; }
  bool busy() const { return !ready_.empty() || pending_.has_value() || chain_.has_value(); }

 private:
  void emit(const PlannedMotion& m, int from, int to, long c0);  // its samples [from, to) at cycle c0 + k
  void release(const IpoSample& s, long cycle);
  void hold(PlannedMotion m, int from, long c0);
  bool add_to_chain(const MotionSpec& spec, int index, bool& taken);  // taken: the chain has it
  bool add_planned(const MotionSpec& spec, int index);  // planned whole, sampled up front, superposed
  void flush_chain();      // closes the look-ahead chain and releases its remaining samples
  bool dissolve_chain();   // a one-motion chain not begun: its motion planned whole instead
  void hand_over_chain();  // the chain's last motion becomes the pending motion of a superposition fly-by
  RobotModelPtr model_;
  InverseKinematics ik_;
  PlannerSettings settings_;
  std::deque<IpoSample> ready_;
  std::optional<PlannedMotion> pending_;  // flies by: its samples from pending_from_ on wait for the next
  std::optional<LookaheadChain> chain_;   // LIN/CIRC or PTP chain with look-ahead, sampled cycle by cycle
  int pending_from_ = 0;
  long pending_c0_ = 0;  // its start on the program clock [IPO cycles]
  long clock_ = 0;       // cycle of the last sample released to ready_
  VecX q_end_;
  std::vector<RcsMessage> messages_;
  size_t chain_messages_ = 0;  // messages_ before the chain's first motion (dissolve_chain takes them back)
  std::vector<MotionTiming> timing_;
  int count_ = 0;
  bool refused_ = false;  // the last add() was refused
};

// A whole program, as `rds plan` runs it: every motion added, then finish(); all samples including t = 0.
struct PlanResult {
  bool ok = false;  // false: a motion was refused (see messages); samples end before it
  std::vector<IpoSample> samples;
  std::vector<MotionTiming> timing;
  std::vector<RcsMessage> messages;
  double duration() const { return samples.empty() ? 0.0 : samples.back().t; }
};
PlanResult plan_program(const RobotModelPtr& model, const Program& program);

}  // namespace rds
