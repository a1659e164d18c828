#pragma once
// What the interpolator reports per IPO cycle and per motion (interpolator.hpp, lookahead_chain.hpp).

namespace rds {

enum class IpoStatus {
  Ok,            // a sample
  Final,         // a sample, the last of everything queued: the robot is at rest at the last target
  NeedMoreData,  // no sample: the current motion flies by and the next is not known yet
  Idle,          // no sample: nothing queued
};

struct MotionTiming {
  int index = 0;       // 1-based, as in the program
  double start_s = 0;  // when it starts moving (inside the previous blend when that flew by)
  double end_s = 0;    // when it would reach its end point; a fly-by leaves it earlier
  bool flyby = false;  // blended into the next motion
};

}  // namespace rds
