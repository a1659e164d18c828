#pragma once
// 1-D rest-to-rest motion profiles of the RCS interpolator (docs/interpolation notes: ../shared/reference/
// interpolator.md §4): "ramp" = time-optimal trapezoid under (V, A), infinite jerk at its corners (the
// standard OLP planner of the paper's section 8.2); "smooth" = time-optimal 7-segment jerk-limited profile
// under (V, A, J), with parabolic speed pieces (the controller-like planner, section 8.1). Durations are the
// closed forms, e.g. ramp T = D/V + V/A when D ≥ V²/A, smooth T = D/V + V/A + A/J when all limits are
// reached.
//
// Profile::between (profile_between.cpp) adds profiles between moving boundary states for the look-ahead
// planner, which chains motions without stopping in between.
#include <array>

#include "sim/core/enum_names.hpp"
#include "sim/core/expected.hpp"

namespace rds {

enum class ProfileKind { Ramp, Smooth };
inline constexpr std::array<EnumName<ProfileKind>, 2> kProfileKindNames = {{
    {ProfileKind::Smooth, "smooth"},
    {ProfileKind::Ramp, "ramp"},
}};
inline std::string_view to_string(ProfileKind k) {
  return name_in(kProfileKindNames, k);
}

struct ProfileLimits {
  double v = 0;  // > 0
  double a = 0;  // > 0
  double j = 0;  // > 0 (smooth only)
};

// State of a path parameter at one end of a profile: velocity 0 ≤ v ≤ V, acceleration |a| ≤ A.
struct BoundaryState {
  double v = 0, a = 0;
};

struct MotionSample {
  double p = 0, v = 0, a = 0, j = 0;  // position (from the start), velocity, acceleration, jerk
};

class Profile {
 public:
  // Time-optimal rest-to-rest profile over `distance` (any sign; 0 gives a zero-length profile).
  static Profile rest_to_rest(ProfileKind kind, double distance, const ProfileLimits& limits);

  // Time-optimal profile from (0, start.v, start.a) to (distance, end.v, end.a) under 0 ≤ v ≤ V (a path
  // parameter never goes back), |a| ≤ A and, for Smooth, |j| ≤ J. Structure: a velocity change
  // (start.v, start.a) → (v_p, 0) (jerk a to a peak ≤ A, hold, jerk back to 0; ramps: one constant-A
  // piece), a cruise at v_p, a velocity change (v_p, 0) → (end.v, end.a): at most 7 pieces. The optimum is
  // taken over v_p within this structure; with non-zero boundary accelerations a profile whose acceleration
  // never passes through 0 (e.g. one long braking) can be faster and is not considered. v_p:
  //   - V if the no-cruise distance at V fits (closed form);
  //   - else, if v_p = max(natural speeds) fits (the speeds a reaches 0 at without reversing the jerk), the
  //     largest v_p with no-cruise distance = distance: closed form for ramps, bisection to adjacent doubles
  //     for Smooth (the distance is increasing in v_p there);
  //   - else (Smooth only) below the larger natural speed v_lo, possibly a dip below both: the distance is
  //     not monotone in v_p there (a cusp minimum at the smaller natural speed; jerk phases run at a lower
  //     speed in a deeper dip), so 128 evenly spaced speeds plus both natural speeds are sampled, every
  //     feasibility boundary between neighbours is bisected and the best sample refined by golden section.
  //     A feasible window narrower than v_lo/128 that holds no sample is missed (reported unreachable).
  // Distances fit with a relative tolerance of 1e-12. sample(duration()) is exactly (distance, end.v,
  // end.a). Errors: invalid input (ramp with a ≠ 0, distance < 0, a state outside the limits or one whose
  // acceleration cannot be brought to 0 within 0 ≤ v ≤ V) and an unreachable end state, with the best
  // reachable end speed.
  static Expected<Profile> between(ProfileKind kind, double distance, const BoundaryState& start,
                                   const BoundaryState& end, const ProfileLimits& limits);
  // The profile of between()'s structure with the cruise speed fixed to v_cruise ∈ [0, V]; fails if the two
  // velocity changes alone are longer than `distance` (or v_cruise = 0 and they are shorter). For checks
  // of between()'s optimality and for planners that choose the speed themselves.
  static Expected<Profile> with_cruise_speed(ProfileKind kind, double distance, const BoundaryState& start,
                                             const BoundaryState& end, double v_cruise,
                                             const ProfileLimits& limits);
  // Highest speed ≤ V with a = 0 after `distance` when accelerating as hard as the limits allow from
  // `from` (a cruise at V fills the rest). Ramp: √(v0² + 2·A·D); Smooth with from.a = 0: closed form (a
  // quadratic when A is reached, Cardano's cubic when not); Smooth with from.a ≠ 0: bisection (the
  // distance of the change is increasing in its target speed); a closed-form result is rounded down to a
  // speed whose change fits. If even bringing a to 0 takes longer than `distance`, the speed at which it
  // does (v0 + a0·|a0|/(2J)). Inputs as for between(), not checked.
  static double reachable_speed(ProfileKind kind, double distance, const BoundaryState& from,
                                const ProfileLimits& limits);
  // Highest speed with a = 0 from which v_end (a = 0) is still reached within `distance` (braking, a
  // cruise before it fills the rest): the time reverse of reachable_speed(distance, {v_end, 0}).
  static double max_entry_speed(ProfileKind kind, double distance, double v_end, const ProfileLimits& limits);

