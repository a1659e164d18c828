#pragma once
// The controller's fine interpolator: the position loop runs faster than the IPO cycle (e.g. 1 ms vs
// 12 ms), so between two IPO samples it follows the quintic that matches q, q̇, q̈ at both — C2 across
// cycles, and exact for any motion that is a polynomial of degree ≤ 5 over the cycle (every piece of the
// ramp and smooth profiles is). docs/program-format.md §Sampling gives the error at profile corners.
#include "sim/rcs/ipo_sample.hpp"
#include "sim/rcs/ptp.hpp"

namespace rds {

// Setpoint at t ∈ [a.t, b.t] between consecutive IPO samples a and b, into `out` (sized nq).
void fine_interpolate(const IpoSample& a, const IpoSample& b, double t, JointCommand& out);

}  // namespace rds
