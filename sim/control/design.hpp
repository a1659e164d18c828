#pragma once
// Control design of one axis, the RDS paper's section 4.1 reproduced exactly (eqs. 2–35). The plant is the
// axis as a PT1 element seen from the motor: τ_m = J·q̈_m + D·q̇_m (eq. 2 without gravity and load), so G_s =
// (g/i)/(T·s + 1) with g = 1/D, T = J/D (3, 4); J and D are motor-side values (docs/control.md says which).
// PI speed loop G_PI = i·K_P·(K_I + s)/s (5) → T_v(s) (8); P position loop K_PP → T_P(s) (21).
#include <array>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "sim/core/expected.hpp"
#include "sim/model/robot_model.hpp"

namespace rds {

// The axis as the design sees it.
struct AxisPlant {
  double J = 0;  // motor-side inertia [kg·m²] (> 0)
  double D = 0;  // motor-side viscous friction [N·m·s/rad] (> 0)
  double i = 1;  // gear ratio (sign = direction; the design uses it only through G_PI's i·K_P)
};

// The designer's choices: damping ζ of the speed loop, the pole-distance factor n_T (12) and the real pole
// s_p of the position loop (23).
struct DesignChoice {
  double zeta = 0.5;  // ∈ (0, 1]
  double n_T = 0;     // > 0.5
  double s_p = 0;     // [1/s], ∈ (0, K_I)
};

// Gains of the cascade (units: K_PP [1/s], K_P [N·m·s/rad] per motor-speed error, K_I [1/s]).
struct CascadeGains {
  double K_PP = 0, K_P = 0, K_I = 0;
};

struct AxisDesign {
  double g = 0, T = 0;           // plant gain [rad/(N·m·s)] and time constant [s]
  double omega_n = 0, zeta = 0;  // speed loop (8)
  CascadeGains gains;
  double omega_pn = 0, zeta_p = 0, s_p = 0;            // position loop (23)
  std::array<std::complex<double>, 2> poles_speed;     // roots of s² + 2ζω_n·s + ω_n² (8)
  std::array<std::complex<double>, 3> poles_position;  // roots of s³ + α2·s² + α1·s + α0 (21, 22)
};

// Designs the cascade from the plant and the choices (eqs. 12–14, 32, 34, 35). A choice outside the valid
// range is refused with the inequality that fails, e.g. "s_p must lie in (0, K_I) = (0, 85.3) 1/s, got 120".
Expected<AxisDesign> design_axis(const AxisPlant& plant, const DesignChoice& choice);

// The same closed loops for given gains (explicit gains in a model file): ω_n, ζ from (10, 11) and ω_pn, ζ_p,
// s_p read off the roots of the position loop's characteristic polynomial.
Expected<AxisDesign> analyse_gains(const AxisPlant& plant, const CascadeGains& gains);

// Roots of the characteristic polynomials, from the polynomials themselves (companion-matrix eigenvalues).
std::array<std::complex<double>, 2> speed_loop_poles(double omega_n, double zeta);
std::array<std::complex<double>, 3> position_loop_poles(double omega_n, double zeta, double K_PP, double K_I);

// The plant of axis k for the design: J = J_m + H_kk(q_ref)/i² (the link inertia the motor sees at q_ref,
// without the armature) when with_link, else J_m alone; D = B_m (motor side).
AxisPlant axis_plant(const RobotModel& model, int axis, bool with_link, const VecX& q_ref);

// Per-field choices that override the model file's (NaN: take the model's).
struct DesignOverride {
  double zeta = NAN, n_T = NAN, s_p = NAN;
  bool any() const { return !std::isnan(zeta) || !std::isnan(n_T) || !std::isnan(s_p); }
};

struct ModelAxisDesign {
  AxisDesign design;
  std::string source;  // "gains from the model file", "design (model file)", "design (overridden)"
};

// Axis k as its machine data says: the file's explicit gains (analysed) unless overrides are given, else its
// design choices (ζ defaults to 0.5) with the overrides applied. Fails with "axis A2: …" naming the missing
// field by its JSON pointer, or the design inequality that fails.
Expected<ModelAxisDesign> model_axis_design(const RobotModel& model, int axis, const AxisPlant& plant,
                                            const DesignOverride& overrides = {});

// The gains of every axis from the model file, the plant with the link at home (what a session runs). The
// error starts with the JSON pointer of the axis's data at fault: "/joints/0/control: axis A1: s_p must …".
Expected<std::vector<CascadeGains>> model_gains(const RobotModel& model);

}  // namespace rds
