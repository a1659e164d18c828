#pragma once
// One interpolation-cycle output of the RCS: the command the controller's position loop receives.
#include "sim/core/types.hpp"

namespace rds {

struct IpoSample {
  double t = 0;                  // [s] local to a motion while planning, from the program start when emitted
  VecX q, qd, qdd;               // command joints [rad], [rad/s], [rad/s²] (link side)
  Iso3 X_WT = Iso3::Identity();  // command TCP pose in the world
  int motion = 0;  // 1-based index of the motion being executed (the next one once a blend starts)
};

}  // namespace rds
