#pragma once
// A robot program as the interpolator takes it, in SI units and radians: a start joint vector, planner
// settings, and a list of motions (PTP / LIN / CIRC / WAIT) with their own speeds and fly-by criteria.
// Loaded from JSON by program_json.hpp (docs/program-format.md); the session of issue #6 builds the same
// structures from RRS service calls.
#include <optional>
#include <vector>

#include "sim/core/types.hpp"
#include "sim/rcs/profile.hpp"

namespace rds {

enum class MotionType { Ptp, Lin, Circ, Wait };
inline constexpr std::array<EnumName<MotionType>, 4> kMotionTypeNames = {{
    {MotionType::Ptp, "PTP"},
    {MotionType::Lin, "LIN"},
    {MotionType::Circ, "CIRC"},
    {MotionType::Wait, "WAIT"},
}};
inline std::string_view to_string(MotionType t) {
  return name_in(kMotionTypeNames, t);
}
enum class OriMode { Var, Constant, Joint };  // KUKA $ORI_TYPE #VAR / #CONSTANT / #JOINT

// Fly-by (approximate positioning) criteria at the motion's end point, KUKA semantics; unset = exact stop.
// PTP takes ptp_fraction, LIN/CIRC take dis / vel / ori (one of them).
struct Approx {
  std::optional<double> dis_m;         // C_DIS: blend starts when the path left is ≤ dis [m]
  std::optional<double> vel_fraction;  // C_VEL: ... when the path speed falls below this × programmed
  std::optional<double> ori_rad;       // C_ORI: ... when the rotation left is ≤ ori [rad]
  std::optional<double> ptp_fraction;  // C_PTP: ... when ≤ fraction·½ of each axis's distance is left
  bool any() const { return dis_m || vel_fraction || ori_rad || ptp_fraction; }
  static Approx distance(double m) { return {m, {}, {}, {}}; }
  static Approx velocity(double fraction) { return {{}, fraction, {}, {}}; }
  static Approx orientation(double rad) { return {{}, {}, rad, {}}; }
  static Approx ptp(double fraction) { return {{}, {}, {}, fraction}; }
};

// Speeds and accelerations of one motion (programme defaults, overridden per motion).
struct MotionSpeeds {
  ProfileKind planner = ProfileKind::Smooth;
  // PTP: fractions of the machine-data limits, (0, 1]; the acceleration fraction scales the jerk limit too,
  // the jerk fraction scales it further (smooth planner only).
  double vel_axis = 1.0, acc_axis = 1.0, jerk_axis = 1.0;
  VecX vel_axis_each, acc_axis_each,
      jerk_axis_each;  // the same per axis (nq values), used instead when given
  double vel_cp = 0.3, acc_cp = 2.0, jerk_cp = 20.0;  // [m/s, m/s², m/s³]
  double vel_ori = 200 * kDegToRad, acc_ori = 400 * kDegToRad, jerk_ori = 4000 * kDegToRad;  // [rad/s…]
  OriMode ori = OriMode::Var;
};

// A Cartesian or joint target: joints win when given; a pose may carry KUKA Status/Turn (PTP only).
struct Target {
  std::optional<VecX> q;     // [rad]
  std::optional<Iso3> X_WT;  // TCP pose in the world
  std::optional<int> status, turn;
};

struct MotionSpec {
  MotionType type = MotionType::Ptp;
  Target target;      // PTP / LIN / CIRC end point
  Target via;         // CIRC auxiliary point (its position is used)
  double wait_s = 0;  // WAIT
  MotionSpeeds speeds;
  Approx approx;
  int id = 0;  // the caller's target id (RRS); programs use the 1-based index
};

struct PlannerSettings {
  double ipo_cycle = 0.012;     // [s] interpolation cycle; every motion lasts a whole number of cycles
  double override_speed = 1.0;  // speed override [0.01, 1]: uniform time scaling, path kept
  double override_acc = 1.0;    // acceleration (and jerk) override [0.01, 1]
  bool strict = false;          // errors instead of the controller's adaptations (paper's RCS module)
  // Look-ahead (smooth planner: LIN/CIRC chains with C_DIS, PTP chains with C_PTP): the motions known ahead
  // of the one being run, within which the robot can always stop (KUKA's advance run); 0 turns it off (fly-by
  // by superposition).
  int lookahead_depth = 3;
  static constexpr int kMaxLookaheadDepth = 5;
  // Budgets, checked before the work (error 210 names them): the IPO cycles one motion may last (an hour at
  // the default cycle; each sample is planned, checked and held), and the samples the interpolator may hold
  // ahead of the robot at once (`rds plan` holds the whole program).
  long max_motion_cycles = 300000;
  long max_queued_cycles = 1000000;
};

struct Program {
  VecX q_start;  // [rad]
  PlannerSettings settings;
  std::vector<MotionSpec> motions;
};

}  // namespace rds
