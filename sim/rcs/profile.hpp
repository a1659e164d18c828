#pragma once
// 1-D rest-to-rest motion profiles of the RCS interpolator (docs/interpolation notes: ../shared/reference/
// interpolator.md §4): "ramp" = time-optimal trapezoid under (V, A), infinite jerk at its corners (the
// standard OLP planner of the paper's section 8.2); "smooth" = time-optimal 7-segment jerk-limited profile
// under (V, A, J), with parabolic speed pieces (the controller-like planner, section 8.1). Durations are the
// closed forms, e.g. ramp T = D/V + V/A when D ≥ V²/A, smooth T = D/V + V/A + A/J when all limits are
// reached.
#include <array>

#include "sim/core/enum_names.hpp"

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

struct MotionSample {
  double p = 0, v = 0, a = 0, j = 0;  // position (from the start), velocity, acceleration, jerk
};

class Profile {
 public:
  // Time-optimal rest-to-rest profile over `distance` (any sign; 0 gives a zero-length profile).
  static Profile rest_to_rest(ProfileKind kind, double distance, const ProfileLimits& limits);

  double duration() const { return scale_ == 1 ? duration_ : stretched_; }
  double distance() const { return sign_ * length_; }
  // Slows the profile uniformly in time (t' = k·t: v/k, a/k², j/k³) to last `duration` ≥ duration(); the
  // shape and every limit are kept, which is how the axes of a PTP motion are synchronised to the slowest
  // one.
  void stretch_to(double duration);
  // State at time t ∈ [0, duration()] (clamped outside).
  MotionSample sample(double t) const;

 private:
  struct Piece {
    double duration = 0, jerk = 0;  // constant jerk over the piece
    double p0 = 0, v0 = 0, a0 = 0;  // state at the piece's start (a0 may jump for ramps)
  };
  void add(double duration, double jerk, double a0);
  std::array<Piece, 7> pieces_{};
  int count_ = 0;
  double duration_ = 0, length_ = 0, sign_ = 1, scale_ = 1;
  double stretched_ = 0;  // the duration asked for (kept exactly, not as duration_·scale_)
};

}  // namespace rds
