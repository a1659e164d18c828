#pragma once
// Fly-by (approximate positioning) between two planned motions A → B by superposition: B starts while A is
// still decelerating, and over the overlap the command is A + B − corner — in Cartesian space (position sum,
// rotations composed) when both are LIN/CIRC, in joint space otherwise (PTP-PTP, PTP↔LIN/CIRC). Velocity is
// continuous because both pieces are, acceleration too for smooth profiles. The overlap is a whole number
// of IPO cycles and lies within A's second and B's first half; there each piece's distance from the corner
// grows convexly in time, so the blended TCP stays inside the zone |x − corner| ≤ C_DIS (Cartesian blends).
#include <optional>
#include <string>
#include <vector>

#include "sim/rcs/planned_motion.hpp"

namespace rds {

// Overlap the criteria of A's end point admit, before any joint-limit check.
struct BlendWindow {
  int cycles = 0;       // 0: exact stop
  bool fits = true;     // false: the zone is larger than half a motion (or a WAIT follows) → exact stop
  std::string why_not;  // when !fits
};

// Cycles before A's end from which A's criterion holds (capped at half of A): the earliest blend start,
// known without B — what the interpolator may emit before it needs the next motion.
int criterion_cycles(const PlannedMotion& A, const PlannerSettings& settings);
BlendWindow blend_window(const PlannedMotion& A, const PlannedMotion& B, const PlannerSettings& settings);

// Samples j = 0..cycles of the overlap (j = 0 is A's sample N_A − cycles, j = cycles is B's sample cycles),
// or the reason they cannot be used (IK fault in a Cartesian blend, a joint limit exceeded).
struct BlendSamples {
  std::vector<IpoSample> samples;
  std::string fault;  // empty: usable
};
BlendSamples blend_samples(const RobotModel& model, const InverseKinematics& ik, const PlannedMotion& A,
                           const PlannedMotion& B, int cycles, const PlannerSettings& settings);

}  // namespace rds
