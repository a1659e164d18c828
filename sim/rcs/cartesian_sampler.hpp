#pragma once
// Joint commands along a Cartesian pose function: IK in the start configuration (KUKA keeps the Status on
// LIN/CIRC), nearest solution to the previous sample, velocities and accelerations by central differences of
// the exact IK over ±h. Each sample is checked, so a LIN/CIRC is refused before it moves, with the reason:
// out of reach, another configuration needed, or a singularity approached or crossed.
#include <functional>
#include <optional>
#include <string>

#include "sim/kinematics/inverse_kinematics.hpp"
#include "sim/rcs/ipo_sample.hpp"
#include "sim/rcs/messages.hpp"

namespace rds {

struct SampleFault {
  RcsCode code = RcsCode::PathOutOfReach;
  std::string what;  // without the motion name; the caller prefixes it
};

using PoseFunction = std::function<Iso3(double t)>;

// OriMode::Joint (KUKA #JOINT): the wrist joints 4–6 move linearly from q_start's to q_end's by
// fraction(t) ∈ [0, 1] while the arm joints 1–3 put the TCP on the path (Newton on the position); the
// orientation is whatever results, and a wrist singularity on the way does no harm.
struct WristInterpolation {
  VecX q_start, q_end;  // [rad]; only entries 3..5 are used
  std::function<double(double t)> fraction;
};

class CartesianSampler {
 public:
  // Tracks from q_start (which must reach pose(0)).
  CartesianSampler(const RobotModel& model, const InverseKinematics& ik, const VecX& q_start,
                   std::optional<WristInterpolation> wrist = std::nullopt);

  // The sample at t (t non-decreasing between calls): q, qd, qdd, X_WT; a fault stops the walk.
  std::optional<SampleFault> sample(const PoseFunction& pose, double t, IpoSample& out);

  static constexpr double kDifferenceStep = 1e-3;  // h [s]: truncation ~h²·q⁽⁴⁾/12, round-off ~1e-14/h²

 private:
  std::optional<SampleFault> solve(double t, const Iso3& X, const VecX& seed, VecX& q,
                                   IkSolution* info) const;
  std::optional<SampleFault> solve_ik(const Iso3& X, const VecX& seed, VecX& q, IkSolution* info) const;
  std::optional<SampleFault> solve_arm(double t, const Vec3& p, const VecX& seed, VecX& q) const;
  std::optional<SampleFault> within_limits(const VecX& q) const;
  std::optional<SampleFault> check_singularity(const IkSolution& s) const;
  const RobotModel& model_;
  const InverseKinematics& ik_;
  std::optional<int> status_;
  std::optional<SingularityMeasure> start_;
  VecX prev_;
  std::optional<WristInterpolation> wrist_;
};

}  // namespace rds
