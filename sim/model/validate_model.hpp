#pragma once
// The values of machine data checked against what a robot can have, on the RobotModel itself: the file
// loader runs it on what it read (errors located by JSON pointer), and a session runs it on a model given in
// code or sent inline (INITIALIZE), so no path into the engine skips it. Bounds are wide — a 1e300 kg link or
// a 1e-300 s time constant is a typo, not a robot — and listed in docs/model-format.md.
#include "sim/core/field_problem.hpp"
#include "sim/model/robot_model.hpp"

namespace rds {

// The accepted ranges, SI (the file's units in the comments).
struct MachineBounds {
  static constexpr int max_joints = 64;
  static constexpr double gravity = 100;        // |g| [m/s²]
  static constexpr double length = 100;         // |a|, |d|, |com|, |tool offset| [m]
  static constexpr double base_offset = 1000;   // |base offset| in the world [m]
  static constexpr double angle = 2 * kPi;      // |alpha|, |theta_offset| [rad] (360°)
  static constexpr double position = 20 * kPi;  // |q_min|, |q_max| [rad] (3600°: ten turns)
  static constexpr double velocity_min = 1e-4 * kDegToRad, velocity = 1e5 * kDegToRad;  // [rad/s]
  static constexpr double accel_min = 1e-4 * kDegToRad, accel = 1e7 * kDegToRad;        // [rad/s²]
  static constexpr double jerk_min = 1e-4 * kDegToRad, jerk = 1e10 * kDegToRad;         // [rad/s³]
  static constexpr double mass_min = 1e-3, mass = 1e5;                                  // link mass [kg]
  static constexpr double inertia_min = 1e-12, inertia = 1e5;  // principal moments [kg·m²]
  static constexpr double gear_min = 1e-2, gear = 1e4;         // |i|
  static constexpr double motor_inertia = 10;                  // [kg·m²]
  static constexpr double friction = 1e4;  // viscous [N·m·s/rad], Coulomb [N·m], motor side
  static constexpr double torque_min = 1e-6, torque = 1e5;              // motor torque limit [N·m]
  static constexpr double time_constant_min = 1e-6, time_constant = 1;  // current loop PT1 [s]
  static constexpr double zeta_min = 0.01;                              // speed-loop damping, [0.01, 1]
  static constexpr double n_T = 1000, s_p = 1e5, gain = 1e9;            // design choices, explicit gains
  static constexpr double cycle = 0.1;  // position / speed loop sampling period [s] (0 = continuous)
};

// Nothing when every value is in range; else the first problem, its field an absolute JSON pointer of the
// model file ("/joints/1/link/mass_kg") and its text in the file's units.
Problem validate_model(const RobotModel& model);

// Just the controller cycles (also checked when MODIFY_RCS_DATA changes them): in [0, 0.1] s.
Problem validate_cycle(const char* field, double seconds);

}  // namespace rds
