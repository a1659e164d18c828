#pragma once
// Look-ahead of the RCS interpolator (issue #13), the 1-D part: the path-speed profile along a chain of path
// segments that are flown through without stopping. No geometry and no IK here: a segment is its path length
// and its programmed speed, a junction between two segments is a speed limit (from the blend contour; +inf
// where the path is straight). A later step maps the plan onto LIN/CIRC/PTP.
//
// The plan keeps the path speed through junctions and only lowers it where a junction limit or a segment's
// speed limit requires it; where nothing requires a drop, consecutive segments are one profile (a straight
// chain moves exactly like one motion). The chain ends at rest at the end of its last segment: the robot
// never goes faster than it could stop within the segments it knows (the look-ahead window). Method:
// lookahead.cpp.
#include <vector>

#include "sim/core/expected.hpp"
#include "sim/rcs/profile.hpp"

namespace rds {

struct ChainSegment {
  double length = 0;  // path length [m], > 0
  double v_max = 0;   // the segment's speed limit (programmed speed) [m/s], > 0
  // The segment's own path acceleration [m/s²] and jerk [m/s³] limits where they are below the chain's
  // (0: the chain's path_limits). A profile that spans several segments keeps the lowest of them.
  double a_max = 0, j_max = 0;
};

// A run of segments planned as one profile over their summed length.
struct ChainGroup {
  int first = 0, last = 0;      // segment indices, inclusive
  double v_max = 0;             // the profile's speed limit
  double a_max = 0, j_max = 0;  // … and its acceleration and jerk limits
  double s0 = 0, t0 = 0;        // where [m] and when [s] along the chain the group starts
  Profile profile;              // from (v, a = 0) at its start to (v, a = 0) at its end
};

struct ChainPlan {
  std::vector<double> junction_v;  // (nsegments − 1) the speed at each junction
  std::vector<ChainGroup> groups;  // in order, covering every segment once
  double length = 0;               // the chain's length, the sum of the segment lengths

  double duration() const;
  // Path state at time t ∈ [0, duration()] (clamped outside): p is the distance along the whole chain;
  // sample(duration()) is exactly (length, 0, 0, 0).
  MotionSample sample(double t) const;
  // The earliest time ≥ t with a = 0 (Profile::next_zero_acceleration over the groups; the end at the
  // latest).
  double next_zero_acceleration(double t) const;
  // Every group that starts from rest (the first when the plan does, and any after a junction at speed 0:
  // an exact stop inside the chain) waits
  // for the next instant of the grid t_origin + k·cycle on the program clock, measured from t_origin + 0,
  // so that the stop has its own sample at rest at the stop point, as an exact stop between two motions
  // has; the robot stands there meanwhile (sample() holds the previous group's end).
  void start_stops_on_grid(double t_origin, double cycle);
};

// Plans the chain from the path speed v_start (a = 0) to rest at the end of the last segment.
// junction_limit: (nsegments − 1) the speed limit at the junction of segment k and k+1 (≥ 0, +inf: none).
// path_limits: a and j (Smooth) are the path's acceleration and jerk limits, lowered on a segment by its
// a_max / j_max; v is not used (each segment has its v_max). Errors: invalid input, and a v_start from which
// the chain cannot keep its limits and stop in time (then the best the robot can do is to brake as hard as
// the limits allow; the interpolator avoids this by never going faster than max_start_speed of the window it
// knows).
Expected<ChainPlan> plan_chain(ProfileKind kind, const std::vector<ChainSegment>& segments,
                               const std::vector<double>& junction_limit, double v_start,
                               const ProfileLimits& path_limits);

// The highest v_start plan_chain accepts: the speed from which braking (a = 0 at every junction where the
// speed may have to drop) still keeps every limit and stops at the end of the chain.
Expected<double> max_start_speed(ProfileKind kind, const std::vector<ChainSegment>& segments,
                                 const std::vector<double>& junction_limit, const ProfileLimits& path_limits);

}  // namespace rds
