#pragma once
// Range checks of a motion and of the planner settings, for callers that build them in code (the session's
// RRS services) as well as for the program loader: "" when fine, else what is wrong, naming the field as the
// program file spells it (docs/program-format.md).
#include <optional>
#include <string>

#include "sim/model/robot_model.hpp"
#include "sim/rcs/motion_spec.hpp"

namespace rds {

struct FieldProblem {
  std::string field;  // relative JSON pointer as in a program file, e.g. "approx/dis_m", "target/joints_deg"
  std::string what;   // e.g. "must be in (0, 10] m/s (got 1e+09)"
  std::string text() const { return field + ": " + what; }
};
std::optional<FieldProblem> validate_motion(const RobotModel& model, const MotionSpec& spec);
std::optional<FieldProblem> validate_speeds(const MotionSpeeds& speeds, MotionType type);
std::optional<FieldProblem> validate_settings(const PlannerSettings& settings);

// The accepted ranges (a speed of 1e9 m/s is a typo, not a wish).
struct SpeedRanges {
  static constexpr double vel_cp_max = 10.0;                 // [m/s]
  static constexpr double acc_cp_max = 1000.0;               // [m/s²]
  static constexpr double jerk_cp_max = 1e6;                 // [m/s³]
  static constexpr double vel_ori_max = 3600 * kDegToRad;    // [rad/s]
  static constexpr double acc_ori_max = 36000 * kDegToRad;   // [rad/s²]
  static constexpr double jerk_ori_max = 3.6e6 * kDegToRad;  // [rad/s³]
  static constexpr double dis_max = 10.0;                    // [m]
  static constexpr double wait_max = 3600.0;                 // [s]
};

}  // namespace rds
