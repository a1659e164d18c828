#pragma once
// One motion of a program planned from rest to rest and sampled at the IPO cycle, before fly-by (blend.hpp
// joins neighbours). Planning resolves the target (IK with Status/Turn for a PTP pose), checks every sample
// (reach, configuration, singularities, joint limits) and slows a LIN/CIRC uniformly where the joints cannot
// follow the programmed Cartesian speed — the real controller's behaviour; strict mode refuses instead.
// Every motion lasts a whole number of IPO cycles, as on a KRC.
#include <optional>
#include <vector>

#include "sim/kinematics/inverse_kinematics.hpp"
#include "sim/rcs/ipo_sample.hpp"
#include "sim/rcs/lin.hpp"
#include "sim/rcs/messages.hpp"
#include "sim/rcs/motion_spec.hpp"

namespace rds {

// How much of each joint limit a sampled trajectory uses (1 = at the limit), and by which axis. Velocity at
// the samples; acceleration at the samples and as the mean over each cycle (the velocity difference); jerk
// as the difference of sampled accelerations over one cycle (smooth only).
struct LimitUse {
  VecX v_axis, a_axis, j_axis;  // per axis (nq)
  double v = 0, a = 0, j = 0;   // the largest of each, and its axis
  int axis_v = 0, axis_a = 0, axis_j = 0;
  // The uniform time stretch that brings every ratio to ≤ 1: max(v, √a, ∛j).
  double stretch() const;
};
LimitUse limit_use(const RobotModel& model, const std::vector<IpoSample>& samples, double ipo_cycle,
                   bool with_jerk, size_t first = 0, size_t last = SIZE_MAX);

class PlannedMotion {
 public:
  // Plans `spec` (1-based `index`) from rest at q_start; refusals and warnings go to `messages`. A PTP
  // that flies by or is flown into (`in_blend`) gets half its axes' jerk limits: a blend superposes the end
  // of one profile on the start of the next, so at the seam their jerks add (blend.hpp). LIN/CIRC keep their
  // Cartesian jerk; their blends are checked against the joint limits like every other sample.
  static std::optional<PlannedMotion> plan(const RobotModel& model, const InverseKinematics& ik,
                                           const MotionSpec& spec, int index, const VecX& q_start,
                                           const PlannerSettings& settings, std::vector<RcsMessage>& messages,
                                           bool in_blend = false);

  // A LIN/CIRC's geometry alone, with the checks that need no sample (target reachable and in the start's
  // Status, a well-formed circle): the look-ahead (lookahead_chain.hpp) samples it cycle by cycle.
  static std::optional<CartesianMotion> geometry(const RobotModel& model, const InverseKinematics& ik,
                                                 const MotionSpec& spec, int index, const VecX& q_start,
                                                 const PlannerSettings& settings,
                                                 std::vector<RcsMessage>& messages);

  // A PTP's target joints (IK with Status/Turn for a pose, the position limits), checked as plan() checks
  // them: the look-ahead's joint chain plans the motion itself.
  static std::optional<VecX> ptp_joints(const RobotModel& model, const InverseKinematics& ik,
                                        const MotionSpec& spec, int index, const VecX& q_start,
                                        const PlannerSettings& settings, std::vector<RcsMessage>& messages);

  // A motion known only by its samples (k = 0 its start, local times k·ipo), the path left at each and
  // its whole path length [m; a joint chain: rad]: the last motion of a look-ahead chain that flies by
  // into a motion the chain cannot take, for the superposition fly-by. No Cartesian geometry: it blends in
  // joint space, C_DIS on path_left, C_PTP on path_left / length.
  static PlannedMotion from_samples(const MotionSpec& spec, int index, std::vector<IpoSample> samples,
                                    std::vector<double> path_left, double length);
  // The path left at sample k of a motion known by its samples (from_samples); -1 otherwise.
  double path_left(int k) const { return path_left_.empty() ? -1.0 : path_left_[k]; }

  const MotionSpec& spec() const { return spec_; }
  int index() const { return index_; }
  int cycles() const { return static_cast<int>(samples_.size()) - 1; }
  const std::vector<IpoSample>& samples() const { return samples_; }  // local times k·ipo, k = 0..cycles()
  const VecX& q_end() const { return samples_.back().q; }
  const Iso3& X_end() const { return samples_.back().X_WT; }
  const std::optional<CartesianMotion>& cartesian() const { return cart_; }
  // Joint-space progress at sample k: the largest fraction of its distance any axis has left / done.
  double axis_fraction_left(int k) const { return axis_fraction(k, true); }
  double axis_fraction_done(int k) const { return axis_fraction(k, false); }

 private:
  MotionSpec spec_;
  int index_ = 0;
  std::vector<IpoSample> samples_;
  std::optional<CartesianMotion> cart_;
  std::vector<double> path_left_;  // from_samples only
  double length_ = 0;              // from_samples only
  double axis_fraction(int k, bool left) const;
};

// "PTP", "LIN", "CIRC", "WAIT".
// "motion 3 (LIN)" — how messages name a motion.
std::string motion_name(const MotionSpec& spec, int index);

}  // namespace rds
