#include "sim/session/timing.hpp"

#include <algorithm>
#include <cmath>

#include "sim/rcs/messages.hpp"

namespace rds {

std::string check_substep(double ipo_cycle, double substep_max) {
  using B = SubstepBounds;
  if (!(substep_max >= B::min && substep_max <= B::max))
    return format_text("the substep must be in [%g, %g] s", B::min, B::max) +
           format_text(" (got %g)", substep_max);
  if (ipo_cycle / substep_max > B::per_cycle)
    return format_text("an IPO cycle of %g s in substeps of %g s", ipo_cycle, substep_max) +
           format_text(" would take more than %g substeps per cycle", B::per_cycle);
  return {};
}

CycleTiming cycle_timing(double ipo_cycle, double substep_max) {
  CycleTiming t;
  t.ipo_cycle = ipo_cycle;
  t.substep_max = substep_max;
  // (1e-9: 12 ms in substeps of 0.25 ms is 48, not 49 for a rounding error in the division)
  t.substeps = std::max(1, static_cast<int>(std::ceil(ipo_cycle / substep_max - 1e-9)));
  t.substep = ipo_cycle / t.substeps;
  return t;
}

}  // namespace rds
