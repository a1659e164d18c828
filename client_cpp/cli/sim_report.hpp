#pragma once
// The plots `rds simulate` draws of a run (its RunTrace, sim/session/run_trace.hpp): how the simulated robot
// moved against its command.
#include <ostream>
#include <string>

#include "sim/session/run_trace.hpp"

namespace rds::cli {

// TCP path top and side view (command dashed, simulated solid), path deviation, following error per axis,
// motor torque over its limit per axis.
std::string trace_svg(const RobotModel& model, const RunTrace& trace, const std::string& title);
// Two runs of the same program side by side (e.g. smooth and ramp planner): their TCP paths against the
// command, distance from the path, and the largest following error over all axes, over time.
std::string compare_svg(const std::string& title, const RunTrace& a, const std::string& label_a,
                        const RunTrace& b, const std::string& label_b);

}  // namespace rds::cli
