#pragma once
// The session's clocks, derived in one place: the IPO cycle (what GET_NEXT_STEP advances) is split into equal
// control + dynamics substeps of at most substep_max; the position loop samples its set-point and the
// dynamics backend steps (ODE: one world step) once per substep.
#include <string>

namespace rds {

// The substep's range [s] and the most substeps one IPO cycle may take (each GET_NEXT_STEP's work is bounded:
// one request cannot stall a server).
struct SubstepBounds {
  static constexpr double min = 1e-5, max = 0.1;
  static constexpr int per_cycle = 10000;
};
// "" when substep_max and ipo_cycle are fine together, else why not.
std::string check_substep(double ipo_cycle, double substep_max);

struct CycleTiming {
  double ipo_cycle = 0;    // [s] one GET_NEXT_STEP
  double substep_max = 0;  // [s] as set (SessionOptions, RCS data substep_s)
  int substeps = 1;        // ceil(ipo_cycle / substep_max): control + dynamics steps per IPO cycle
  double substep = 0;      // [s] ipo_cycle / substeps: the control step, and the ODE world step
};
// check_substep has passed.
CycleTiming cycle_timing(double ipo_cycle, double substep_max);

}  // namespace rds
