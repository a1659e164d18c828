#pragma once
// Range checks of a motion and of the planner settings, for callers that build them in code (the session's
// RRS services) as well as for the program loader: "" when fine, else what is wrong, naming the field as the
// program file spells it (docs/program-format.md).
#include <optional>
#include <string>

#include "sim/core/field_problem.hpp"
#include "sim/model/robot_model.hpp"
#include "sim/rcs/motion_spec.hpp"

namespace rds {

std::optional<FieldProblem> validate_motion(const RobotModel& model, const MotionSpec& spec);
std::optional<FieldProblem> validate_speeds(const MotionSpeeds& speeds, MotionType type);
std::optional<FieldProblem> validate_settings(const PlannerSettings& settings);

// The largest KUKA Turn a robot of nq joints can have (one bit per joint; an int holds 31).
long long max_turn(int nq);

// The accepted ranges (a speed of 1e9 m/s is a typo, not a wish, and so is 1e-308 m/s).
struct SpeedRanges {
  static constexpr double vel_cp_min = 1e-4;                 // [m/s] (0.1 mm/s)
  static constexpr double acc_cp_min = 1e-3;                 // [m/s²]
  static constexpr double jerk_cp_min = 1e-2;                // [m/s³]
  static constexpr double vel_ori_min = 1e-2 * kDegToRad;    // [rad/s]
  static constexpr double acc_ori_min = 1e-2 * kDegToRad;    // [rad/s²]
  static constexpr double jerk_ori_min = 1e-1 * kDegToRad;   // [rad/s³]
  static constexpr double fraction_min = 1e-2;               // axis speeds, overrides, C_VEL, C_PTP: ≥ 1 %
  static constexpr double dis_min = 1e-6;                    // C_DIS [m]
  static constexpr double ori_min = 1e-3 * kDegToRad;        // C_ORI [rad]
  static constexpr double ipo_min = 1e-4, ipo_max = 1.0;     // IPO cycle [s]
  static constexpr long budget_max = 100000000;              // max_motion_cycles, max_queued_cycles
  static constexpr double vel_cp_max = 10.0;                 // [m/s]
  static constexpr double acc_cp_max = 1000.0;               // [m/s²]
  static constexpr double jerk_cp_max = 1e6;                 // [m/s³]
  static constexpr double vel_ori_max = 3600 * kDegToRad;    // [rad/s]
  static constexpr double acc_ori_max = 36000 * kDegToRad;   // [rad/s²]
  static constexpr double jerk_ori_max = 3.6e6 * kDegToRad;  // [rad/s³]
  static constexpr double dis_max = 10.0;                    // [m]
  static constexpr double target_max = 1e4;                  // |target position| in the world [m]
  static constexpr double wait_max = 3600.0;                 // [s]
};

}  // namespace rds
