#pragma once
// Robot programs in JSON ("rds-program/1", docs/program-format.md) → Program, in SI units and radians.
// Every problem is reported as "<file>: <json pointer>: <what>" (unknown keys too, so typos do not pass).
#include <string>
#include <string_view>

#include "sim/core/expected.hpp"
#include "sim/model/robot_model.hpp"
#include "sim/rcs/motion_spec.hpp"

namespace rds {

Expected<Program> load_program(const std::string& path, const RobotModel& model);
Expected<Program> parse_program(std::string_view text, const std::string& origin, const RobotModel& model);

}  // namespace rds