  double duration() const { return scale_ == 1 ? duration_ : stretched_; }
  double distance() const { return sign_ * length_; }
  BoundaryState start_state() const { return {sign_ * v_start_, sign_ * a_start_}; }
  BoundaryState end_state() const { return {sign_ * v_end_, sign_ * a_end_}; }
  // Both ends at rest: what stretch_to needs.
  bool rests_at_ends() const { return v_start_ == 0 && a_start_ == 0 && v_end_ == 0 && a_end_ == 0; }
  // Slows the profile uniformly in time (t' = k·t: v/k, a/k², j/k³) to last `duration` ≥ duration(); the
  // shape and every limit are kept, which is how the axes of a PTP motion are synchronised to the slowest
  // one. A no-op unless rests_at_ends(): time scaling would change non-zero boundary speeds and
  // accelerations (re-plan with between() instead).
  void stretch_to(double duration);
  // The earliest time ≥ t at which the acceleration is 0 (a cruise, the start of a velocity change, the
  // end): where a look-ahead may hand over to a new plan that starts with a = 0.
  double next_zero_acceleration(double t) const;
  // State at time t ∈ [0, duration()] (clamped outside).
  MotionSample sample(double t) const;
  // For a profile whose position never goes back (v ≥ 0 throughout, as the look-ahead's are): the earliest
  // time at which |position| reaches p ∈ [0, |distance|] (to adjacent doubles, within its piece), and the
  // largest |speed| over [ta, tb] (exact: a piece's speed is quadratic, so its ends and where a = 0).
  double time_at_position(double p) const;
  double max_speed(double ta, double tb) const;

 private:
  struct Piece {
    double duration = 0, jerk = 0;  // constant jerk over the piece
    double p0 = 0, v0 = 0, a0 = 0;  // state at the piece's start (a0 may jump for ramps)
  };
  struct Builder;  // assembles between()'s pieces (profile_between.cpp)
  void add(double duration, double jerk, double a0);
  std::array<Piece, 7> pieces_{};
  int count_ = 0;
  double duration_ = 0, length_ = 0, sign_ = 1, scale_ = 1;
  double v_start_ = 0, a_start_ = 0, v_end_ = 0, a_end_ = 0;  // boundary states (0 for rest_to_rest)
  double stretched_ = 0;  // the duration asked for (kept exactly, not as duration_·scale_)
};

}  // namespace rds
